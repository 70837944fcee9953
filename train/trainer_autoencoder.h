// Training task of the voxel autoencoder (partial grid → full-mesh occupancy, mean sigmoid
// cross-entropy; the paper uses momentum SGD 0.9, batch 64, lr 1e-3 ÷10 at epochs 20 and 80).
//
//   AutoencoderTrainer task(config, optimizer, set, train_rows, val_rows);
//   run_train_loop(task, loop, *optimizer.make_schedule(), run, resume, &stop);
#pragma once

#include <memory>
#include <vector>

#include "nn/voxel_autoencoder.h"
#include "train/evaluate.h"
#include "train/train_loop.h"

namespace voxgrasp {

class AutoencoderTrainer : public TrainTask {
 public:
  // `set` must outlive the trainer; rows index into it.
  AutoencoderTrainer(const AutoencoderConfig& config, const OptimizerSettings& optimizer, const ReconstructionSet& set,
                     std::vector<std::int64_t> train_rows, std::vector<std::int64_t> val_rows);

  std::string kind() const override { return VoxelAutoencoder<float>::kKind; }
  std::int64_t train_rows() const override { return static_cast<std::int64_t>(train_.size()); }
  Module<float>& model() override { return *ae_; }
  Optimizer<float>& optimizer() override { return *opt_; }
  std::string model_config_yaml() const override { return ae_->config_yaml(); }
  double batch_gradients(const std::vector<std::int64_t>& batch, double weight) override;
  Tape<float>& tape() override { return tape_; }
  std::vector<std::string> val_columns() const override;
  std::vector<double> validate() override;

  VoxelAutoencoder<float>& autoencoder() { return *ae_; }

 private:
  const ReconstructionSet& set_;
  std::vector<std::int64_t> train_, val_;
  std::unique_ptr<VoxelAutoencoder<float>> ae_;
  std::unique_ptr<Optimizer<float>> opt_;
  Tape<float> tape_;
};

}  // namespace voxgrasp
