// One training job as `voxgrasp train` runs it: read the data, split it by object (or reuse a
// split.yaml), load the frozen encoder and cache its features (classifier, MDN), then run the
// epoch loop (autoencoder, classifier, MDN) or EM (GMM), writing the run folder
// (train/run_folder.h) and the final model `out/<model>.h5`.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <string>

#include "core/replicas.h"
#include "nn/gmm.h"
#include "train/dataset_split.h"
#include "train/optimizer_settings.h"
#include "train/train_loop.h"

namespace voxgrasp {

struct TrainJob {
  std::string model;           // "autoencoder", "classifier", "mdn" or "gmm"
  std::string out = "models";  // models folder; the run folder is out/<model>/
  std::string data;            // reconstruction.h5 (autoencoder) or grasps.h5
  std::string encoder;         // the trained autoencoder.h5 (classifier, mdn)
  std::string split_file;      // reuse this split.yaml instead of splitting (optional)
  SplitOptions split;
  TrainLoopOptions loop;
  OptimizerSettings optimizer;
  std::string network_yaml;    // the `network` section (nn/model_config.h keys for the model)
  bool positives_only = true;  // mdn, gmm: fit successful grasps only
  // Training rows of these object sources (the data's object_source names) listed this many
  // times, e.g. {ycb: 3}: repeat_rows_by_source (train/dataset_split.h). Validation and test rows
  // are not repeated.
  std::map<std::string, int> source_repeats;
  // classifier: member N >= 2 of an ensemble (plan/plan_from_depth.h) is out/classifier_N.h5 with
  // the run folder out/classifier_N/; its initial weights and batch order come from network.seed
  // and seed plus N − 1. 1: the classifier itself.
  int member = 1;
  bool cache_features_on_disk = true;
  int feature_batch = 64;
  GmmOptions gmm;
  std::string config_yaml;  // the job's config as used, written to config.yaml

  bool IsValid(std::string* why) const;
  void validate() const;
  // The model's name in the models folder: the model, or classifier_N for member N >= 2.
  std::string name() const { return member > 1 ? model + "_" + std::to_string(member) : model; }
};

struct TrainJobSummary {
  bool completed = false;
  bool interrupted = false;
  std::string model_path;  // out/<model>.h5 when completed
  std::string run_dir;
  std::string message;  // one line for the console
};

// Runs the job. With `resume`, continues from the run folder's checkpoints/last.h5; without it,
// a run folder that already has a checkpoint is an error (to protect it). `stop` may be null.
// With `replicas` (data-parallel training, train/train_loop.h) every replica runs the job: rank 0
// first reads the data and writes config.yaml, split.yaml and the feature cache, then the others
// read its split and cache; the GMM is fitted on rank 0 alone.
TrainJobSummary run_train_job(const TrainJob& job, bool resume, const std::atomic<bool>* stop,
                              const Replicas* replicas = nullptr);

}  // namespace voxgrasp
