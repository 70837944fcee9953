// Modules: named parameters and buffers, owned submodules, a train/eval flag.
//
// Names are hierarchical: a parameter registered as "weight" in a module registered as "conv1"
// inside a module registered as "encoder" is called "encoder.conv1.weight": Parameter::name holds
// the full name, whether children are registered before or after their parent is. Buffers
// (batch-norm running statistics) are named the same way and are saved in checkpoints next to the
// parameters, but get no gradient.
//
// Layers (nn/layers.h) are modules with one input and one output, Var forward(Var); models
// (nn/voxel_autoencoder.h, nn/grasp_net.h, nn/mdn.h) have their own forward signatures.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/parameter.h"
#include "core/tape.h"
#include "core/tensor.h"

namespace voxgrasp {

// A named tensor that is state but not a parameter (no gradient), e.g. running_mean.
template <typename T>
struct Buffer {
  std::string name;
  Tensor<T> value;
};

template <typename T>
class Module {
 public:
  Module() = default;
  virtual ~Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  // Every parameter of this module and its submodules, depth first in registration order.
  std::vector<Parameter<T>*> parameters();
  std::vector<const Parameter<T>*> parameters() const;
  // Every buffer, same order.
  std::vector<Buffer<T>*> buffers();
  std::vector<const Buffer<T>*> buffers() const;
  // Lookup by full name; nullptr when absent.
  Parameter<T>* find_parameter(const std::string& name);
  Buffer<T>* find_buffer(const std::string& name);
  // Total number of parameter elements.
  Index num_parameters() const;

  // Train / eval mode (recursive): batch norm uses batch statistics in training, running ones in
  // eval. Gradient recording is the tape's business (NoGradGuard), not the module's.
  virtual void train(bool on = true);
  void eval() { train(false); }
  bool is_training() const { return training_; }

  // Zeros every parameter's gradient.
  void zero_grad();

  // Freezing (recursive): with requires_grad false the module's parameters enter the tape as
  // leaves that need no gradient (still referenced, not copied), so backward neither computes
  // nor accumulates their gradients. Use it for frozen encoders and for planning, where only
  // d/dθ is wanted: several threads may then run one shared model on their own tapes (eval mode).
  void set_requires_grad(bool on);
  bool requires_grad() const { return requires_grad_; }
  // Copies parameter values and buffers from a module with the same names and shapes (throws
  // naming the first mismatch). Converts the scalar type.
  template <typename U>
  void copy_state_from(const Module<U>& other);

  // Direct submodules as (local name, module).
  const std::vector<std::pair<std::string, std::unique_ptr<Module<T>>>>& children() const { return children_; }

 protected:
  Parameter<T>& add_parameter(const std::string& name, Tensor<T> value);
  // The tape leaf of one of this module's parameters (honours set_requires_grad).
  Var<T> leaf(Tape<T>& tape, Parameter<T>& p) const;
  Buffer<T>& add_buffer(const std::string& name, Tensor<T> value);
  // Takes ownership and prefixes the child's names with `name` + "."; returns the child.
  template <typename M>
  M* add_module(const std::string& name, std::unique_ptr<M> child) {
    check_new_child(name);
    M* raw = child.get();
    raw->add_prefix(prefix_ + name + ".");
    children_.emplace_back(name, std::move(child));
    return raw;
  }

 private:
  template <typename U>
  friend class Module;
  void add_prefix(const std::string& prefix);
  void check_new_child(const std::string& name) const;

  std::string prefix_;  // full name of this module plus "." ("" at the root)
  std::vector<std::unique_ptr<Parameter<T>>> params_;
  std::vector<std::unique_ptr<Buffer<T>>> buffers_;
  std::vector<std::pair<std::string, std::unique_ptr<Module<T>>>> children_;
  bool training_ = true;
  bool requires_grad_ = true;
};

// A module with one input and one output.
template <typename T>
class Layer : public Module<T> {
 public:
  virtual Var<T> forward(const Var<T>& x) = 0;
  Var<T> operator()(const Var<T>& x) { return forward(x); }
};

// Copies values and buffers by name (scalar type converted); throws naming the first mismatch.
void copy_module_state_check(bool ok, const std::string& what);

template <typename T>
template <typename U>
void Module<T>::copy_state_from(const Module<U>& other) {
  auto mine = parameters();
  auto theirs = other.parameters();
  copy_module_state_check(mine.size() == theirs.size(), "copy_state_from: " + std::to_string(theirs.size()) +
                                                            " parameters, expected " + std::to_string(mine.size()));
  for (size_t i = 0; i < mine.size(); ++i) {
    copy_module_state_check(mine[i]->name == theirs[i]->name && mine[i]->value.shape() == theirs[i]->value.shape(),
                            "copy_state_from: parameter " + std::to_string(i) + " is '" + theirs[i]->name + "' " +
                                theirs[i]->value.shape().str() + ", expected '" + mine[i]->name + "' " +
                                mine[i]->value.shape().str());
    mine[i]->value = theirs[i]->value.template cast<T>();
  }
  auto mb = buffers();
  auto tb = other.buffers();
  copy_module_state_check(mb.size() == tb.size(), "copy_state_from: " + std::to_string(tb.size()) +
                                                      " buffers, expected " + std::to_string(mb.size()));
  for (size_t i = 0; i < mb.size(); ++i) {
    copy_module_state_check(mb[i]->name == tb[i]->name && mb[i]->value.shape() == tb[i]->value.shape(),
                            "copy_state_from: buffer '" + tb[i]->name + "', expected '" + mb[i]->name + "'");
    mb[i]->value = tb[i]->value.template cast<T>();
  }
}

extern template class Module<float>;
extern template class Module<double>;

}  // namespace voxgrasp
