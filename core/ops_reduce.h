// Reductions with forward and backward: sum, mean, log-sum-exp.
#pragma once

#include "core/tape.h"

namespace voxgrasp {

// Sum / mean of all elements: a scalar (0-dim, one element).
template <typename T>
Var<T> sum(const Var<T>& x);
template <typename T>
Var<T> mean(const Var<T>& x);
// Sum / mean along one axis (negative counts from the end). keepdim keeps the axis with size 1
// (e.g. [N,K] -> [N,1], which broadcasts back against [N,K]); otherwise it is removed ([N]).
template <typename T>
Var<T> sum(const Var<T>& x, int axis, bool keepdim = false);
template <typename T>
Var<T> mean(const Var<T>& x, int axis, bool keepdim = false);
// log Σ exp(x) along an axis, stable (max subtracted).
template <typename T>
Var<T> logsumexp(const Var<T>& x, int axis, bool keepdim = false);

}  // namespace voxgrasp
