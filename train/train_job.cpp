#include "train/train_job.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "data/io/grasp_dataset.h"
#include "data/io/reconstruction_dataset.h"
#include "nn/checkpoint.h"
#include "nn/model_config.h"
#include "train/csv_log.h"
#include "train/feature_cache.h"
#include "train/fit_gmm.h"
#include "train/run_folder.h"
#include "train/trainer_autoencoder.h"
#include "train/trainer_classifier.h"
#include "train/trainer_mdn.h"

namespace voxgrasp {

namespace fs = std::filesystem;

bool TrainJob::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (model != "autoencoder" && model != "classifier" && model != "mdn" && model != "gmm")
    return fail("model is '" + model + "', expected autoencoder, classifier, mdn or gmm");
  if (data.empty())
    return fail("data is empty: give the path of the " +
                std::string(model == "autoencoder" ? "reconstruction.h5" : "grasps.h5"));
  if ((model == "classifier" || model == "mdn") && encoder.empty())
    return fail(model + " needs `encoder`: the path of a trained autoencoder.h5");
  if (out.empty()) return fail("out is empty");
  if (feature_batch < 1) return fail("feature_batch must be >= 1");
  if (member < 1) return fail("member is " + std::to_string(member) + ", expected >= 1");
  if (member > 1 && model != "classifier")
    return fail("member (an ensemble's member) is for the classifier, not the " + model);
  std::string w;
  if (!split.IsValid(&w)) return fail(w);
  if (model != "gmm" && !loop.IsValid(&w)) return fail(w);
  if (model != "gmm" && !optimizer.IsValid(&w)) return fail(w);
  if (model == "gmm" && !gmm.IsValid(&w)) return fail(w);
  return true;
}

void TrainJob::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "train: " << why);
}

namespace {

std::string network_yaml_or_empty_map(const std::string& y) { return y.empty() ? "{}" : y; }

// Each object's source name and mesh identity (SHA-256 of its file) as the data file records them
// (empty when it does not), read from the file once.
struct DataObjects {
  std::vector<std::string> source, sha256;
};
DataObjects data_objects(const std::string& data, bool reconstruction) {
  if (reconstruction) {
    const ReconstructionMeta m = ReconstructionReader(data).meta();
    return {m.object_source, m.object_sha256};
  }
  const GraspSetMeta m = read_grasp_set_meta(data);
  return {m.object_source, m.object_sha256};
}

// `rows` (training rows) with job.source_repeats applied; logs the change.
std::vector<std::int64_t> repeated_training_rows(const TrainJob& job, RunFolder& run, std::vector<std::int64_t> rows,
                                                 const std::vector<std::int32_t>& objects) {
  if (job.source_repeats.empty()) return rows;
  std::vector<std::int64_t> out = repeat_rows_by_source(
      rows, objects, data_objects(job.data, job.model == "autoencoder").source, job.source_repeats);
  std::ostringstream msg;
  msg << "source_repeats:";
  for (const auto& [source, r] : job.source_repeats) msg << " " << source << " x" << r;
  msg << " (" << rows.size() << " training rows listed as " << out.size() << ")";
  run.log(msg.str(), false);
  return out;
}

// The run's split: rank 0's, the resumed run's, a given split.yaml, or a new split by object (per
// source when the data records several).
DatasetSplit job_split(const TrainJob& job, const RunFolder& run, const std::vector<std::int32_t>& objects,
                       bool resume) {
  DatasetSplit s;
  if (!run.writer()) return read_split_yaml(run.split_path());  // rank 0's, written before
  if (resume && fs::exists(run.split_path())) s = read_split_yaml(run.split_path());
  else if (!job.split_file.empty()) s = read_split_yaml(job.split_file);
  else if (job.member > 1) {
    // An ensemble's member holds out the classifier's objects: its split, not a new one.
    const std::string first = (fs::path(job.out) / "classifier" / "split.yaml").string();
    VG_CHECK(fs::exists(first), "train " << job.name() << ": " << first
                                         << " is missing; train the classifier (member 1) first, or give split.file");
    s = read_split_yaml(first);
  } else {
    const DataObjects d = data_objects(job.data, job.model == "autoencoder");
    s = split_by_object(objects, job.split, d.source, d.sha256);  // one mesh's copies stay together
  }
  write_split_yaml(run.split_path(), s);
  return s;
}

struct Encoder {
  std::unique_ptr<VoxelAutoencoder<float>> ae;
};

Encoder load_encoder(const std::string& path, const std::string& who) {
  CheckpointInfo info = read_checkpoint_info(path);
  VG_CHECK(info.kind == VoxelAutoencoder<float>::kKind, "train " << who << ": encoder checkpoint " << path << " is a '"
                                                                 << info.kind
                                                                 << "' checkpoint, expected 'autoencoder'");
  Encoder e;
  e.ae = std::make_unique<VoxelAutoencoder<float>>(autoencoder_config_from_yaml(info.config_yaml));
  load_checkpoint(path, VoxelAutoencoder<float>::kKind, *e.ae);
  e.ae->eval();
  return e;
}

Tensor<float> job_features(const TrainJob& job, RunFolder& run, VoxelEncoder<float>& encoder, const GraspSet& set) {
  VG_CHECK(set.grid == encoder.config().grid, "train " << job.model << ": " << job.data << " has " << set.grid
                                                       << "³ grids, the encoder of " << job.encoder << " expects "
                                                       << encoder.config().grid << "³");
  const std::string key = encoder_features_key(job.data, set.rows, encoder);
  bool reused = false;
  Tensor<float> cached;
  if (!run.writer() && job.cache_features_on_disk &&
      load_cached_features(run.features_path(), key, set.rows, encoder.config().latent, &cached))
    return cached;  // rank 0's, written before
  // The grids are read a batch at a time, and only when the cache misses.
  const GraspGridReader grids(job.data);
  VG_CHECK(grids.rows() == set.rows, "train " << job.model << ": " << job.data << " changed while it was read ("
                                              << set.rows << " rows, then " << grids.rows() << ")");
  // Only rank 0 writes the cache (a replica that finds none computes its own in memory).
  Tensor<float> f = cached_encoder_features(job.cache_features_on_disk && run.writer() ? run.features_path() : "", key,
                                            encoder, grid_rows(grids), set.rows, set.grid, job.feature_batch, &reused,
                                            job.loop.progress && run.writer());
  run.log(std::string(reused ? "reused" : "computed") + " encoder features for " + std::to_string(set.rows) + " grids" +
              (job.cache_features_on_disk ? " (" + run.features_path() + ")" : ""),
          false);
  return f;
}

TrainJobSummary finish(const TrainLoopSummary& s, const RunFolder& run) {
  TrainJobSummary out;
  out.completed = s.completed;
  out.interrupted = s.interrupted;
  out.run_dir = run.dir();
  if (s.completed) out.model_path = run.model_path();
  std::ostringstream os;
  os << run.kind() << ": " << s.str();
  if (s.completed) os << "; wrote " << run.model_path();
  out.message = os.str();
  return out;
}

// What a network's training needs, loaded: the data set, the frozen encoder and its features
// (classifier, MDN), and the task on them (which refers to the rest).
struct LoadedTask {
  ReconstructionSet reconstruction;
  GraspSet grasps;
  Encoder encoder;
  Tensor<float> features;
  std::unique_ptr<TrainTask> task;
};

// Reads the data of a network's job (autoencoder, classifier, mdn), splits it and builds its task.
void load_task(const TrainJob& job, RunFolder& run, bool resume, LoadedTask* out) {
  if (job.model == "autoencoder") {
    out->reconstruction = read_reconstruction_set(job.data);
    const ReconstructionSet& set = out->reconstruction;
    DatasetSplit split = job_split(job, run, set.object, resume);
    run.log("split: " + split.str(), false);
    out->task = std::make_unique<AutoencoderTrainer>(
        autoencoder_config_from_yaml(network_yaml_or_empty_map(job.network_yaml)), job.optimizer, set,
        repeated_training_rows(job, run, split.rows(set.object, SplitPart::kTrain), set.object),
        split.rows(set.object, SplitPart::kVal));
    return;
  }
  // Without the grids: the models train on encoder features (job_features).
  out->grasps = read_grasp_set_without_grids(job.data);
  const GraspSet& set = out->grasps;
  DatasetSplit split = job_split(job, run, set.object, resume);
  run.log("split: " + split.str(), false);
  std::vector<std::int64_t> train_rows = split.rows(set.object, SplitPart::kTrain);
  std::vector<std::int64_t> val_rows = split.rows(set.object, SplitPart::kVal);
  if (job.model != "classifier" && job.positives_only) {
    train_rows = positive_rows(set, train_rows);
    val_rows = positive_rows(set, val_rows);
  }
  train_rows = repeated_training_rows(job, run, std::move(train_rows), set.object);
  out->encoder = load_encoder(job.encoder, job.model);
  VoxelAutoencoder<float>& ae = *out->encoder.ae;
  out->features = job_features(job, run, ae.encoder(), set);
  if (job.model == "classifier") {
    GraspNetConfig cfg = grasp_net_config_from_yaml(network_yaml_or_empty_map(job.network_yaml));
    cfg.encoder = ae.config().encoder;
    cfg.grasp_vector_version = set.grasp_vector_version;     // θ as the data holds it
    cfg.seed += static_cast<std::uint64_t>(job.member - 1);  // an ensemble member's initial weights
    out->task =
        std::make_unique<ClassifierTrainer>(cfg, job.optimizer, ae.encoder(), set, out->features, train_rows, val_rows);
    return;
  }
  MdnConfig cfg = mdn_config_from_yaml(network_yaml_or_empty_map(job.network_yaml));
  cfg.encoder = ae.config().encoder;
  cfg.grasp_vector_version = set.grasp_vector_version;
  out->task = std::make_unique<MdnTrainer>(cfg, job.optimizer, ae.encoder(), set, out->features, train_rows, val_rows);
}

// Fits the GMM prior by EM (one process) and writes its model and metrics row.
TrainJobSummary fit_gmm_job(const TrainJob& job, RunFolder& run, bool resume) {
  GraspSet set = read_grasp_set_without_grids(job.data);
  DatasetSplit split = job_split(job, run, set.object, resume);
  run.log("split: " + split.str(), false);
  std::vector<std::int64_t> train_rows = split.rows(set.object, SplitPart::kTrain);
  std::vector<std::int64_t> val_rows = split.rows(set.object, SplitPart::kVal);
  if (job.positives_only) {
    train_rows = positive_rows(set, train_rows);
    val_rows = positive_rows(set, val_rows);
  }
  train_rows = repeated_training_rows(job, run, std::move(train_rows), set.object);
  GmmOptions opt = job.gmm;
  GraspGmmFit fit = fit_grasp_gmm(set, train_rows, val_rows, opt);
  save_grasp_gmm(run.model_path(), fit.gmm, job.config_yaml);
  std::remove(run.metrics_path().c_str());
  CsvLog csv(run.metrics_path(), {"train_nll", "val_nll", "iterations", "converged", "train_grasps", "val_grasps"});
  auto row = csv.row();
  row.set("train_nll", fit.train_nll)
      .set("iterations", fit.iterations())
      .set("converged", fit.converged() ? 1 : 0)
      .set("train_grasps", fit.train_count)
      .set("val_grasps", fit.val_count);
  if (std::isfinite(fit.val_nll)) row.set("val_nll", fit.val_nll);
  row.write();
  run.log(fit.str(), false);
  TrainJobSummary out;
  out.completed = true;
  out.run_dir = run.dir();
  out.model_path = run.model_path();
  out.message = fit.str() + "; wrote " + run.model_path();
  return out;
}

}  // namespace

TrainJobSummary run_train_job(const TrainJob& job, bool resume, const std::atomic<bool>* stop,
                              const Replicas* replicas) {
  job.validate();
  const bool writer = !replicas || replicas->rank() == 0;
  RunFolder run(job.out, job.name(), writer);
  VG_CHECK(
      resume || !run.has_checkpoint(),
      "train: " << run.last_checkpoint() << " exists: pass --resume to continue that run, or choose another --out");
  // Every replica has checked the folder before rank 0 writes into it.
  run_then_agree(replicas, writer, [&] {
    RunFolder::write_text_atomic(run.config_path(), job.config_yaml);
    run.log(std::string(resume ? "resume" : "start") + " train " + job.name() + ": data " + job.data + ", run folder " +
                run.dir() + (replicas ? ", " + std::to_string(replicas->size()) + " replicas" : ""),
            false);
  });

  if (job.model == "gmm") {
    TrainJobSummary out;
    run_then_agree(replicas, writer, [&] { out = fit_gmm_job(job, run, resume); });
    return out;
  }

  // Rank 0 loads first (it writes split.yaml and the feature cache), then the others; one process
  // loads once.
  LoadedTask loaded;
  run_then_agree(replicas, writer, [&] { load_task(job, run, resume, &loaded); });
  if (replicas) run_then_agree(replicas, !writer, [&] { load_task(job, run, resume, &loaded); });
  TrainLoopOptions loop = job.loop;
  loop.seed += static_cast<std::uint64_t>(job.member - 1);  // an ensemble member's batch order
  return finish(run_train_loop(*loaded.task, loop, *job.optimizer.make_schedule(), run, resume, stop, replicas), run);
}

}  // namespace voxgrasp
