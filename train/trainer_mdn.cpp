#include "train/trainer_mdn.h"

#include "core/error.h"
#include "nn/grasp_condition.h"
#include "train/batch.h"
#include "train/input_statistics.h"

namespace voxgrasp {

MdnTrainer::MdnTrainer(const MdnConfig& config, const OptimizerSettings& optimizer, const VoxelEncoder<float>& encoder,
                       const GraspSet& set, const Tensor<float>& features, std::vector<std::int64_t> train_rows,
                       std::vector<std::int64_t> val_rows)
    : set_(set), features_(features), train_(std::move(train_rows)), val_(std::move(val_rows)) {
  config.validate();
  VG_CHECK(features.ndim() == 2 && features.dim(0) == set.rows && features.dim(1) == config.encoder.latent,
           "train mdn: features have shape " << features.shape() << ", expected [" << set.rows << ","
                                             << config.encoder.latent << "]");
  mdn_ = std::make_unique<Mdn<float>>(config);
  mdn_->encoder().copy_state_from(encoder);
  if (config.standardize) {
    VG_CHECK(!train_.empty(), "train mdn: no training rows");
    const GraspInputStatistics st =
        grasp_input_statistics(features, set, config.size_dim, config.grasp_vector_version, train_);
    mdn_->set_statistics(st.object.mean, st.object.std, st.theta.mean, st.theta.std);
  }
  opt_ = make_training_optimizer(optimizer, mdn_->trainable_parameters());
}

double MdnTrainer::batch_gradients(const std::vector<std::int64_t>& batch, double weight) {
  std::vector<std::int64_t> rows(batch.size());
  for (size_t i = 0; i < batch.size(); ++i) rows[i] = train_[static_cast<size_t>(batch[i])];
  opt_->zero_grad();
  tape_.clear();
  MdnOutput<float> out =
      mdn_->forward_features(tape_.constant(gather_rows(features_, rows)),
                             tape_.constant(gather_grasp_condition(set_.size, set_.type, rows, mdn_->config().size_dim,
                                                                   mdn_->config().grasp_vector_version)));
  Var<float> loss = mdn_->nll(out, tape_.constant(gather_rows(set_.config, kGraspConfigDim, rows)));
  const double value = loss.item();
  backward_weighted(tape_, loss, weight);
  return value;
}

std::vector<std::string> MdnTrainer::val_columns() const {
  if (val_.empty()) return {};
  return {"nll"};
}

std::vector<double> MdnTrainer::validate() { return {mdn_mean_nll(*mdn_, set_, features_, val_)}; }

}  // namespace voxgrasp
