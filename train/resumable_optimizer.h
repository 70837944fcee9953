// Optimizers whose state can be checkpointed: SGD with momentum and Adam with the same update
// rules as nn/optim.h (PyTorch conventions), plus access to their state tensors (velocity, or the
// first and second moments) and step count, which training checkpoints save so that a resumed
// run continues bitwise. (nn/optim.h keeps that state private; once it exposes it, these can go.)
//
//   OptimizerSettings s;  s.type = "adam";  s.lr = 1e-3;
//   auto opt = make_resumable_optimizer(s, net.trainable_parameters());
//   opt->set_lr(schedule->lr(epoch));  opt->zero_grad();  ...;  opt->step();
//   std::vector<Tensor<float>*> state = opt->state();   // saved with the model
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "nn/optim.h"
#include "nn/schedule.h"

namespace voxgrasp {

// Optimizer and learning-rate schedule of a training job (the YAML `optimizer` section).
struct OptimizerSettings {
  std::string type = "adam";   // "sgd" or "adam"
  double lr = 1e-3;
  double momentum = 0.9;       // sgd
  bool nesterov = false;       // sgd
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;  // adam
  double weight_decay = 0.0;
  // Schedule: "constant", "step" (× gamma every step_size epochs) or "multistep" (× gamma at
  // each milestone epoch, 0-based).
  std::string schedule = "step";
  int step_size = 30;
  std::vector<int> milestones{20, 80};
  double gamma = 0.1;

  bool IsValid(std::string* why) const;
  void validate() const;
  std::unique_ptr<LrSchedule> make_schedule() const;
};

class ResumableOptimizer : public Optimizer<float> {
 public:
  using Optimizer<float>::Optimizer;
  // The optimizer's state tensors, in a fixed order (one or two per parameter).
  virtual std::vector<Tensor<float>*> state() = 0;
  void set_steps(long steps) { steps_ = steps; }
};

class ResumableSgd : public ResumableOptimizer {
 public:
  ResumableSgd(std::vector<Parameter<float>*> params, const SgdOptions& options);
  void step() override;
  std::vector<Tensor<float>*> state() override;

 private:
  SgdOptions opt_;
  std::vector<Tensor<float>> velocity_;
};

class ResumableAdam : public ResumableOptimizer {
 public:
  ResumableAdam(std::vector<Parameter<float>*> params, const AdamOptions& options);
  void step() override;
  std::vector<Tensor<float>*> state() override;

 private:
  AdamOptions opt_;
  std::vector<Tensor<float>> m_, v_;
};

std::unique_ptr<ResumableOptimizer> make_resumable_optimizer(const OptimizerSettings& settings,
                                                             std::vector<Parameter<float>*> params);

}  // namespace voxgrasp
