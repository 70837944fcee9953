// Training task of the grasp success classifier p(y = 1 | θ, z) on frozen-encoder features
// (train/feature_cache.h): only the fully connected layers train; Adam, batch 64, lr 1e-3 ÷10
// every 30 epochs in the paper.
#pragma once

#include <memory>
#include <vector>

#include "nn/grasp_net.h"
#include "train/evaluate.h"
#include "train/train_loop.h"

namespace voxgrasp {

class ClassifierTrainer : public TrainTask {
 public:
  // `set` and `features` ([set.rows, latent]) must outlive the trainer. The encoder's weights
  // are copied into the network (config.encoder must match it).
  ClassifierTrainer(const GraspNetConfig& config, const OptimizerSettings& optimizer,
                    const VoxelEncoder<float>& encoder, const GraspSet& set, const Tensor<float>& features,
                    std::vector<std::int64_t> train_rows, std::vector<std::int64_t> val_rows);

  std::string kind() const override { return GraspSuccessNet<float>::kKind; }
  std::int64_t train_rows() const override { return static_cast<std::int64_t>(train_.size()); }
  Module<float>& model() override { return *net_; }
  Optimizer<float>& optimizer() override { return *opt_; }
  std::string model_config_yaml() const override { return net_->config_yaml(); }
  double batch_gradients(const std::vector<std::int64_t>& batch, double weight) override;
  Tape<float>& tape() override { return tape_; }
  std::vector<std::string> val_columns() const override;
  std::vector<double> validate() override;

  GraspSuccessNet<float>& net() { return *net_; }

 private:
  const GraspSet& set_;
  const Tensor<float>& features_;
  std::vector<std::int64_t> train_, val_;
  std::unique_ptr<GraspSuccessNet<float>> net_;
  std::unique_ptr<Optimizer<float>> opt_;
  Tape<float> tape_;
};

}  // namespace voxgrasp
