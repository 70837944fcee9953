// Losses and log-densities with forward and backward.
#pragma once

#include "core/tape.h"

namespace voxgrasp {

enum class Reduction { None, Mean, Sum };

// Sigmoid cross-entropy from logits against targets z in [0, 1] (same shape), numerically stable
// (TensorFlow's weighted_cross_entropy_with_logits):
//   l = (1 − z)·x + (1 + (w − 1)·z)·log(1 + exp(−x)),   w = pos_weight (1: unweighted).
// Reduction::None returns the elementwise losses; Mean / Sum a scalar.
template <typename T>
Var<T> sigmoid_cross_entropy(const Var<T>& logits, const Var<T>& targets, Reduction reduction = Reduction::Mean,
                             double pos_weight = 1.0);

// (a − b)² elementwise (same shape), then reduced.
template <typename T>
Var<T> squared_error(const Var<T>& a, const Var<T>& b, Reduction reduction = Reduction::Mean);

// Log-density of diagonal Gaussians, one per row:
//   Σ_d [ −½((x − mu)/exp(log_scale))² − log_scale − ½·log 2π ].
// x, mu and log_scale are each [N, D] or [D] (shared by all rows); the result is [N].
template <typename T>
Var<T> gaussian_diag_log_density(const Var<T>& x, const Var<T>& mu, const Var<T>& log_scale);

// Log-density of x under N(mu, L·Lᵀ), one per row: x, mu each [N, D] or [D]; L [D, D] the
// Cholesky factor (lower triangular, positive diagonal; its upper triangle is ignored and gets a
// zero gradient). Result [N]: −½‖L⁻¹(x − mu)‖² − Σ log L_ii − (D/2)·log 2π.
template <typename T>
Var<T> gaussian_full_log_density(const Var<T>& x, const Var<T>& mu, const Var<T>& L);

}  // namespace voxgrasp
