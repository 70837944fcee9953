// The run folder of one training job, inside the models folder `out` that the planner reads:
//
//   out/<kind>.h5                     the final model (what plan/ and `voxgrasp evaluate` load)
//   out/<kind>/config.yaml            the job's config as used (file + --set, defaults filled in)
//   out/<kind>/log.txt                timestamped log lines
//   out/<kind>/metrics.csv            one row per epoch: train and validation metrics
//   out/<kind>/curves.png             the curves of metrics.csv
//   out/<kind>/split.yaml             the objects of the train / validation / test parts
//   out/<kind>/features.h5            cached frozen-encoder features (classifier, MDN)
//   out/<kind>/checkpoints/last.h5    model + optimizer state + epoch, written every epoch
//   out/<kind>/checkpoints/best.h5    the model with the lowest validation loss so far
//
// Files are written atomically (temp file + rename) where a half-written file would mislead.
#pragma once

#include <fstream>
#include <string>

namespace voxgrasp {

class RunFolder {
 public:
  // Creates out/ and out/<kind>/checkpoints/ as needed. A folder that is not the `writer` (the
  // data-parallel replicas other than rank 0) creates nothing, and its log() does nothing: it
  // only names the files rank 0 writes.
  RunFolder(const std::string& out, const std::string& kind, bool writer = true);

  bool writer() const { return writer_; }

  const std::string& out() const { return out_; }
  const std::string& dir() const { return dir_; }
  const std::string& kind() const { return kind_; }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  std::string model_path() const { return out_ + "/" + kind_ + ".h5"; }
  std::string config_path() const { return file("config.yaml"); }
  std::string metrics_path() const { return file("metrics.csv"); }
  std::string curves_path() const { return file("curves.png"); }
  std::string split_path() const { return file("split.yaml"); }
  std::string features_path() const { return file("features.h5"); }
  std::string last_checkpoint() const { return file("checkpoints/last.h5"); }
  std::string best_checkpoint() const { return file("checkpoints/best.h5"); }
  bool has_checkpoint() const;

  // Writes text to `path` atomically (path.tmp, then rename).
  static void write_text_atomic(const std::string& path, const std::string& text);
  // Appends "2026-01-01T12:00:00Z message" to log.txt; with `echo` also prints it to stderr.
  void log(const std::string& message, bool echo = true);

 private:
  std::string out_, dir_, kind_;
  bool writer_ = true;
  std::ofstream log_;
};

}  // namespace voxgrasp
