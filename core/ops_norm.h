// Normalisation ops with forward and backward: batch norm (features and channels), layer norm.
#pragma once

#include "core/tape.h"

namespace voxgrasp {

// Makes T non-deduced, so nullptr can be passed for the running statistics.
template <typename T>
struct NonDeduced {
  using type = T;
};

struct BatchNormOptions {
  bool training = true;   // batch statistics (and running-average update) vs running statistics
  double momentum = 0.1;  // running = (1 − momentum)·running + momentum·batch
  double eps = 1e-5;
};

// Batch norm over axis 1: x [N, F] (per feature) or [B, C, D, H, W] (per channel, statistics
// over B·D·H·W). gamma and beta are [C] (either may be an invalid Var() for none).
// Training: y = gamma·(x − mean)/sqrt(var + eps) + beta with the batch mean and biased variance;
// when running_mean / running_var ([C], buffers owned by the caller) are given they are updated
// with the batch mean and the unbiased variance (PyTorch's convention); the update is not part of
// the gradient. Eval: the running statistics are used (both required) and are constants.
template <typename T>
Var<T> batch_norm(const Var<T>& x, const Var<T>& gamma, const Var<T>& beta,
                  typename NonDeduced<Tensor<T>>::type* running_mean, typename NonDeduced<Tensor<T>>::type* running_var,
                  const BatchNormOptions& opt = {});

// Layer norm: each sample (index along axis 0) normalised over all its other elements, then
// y = gamma·x̂ + beta with gamma, beta of x's shape without axis 0 (e.g. [F] for [N, F]);
// either may be an invalid Var() for none.
template <typename T>
Var<T> layer_norm(const Var<T>& x, const Var<T>& gamma, const Var<T>& beta, double eps = 1e-5);

}  // namespace voxgrasp
