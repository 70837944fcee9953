// Activation and normalisation kinds named in model configs ("elu", "relu", ...; "batch",
// "layer", "none"), and applying an activation on the tape.
#pragma once

#include <string>

#include "core/tape.h"

namespace voxgrasp {

enum class ActivationKind { Elu, Relu, Sigmoid, Tanh, Softplus, Identity };
enum class NormKind { None, Batch, Layer };

// "elu", "relu", "sigmoid", "tanh", "softplus", "identity" (also "none", "linear").
ActivationKind parse_activation(const std::string& name);
const char* activation_name(ActivationKind kind);
// "batch", "layer", "none".
NormKind parse_norm(const std::string& name);
const char* norm_name(NormKind kind);

// y = act(x) elementwise.
template <typename T>
Var<T> apply_activation(const Var<T>& x, ActivationKind kind);

}  // namespace voxgrasp
