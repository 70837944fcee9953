// Training task of the mixture density network prior p(θ | z) on frozen-encoder features, fitted
// to successful grasps by mean negative log-likelihood (Adam, lr 1e-3 ÷10 every 30 epochs).
#pragma once

#include <memory>
#include <vector>

#include "nn/mdn.h"
#include "train/evaluate.h"
#include "train/train_loop.h"

namespace voxgrasp {

class MdnTrainer : public TrainTask {
 public:
  // Rows should be the successful grasps (positive_rows()); `set` and `features` must outlive it.
  MdnTrainer(const MdnConfig& config, const OptimizerSettings& optimizer, const VoxelEncoder<float>& encoder,
             const GraspSet& set, const Tensor<float>& features, std::vector<std::int64_t> train_rows,
             std::vector<std::int64_t> val_rows);

  std::string kind() const override { return Mdn<float>::kKind; }
  std::int64_t train_rows() const override { return static_cast<std::int64_t>(train_.size()); }
  Module<float>& model() override { return *mdn_; }
  Optimizer<float>& optimizer() override { return *opt_; }
  std::string model_config_yaml() const override { return mdn_->config_yaml(); }
  double batch_gradients(const std::vector<std::int64_t>& batch, double weight) override;
  Tape<float>& tape() override { return tape_; }
  std::vector<std::string> val_columns() const override;
  std::vector<double> validate() override;

  Mdn<float>& mdn() { return *mdn_; }

 private:
  const GraspSet& set_;
  const Tensor<float>& features_;
  std::vector<std::int64_t> train_, val_;
  std::unique_ptr<Mdn<float>> mdn_;
  std::unique_ptr<Optimizer<float>> opt_;
  Tape<float> tape_;
};

}  // namespace voxgrasp
