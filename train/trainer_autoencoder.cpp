#include "train/trainer_autoencoder.h"

#include "core/error.h"
#include "train/batch.h"

namespace voxgrasp {

AutoencoderTrainer::AutoencoderTrainer(const AutoencoderConfig& config, const OptimizerSettings& optimizer,
                                       const ReconstructionSet& set, std::vector<std::int64_t> train_rows,
                                       std::vector<std::int64_t> val_rows)
    : set_(set), train_(std::move(train_rows)), val_(std::move(val_rows)) {
  config.validate();
  VG_CHECK(config.encoder.grid == set.grid,
           "train autoencoder: data grids are " << set.grid << "³, network.encoder.grid is " << config.encoder.grid);
  ae_ = std::make_unique<VoxelAutoencoder<float>>(config);
  opt_ = make_training_optimizer(optimizer, ae_->parameters());
}

double AutoencoderTrainer::batch_gradients(const std::vector<std::int64_t>& batch, double weight) {
  std::vector<std::int64_t> rows(batch.size());
  for (size_t i = 0; i < batch.size(); ++i) rows[i] = train_[static_cast<size_t>(batch[i])];
  opt_->zero_grad();
  tape_.clear();
  Var<float> loss = ae_->loss(tape_.constant(gather_grids(set_.partial, set_.grid, rows)),
                              tape_.constant(gather_grids(set_.full, set_.grid, rows)));
  const double value = loss.item();
  backward_weighted(tape_, loss, weight);
  return value;
}

std::vector<std::string> AutoencoderTrainer::val_columns() const {
  if (val_.empty()) return {};
  return {"loss", "voxel_f1", "voxel_iou"};
}

std::vector<double> AutoencoderTrainer::validate() {
  AutoencoderEvaluation e = evaluate_autoencoder(*ae_, set_, val_);
  return {e.mean_loss, e.voxels.pooled.f1, e.voxels.pooled.iou};
}

}  // namespace voxgrasp
