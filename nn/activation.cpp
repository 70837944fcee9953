// Activation / norm names and the activation dispatch.
#include "nn/activation.h"

#include "core/enum_names.h"
#include "core/error.h"
#include "core/ops_elementwise.h"

namespace voxgrasp {

namespace {

// "identity" first: the name written back into configs.
constexpr EnumName<ActivationKind> kActivationNames[] = {
    {ActivationKind::Elu, "elu"},       {ActivationKind::Relu, "relu"},         {ActivationKind::Sigmoid, "sigmoid"},
    {ActivationKind::Tanh, "tanh"},     {ActivationKind::Softplus, "softplus"}, {ActivationKind::Identity, "identity"},
    {ActivationKind::Identity, "none"}, {ActivationKind::Identity, "linear"}};
constexpr EnumName<NormKind> kNormNames[] = {
    {NormKind::Batch, "batch"}, {NormKind::Layer, "layer"}, {NormKind::None, "none"}};

}  // namespace

ActivationKind parse_activation(const std::string& name) {
  return enum_from_name(name, kActivationNames, "unknown activation");
}

const char* activation_name(ActivationKind kind) { return enum_name(kind, kActivationNames); }

NormKind parse_norm(const std::string& name) { return enum_from_name(name, kNormNames, "unknown norm"); }

const char* norm_name(NormKind kind) { return enum_name(kind, kNormNames); }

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
