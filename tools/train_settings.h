// Reading a training job (train/train_job.h) from its YAML config: shared by `voxgrasp train` and
// `voxgrasp evaluate --config` (which evaluates the job's final model on its held-out objects).
// Header-only: it is included by the tools/cmd_*.cpp files, which link the train library.
//
// Keys (configs/train/*.yaml):
//   model: autoencoder | classifier | mdn | gmm      data: FILE.h5       encoder: autoencoder.h5
//   out: models/small    seed: 0    threads: 2    epochs: 90    batch_size: 64
//   select: best (the lowest validation loss's epoch becomes the model) | last
//   positives_only: true (mdn, gmm)    feature_cache: {disk: true, batch: 64}
//   member: 2  (classifier) an ensemble's member N: out/classifier_N.h5, seeds + N − 1
//   source_repeats: {ycb: 3}  training rows of these object sources listed N times (weight N)
//   split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0, file: ""}
//   optimizer: {type: adam|sgd, lr, momentum, nesterov, beta1, beta2, eps, weight_decay,
//               decoupled (adam: AdamW),
//               schedule: constant|step|multistep, step_size, milestones, gamma}
//   network: {...}  the model's nn/model_config.h section (encoder widths come from `encoder`)
//   gmm: {components: 2, restarts: 5, max_iterations: 300, kmeans_iterations: 10, tol: 1e-3,
//         reg_covar: 1e-6}
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "tools/config.h"
#include "train/train_job.h"

namespace voxgrasp::tools {

inline TrainJob read_train_job(Config& cfg) {
  TrainJob job;
  job.model = cfg.require<std::string>("model");
  VG_CHECK(job.model == "autoencoder" || job.model == "classifier" || job.model == "mdn" || job.model == "gmm",
           cfg.source() << ": key 'model' is '" << job.model << "', expected autoencoder, classifier, mdn or gmm");
  job.data = cfg.require<std::string>("data");
  if (job.model == "classifier" || job.model == "mdn") job.encoder = cfg.require<std::string>("encoder");
  job.out = cfg.get<std::string>("out", job.out);
  const long seed = cfg.get<long>("seed", 0);
  VG_CHECK(seed >= 0, cfg.source() << ": key 'seed' must be >= 0 (got " << seed << ")");
  job.loop.seed = static_cast<std::uint64_t>(seed);
  job.split.test_fraction = cfg.get<double>("split.test_fraction", job.split.test_fraction);
  job.split.val_fraction = cfg.get<double>("split.val_fraction", job.split.val_fraction);
  const long split_seed = cfg.get<long>("split.seed", 0);
  VG_CHECK(split_seed >= 0, cfg.source() << ": key 'split.seed' must be >= 0");
  job.split.seed = static_cast<std::uint64_t>(split_seed);
  job.split_file = cfg.get<std::string>("split.file", "");
  if (job.model == "gmm") {
    GmmOptions& g = job.gmm;
    g.components = cfg.get<int>("gmm.components", g.components);
    g.restarts = cfg.get<int>("gmm.restarts", g.restarts);
    g.max_iterations = cfg.get<int>("gmm.max_iterations", g.max_iterations);
    g.kmeans_iterations = cfg.get<int>("gmm.kmeans_iterations", g.kmeans_iterations);
    g.tol = cfg.get<double>("gmm.tol", g.tol);
    g.reg_covar = cfg.get<double>("gmm.reg_covar", g.reg_covar);
    g.seed = job.loop.seed;
  } else {
    job.loop.epochs = cfg.get<int>("epochs", job.loop.epochs);
    job.loop.batch_size = cfg.get<int>("batch_size", job.loop.batch_size);
    job.loop.select = parse_model_select(cfg.get<std::string>("select", model_select_name(job.loop.select)),
                                         cfg.source() + ": key 'select'");
    OptimizerSettings& o = job.optimizer;
    o.type = cfg.get<std::string>("optimizer.type", o.type);
    o.lr = cfg.get<double>("optimizer.lr", o.lr);
    o.momentum = cfg.get<double>("optimizer.momentum", o.momentum);
    o.nesterov = cfg.get<bool>("optimizer.nesterov", o.nesterov);
    o.beta1 = cfg.get<double>("optimizer.beta1", o.beta1);
    o.beta2 = cfg.get<double>("optimizer.beta2", o.beta2);
    o.eps = cfg.get<double>("optimizer.eps", o.eps);
    o.weight_decay = cfg.get<double>("optimizer.weight_decay", o.weight_decay);
    o.decoupled = cfg.get<bool>("optimizer.decoupled", o.decoupled);
    o.schedule = cfg.get<std::string>("optimizer.schedule", o.schedule);
    o.step_size = cfg.get<int>("optimizer.step_size", o.step_size);
    o.milestones = cfg.get<std::vector<int>>("optimizer.milestones", o.milestones);
    o.gamma = cfg.get<double>("optimizer.gamma", o.gamma);
    YAML::Node net = cfg.node("network");
    if (net && !net.IsNull()) {
      VG_CHECK(net.IsMap(), cfg.source() << ": key 'network' must be a map");
      job.network_yaml = YAML::Dump(net);
    }
  }
  job.member = cfg.get<int>("member", job.member);
  if (job.model == "classifier" || job.model == "mdn") {
    job.cache_features_on_disk = cfg.get<bool>("feature_cache.disk", job.cache_features_on_disk);
    job.feature_batch = cfg.get<int>("feature_cache.batch", job.feature_batch);
  }
  YAML::Node repeats = cfg.node("source_repeats");
  if (repeats && !repeats.IsNull()) {
    VG_CHECK(repeats.IsMap(), cfg.source() << ": key 'source_repeats' must map source names to repeat counts");
    for (const auto& kv : repeats) {
      const std::string name = kv.first.as<std::string>();
      int r = 0;
      try {
        r = kv.second.as<int>();
      } catch (const YAML::Exception&) {
        VG_FAIL(cfg.source() << ": key 'source_repeats." << name << "' must be a whole number >= 1");
      }
      VG_CHECK(r >= 1, cfg.source() << ": key 'source_repeats." << name << "' is " << r << ", must be >= 1");
      job.source_repeats[name] = r;
    }
  }
  if (job.model == "mdn" || job.model == "gmm")
    job.positives_only = cfg.get<bool>("positives_only", job.positives_only);
  return job;
}

}  // namespace voxgrasp::tools
