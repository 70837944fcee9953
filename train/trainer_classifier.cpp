#include "train/trainer_classifier.h"

#include "core/error.h"
#include "nn/grasp_condition.h"
#include "train/batch.h"
#include "train/input_statistics.h"

namespace voxgrasp {

ClassifierTrainer::ClassifierTrainer(const GraspNetConfig& config, const OptimizerSettings& optimizer,
                                     const VoxelEncoder<float>& encoder, const GraspSet& set,
                                     const Tensor<float>& features, std::vector<std::int64_t> train_rows,
                                     std::vector<std::int64_t> val_rows)
    : set_(set), features_(features), train_(std::move(train_rows)), val_(std::move(val_rows)) {
  config.validate();
  VG_CHECK(features.ndim() == 2 && features.dim(0) == set.rows && features.dim(1) == config.encoder.latent,
           "train classifier: features have shape " << features.shape() << ", expected [" << set.rows << ","
                                                    << config.encoder.latent << "]");
  net_ = std::make_unique<GraspSuccessNet<float>>(config);
  net_->encoder().copy_state_from(encoder);
  if (config.standardize_inputs) {
    VG_CHECK(!train_.empty(), "train classifier: no training rows");
    const GraspInputStatistics st =
        grasp_input_statistics(features, set, config.size_dim, config.grasp_vector_version, train_);
    net_->set_statistics(st.object.mean, st.object.std, st.theta.mean, st.theta.std);
  }
  opt_ = make_training_optimizer(optimizer, net_->trainable_parameters());
}

double ClassifierTrainer::batch_gradients(const std::vector<std::int64_t>& batch, double weight) {
  std::vector<std::int64_t> rows(batch.size());
  for (size_t i = 0; i < batch.size(); ++i) rows[i] = train_[static_cast<size_t>(batch[i])];
  opt_->zero_grad();
  tape_.clear();
  Var<float> logits =
      net_->forward_features(tape_.constant(gather_rows(features_, rows)),
                             tape_.constant(gather_grasp_condition(set_.size, set_.type, rows, net_->config().size_dim,
                                                                   net_->config().grasp_vector_version)),
                             tape_.constant(gather_rows(set_.config, kGraspConfigDim, rows)));
  Var<float> loss = net_->loss(logits, tape_.constant(gather_labels(set_.label, rows)));
  const double value = loss.item();
  backward_weighted(tape_, loss, weight);
  return value;
}

std::vector<std::string> ClassifierTrainer::val_columns() const {
  if (val_.empty()) return {};
  return {"loss", "accuracy", "f1", "ece"};
}

std::vector<double> ClassifierTrainer::validate() {
  ClassifierEvaluation e = summarize_classifier(classifier_scores(*net_, set_, features_, val_));
  return {e.mean_loss, e.table[0].metrics.accuracy, e.table[0].metrics.f1, e.calibration.ece};
}

}  // namespace voxgrasp
