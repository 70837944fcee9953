// Parameters live outside the tape: a name, a value tensor and a gradient tensor of the same shape.
// A tape leaf made with Tape::param(&p) reads p.value without copying and its backward
// accumulates (+=) into p.grad; optimizers read p.grad and call zero_grad().
#pragma once

#include <string>
#include <utility>

#include "core/tensor.h"

namespace voxgrasp {

template <typename T>
struct Parameter {
  std::string name;  // hierarchical, e.g. "encoder.conv1.weight"
  Tensor<T> value;
  Tensor<T> grad;  // same shape as value; accumulated by backward

  Parameter() = default;
  Parameter(std::string name_, Tensor<T> value_)
      : name(std::move(name_)), value(std::move(value_)), grad(Tensor<T>::zeros(value.shape())) {}

  const Shape& shape() const { return value.shape(); }
  Index size() const { return value.size(); }
  // Sets grad to zeros of the value's shape (resizing it if the value was reshaped or replaced).
  void zero_grad() {
    if (grad.shape() != value.shape()) grad.resize(value.shape());
    grad.set_zero();
  }
};

using ParameterF = Parameter<float>;
using ParameterD = Parameter<double>;

}  // namespace voxgrasp
