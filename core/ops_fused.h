// Fused ops for small graphs, where one node replaces a chain of tiny ones (the planner's
// objective, the mixture priors): each has its own forward and backward, like every other op.
//
//   linear_bn_act(x, w, b, gamma, beta, &running_mean, &running_var, {Act::Elu})
//       = act(gamma · (x·wᵀ + b − running_mean) / sqrt(running_var + eps) + beta)   [N, out]
//     (linear + eval-mode batch norm + activation; without running statistics: act(x·wᵀ + b))
//   gaussian_mixture_diag_log_density(x, logits, means, log_scales)
//       = log Σ_k softmax(logits)_k N(x; means_k, diag(exp(2·log_scales_k)))        [N]
//   gaussian_mixture_full_log_density(x, log_weights, means, U)
//       = log Σ_k exp(log_weights_k) N(x; means_k, (U_kᵀ U_k)⁻¹)                     [N]
//     (U_k: the lower Cholesky factor's inverse, L_k⁻¹ for Σ_k = L_k L_kᵀ)
//   neg_log_posterior(logit, log_prior, w) = −log σ(logit) − w · log_prior      (elementwise)
//     (the MAP planning cost of plan/objective.h in one node)
#pragma once

#include "core/ops_norm.h"  // NonDeduced
#include "core/tape.h"

namespace voxgrasp {

// The activation of a fused op (the same functions as core/ops_elementwise.h).
enum class Act { Identity, Relu, Elu, Sigmoid, Tanh, Softplus };

struct LinearBnActOptions {
  Act act = Act::Identity;
  double alpha = 1.0;  // ELU's alpha
  double eps = 1e-5;   // batch norm's eps
};

// x [N, in], w [out, in], b [out] (invalid Var: none), gamma, beta [out] (invalid: 1 and 0),
// running_mean, running_var [out] (both null: no batch norm; read at every forward, like
// batch_norm's in eval mode) -> [N, out]. Gradients for x, w, b, gamma and beta.
template <typename T>
Var<T> linear_bn_act(const Var<T>& x, const Var<T>& w, const Var<T>& b, const Var<T>& gamma, const Var<T>& beta,
                     const typename NonDeduced<Tensor<T>>::type* running_mean,
                     const typename NonDeduced<Tensor<T>>::type* running_var, const LinearBnActOptions& opt);

// x [N, D]; logits [N, K] or [1, K] (mixture weights = softmax over K); means and log_scales
// [N, K·D] or [1, K·D] (component k in columns [k·D, (k+1)·D)) -> [N]. Rows of size 1 are shared
// by every row of x. Gradients for all four inputs.
template <typename T>
Var<T> gaussian_mixture_diag_log_density(const Var<T>& x, const Var<T>& logits, const Var<T>& means,
                                         const Var<T>& log_scales);

// x [N, D]; log_weights [K] (log w_k, used as given); means [K, D]; U [K, D, D] lower-triangular
// precision factors, Σ_k⁻¹ = U_kᵀ U_k, with a positive diagonal (upper triangles not read) -> [N].
// Each component costs two triangular products per row (forward and backward), no solve.
// Gradients for x, means and log_weights; U must not need a gradient (checked).
template <typename T>
Var<T> gaussian_mixture_full_log_density(const Var<T>& x, const Var<T>& log_weights, const Var<T>& means,
                                         const Var<T>& U);

// logit and log_prior with the same number of values -> logit's shape: softplus(−logit) − w·log_prior.
// Gradients for both.
template <typename T>
Var<T> neg_log_posterior(const Var<T>& logit, const Var<T>& log_prior, double prior_weight);

}  // namespace voxgrasp
