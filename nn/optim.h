// Optimizers over a list of parameters, one class each on a common step() / zero_grad():
// SGD with momentum (optionally Nesterov) and Adam, each with L2 weight decay. Their state
// (state(), steps()) can be saved and restored (train/ checkpoints).
//
//   Sgd<float> opt(model.parameters(), SgdOptions{.lr = 1e-3, .momentum = 0.9});
//   for (each batch) { opt.zero_grad(); ...; tape.backward(loss); opt.step(); }
//   opt.set_lr(schedule.lr(epoch));
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/parameter.h"

namespace YAML {
class Node;
}

namespace voxgrasp {

template <typename T>
class Optimizer {
 public:
  explicit Optimizer(std::vector<Parameter<T>*> params, double lr);
  virtual ~Optimizer() = default;
  // Updates every parameter from its grad.
  virtual void step() = 0;
  // Zeros every parameter's grad.
  void zero_grad();
  double lr() const { return lr_; }
  void set_lr(double lr);
  const std::vector<Parameter<T>*>& parameters() const { return params_; }
  long steps() const { return steps_; }
  // The optimizer's state tensors in a fixed order (SGD: one velocity per parameter when
  // momentum > 0; Adam: every first moment, then every second moment) and the step count:
  // what a training checkpoint saves so that a resumed run continues bitwise.
  virtual std::vector<Tensor<T>*> state() { return {}; }
  void set_steps(long steps) { steps_ = steps; }

 protected:
  std::vector<Parameter<T>*> params_;
  double lr_;
  long steps_ = 0;
};

struct SgdOptions {
  double lr = 1e-3;
  double momentum = 0.0;      // 0: plain SGD
  bool nesterov = false;      // requires momentum > 0
  double weight_decay = 0.0;  // L2: g += weight_decay · w
  bool IsValid(std::string* why) const;
};

// v = μ·v + g;  w −= lr·v  (Nesterov: w −= lr·(g + μ·v)), with g = grad + weight_decay·w
// (PyTorch's convention; velocity starts at zero).
template <typename T>
class Sgd : public Optimizer<T> {
 public:
  Sgd(std::vector<Parameter<T>*> params, const SgdOptions& options);
  void step() override;
  std::vector<Tensor<T>*> state() override;

 private:
  SgdOptions opt_;
  std::vector<Tensor<T>> velocity_;
};

struct AdamOptions {
  double lr = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.0;  // L2 added to the gradient (Adam), or decoupled (AdamW)
  bool decoupled = false;     // AdamW: w −= lr·weight_decay·w separately
  bool IsValid(std::string* why) const;
};

// Adam (Kingma & Ba) with bias correction.
template <typename T>
class Adam : public Optimizer<T> {
 public:
  Adam(std::vector<Parameter<T>*> params, const AdamOptions& options);
  void step() override;
  std::vector<Tensor<T>*> state() override;

 private:
  AdamOptions opt_;
  std::vector<Tensor<T>> m_, v_;
};

// From YAML: {type: sgd, lr: 1e-3, momentum: 0.9, nesterov: false, weight_decay: 0} or
// {type: adam, lr: 1e-3, beta1: 0.9, beta2: 0.999, eps: 1e-8, weight_decay: 0, decoupled: false}.
// Schedule keys (schedule, step_size, milestones, gamma; see nn/schedule.h) are allowed and
// ignored here; any other key throws naming it.
template <typename T>
std::unique_ptr<Optimizer<T>> make_optimizer(const YAML::Node& node, std::vector<Parameter<T>*> params);

extern template class Optimizer<float>;
extern template class Optimizer<double>;
extern template class Sgd<float>;
extern template class Sgd<double>;
extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace voxgrasp
