// The GMM's log-density on the tape, differentiable in θ (for MAP inference with a GMM prior).
// The mixture's parameters enter as constants (no gradient, no backward work).
//
//   Var<double> theta = tape.input(theta0);                 // [N, D]
//   Var<double> lp = gmm_log_density(gmm, theta);           // [N]
//   tape.backward(sum(lp));  tape.grad(theta);              // d log p / dθ
#pragma once

#include "core/tape.h"
#include "nn/gmm.h"

namespace voxgrasp {

// log Σ_k w_k N(θ_n | μ_k, L_k L_kᵀ) for each row of theta [N, D] -> [N].
template <typename T>
Var<T> gmm_log_density(const Gmm& gmm, const Var<T>& theta);

}  // namespace voxgrasp
