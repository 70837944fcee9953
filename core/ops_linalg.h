// Matrix products with forward and backward (Eigen GEMM).
#pragma once

#include "core/tape.h"

namespace voxgrasp {

// [M, K] x [K, N] -> [M, N].
template <typename T>
Var<T> matmul(const Var<T>& a, const Var<T>& b);
// Fully connected layer: x [N, in], weight [out, in] -> x·weightᵀ [N, out].
template <typename T>
Var<T> linear(const Var<T>& x, const Var<T>& weight);
// Same plus bias [out].
template <typename T>
Var<T> linear(const Var<T>& x, const Var<T>& weight, const Var<T>& bias);

}  // namespace voxgrasp
