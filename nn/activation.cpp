// Activation / norm names and the activation dispatch.
#include "nn/activation.h"

#include "core/error.h"
#include "core/ops_elementwise.h"

namespace voxgrasp {

ActivationKind parse_activation(const std::string& name) {
  if (name == "elu") return ActivationKind::Elu;
  if (name == "relu") return ActivationKind::Relu;
  if (name == "sigmoid") return ActivationKind::Sigmoid;
  if (name == "tanh") return ActivationKind::Tanh;
  if (name == "softplus") return ActivationKind::Softplus;
  if (name == "identity" || name == "none" || name == "linear") return ActivationKind::Identity;
  VG_FAIL("activation '" << name
                         << "' is unknown, expected elu, relu, sigmoid, tanh, softplus or identity");
}

const char* activation_name(ActivationKind kind) {
  switch (kind) {
    case ActivationKind::Elu: return "elu";
    case ActivationKind::Relu: return "relu";
    case ActivationKind::Sigmoid: return "sigmoid";
    case ActivationKind::Tanh: return "tanh";
    case ActivationKind::Softplus: return "softplus";
    case ActivationKind::Identity: return "identity";
  }
  return "?";
}

NormKind parse_norm(const std::string& name) {
  if (name == "batch") return NormKind::Batch;
  if (name == "layer") return NormKind::Layer;
  if (name == "none") return NormKind::None;
  VG_FAIL("norm '" << name << "' is unknown, expected batch, layer or none");
}

const char* norm_name(NormKind kind) {
  switch (kind) {
    case NormKind::None: return "none";
    case NormKind::Batch: return "batch";
    case NormKind::Layer: return "layer";
  }
  return "?";
}

template <typename T>
Var<T> apply_activation(const Var<T>& x, ActivationKind kind) {
  switch (kind) {
    case ActivationKind::Elu: return elu(x);
    case ActivationKind::Relu: return relu(x);
    case ActivationKind::Sigmoid: return sigmoid(x);
    case ActivationKind::Tanh: return tanh(x);
    case ActivationKind::Softplus: return softplus(x);
    case ActivationKind::Identity: return x;
  }
  return x;
}

template Var<float> apply_activation(const Var<float>&, ActivationKind);
template Var<double> apply_activation(const Var<double>&, ActivationKind);

}  // namespace voxgrasp
