// The optimizer and learning-rate schedule of a training job (the YAML `optimizer` section) and
// the nn/optim.h optimizer it makes; training checkpoints save that optimizer's state tensors
// and step count (Optimizer::state(), steps()) so that a resumed run continues bitwise.
//
//   OptimizerSettings s;  s.type = "adam";  s.lr = 1e-3;
//   auto opt = make_training_optimizer(s, net.trainable_parameters());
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
  std::string type = "adam";  // "sgd" or "adam"
  double lr = 1e-3;
  double momentum = 0.9;                          // sgd
  bool nesterov = false;                          // sgd
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;  // adam
  double weight_decay = 0.0;
  bool decoupled = false;  // adam: AdamW, w −= lr·weight_decay·w apart from the moments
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

// The nn/optim.h optimizer the settings name (its state() and set_steps() serve checkpoints).
std::unique_ptr<Optimizer<float>> make_training_optimizer(const OptimizerSettings& settings,
                                                          std::vector<Parameter<float>*> params);

}  // namespace voxgrasp
