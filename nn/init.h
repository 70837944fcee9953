// Weight initialisation, seeded through core/random.h.
//  - He (Kaiming) normal: std = sqrt(2 / fan_in), for layers followed by ReLU / ELU.
//  - Xavier (Glorot) uniform: U(−a, a), a = sqrt(6 / (fan_in + fan_out)), for linear heads and
//    layers followed by sigmoid / tanh / identity.
#pragma once

#include "core/random.h"
#include "core/tensor.h"
#include "nn/activation.h"

namespace voxgrasp {

enum class InitKind { He, Xavier };

// The usual choice for a layer followed by `next`: He for ReLU / ELU / softplus, else Xavier.
InitKind init_for(ActivationKind next);

template <typename T>
Tensor<T> he_normal(const Shape& shape, Index fan_in, Rng& rng);
template <typename T>
Tensor<T> xavier_uniform(const Shape& shape, Index fan_in, Index fan_out, Rng& rng);
template <typename T>
Tensor<T> init_weight(InitKind kind, const Shape& shape, Index fan_in, Index fan_out, Rng& rng);

}  // namespace voxgrasp
