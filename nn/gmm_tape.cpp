// GMM log-density on the tape: one fused mixture node (core/ops_fused.h), the mixture's log-weights,
// means and precision factors (the inverses of its Cholesky factors) as constants.
#include "nn/gmm_tape.h"

#include <cmath>
#include "core/error.h"

#include "core/ops_fused.h"

namespace voxgrasp {

template <typename T>
Var<T> gmm_log_density(const Gmm& gmm, const Var<T>& theta) {
  VG_CHECK(!gmm.empty(), "gmm_log_density: empty mixture");
  const Index d = gmm.dim(), k_count = gmm.components();
  VG_CHECK(theta.ndim() == 2 && theta.dim(1) == d,
           "gmm_log_density: theta " << theta.shape() << ", expected [N," << d << "]");
  Tape<T>& tape = theta.tape();
  Tensor<T> log_w(Shape{k_count}), mu(Shape{k_count, d}), u(Shape{k_count, d, d});
  for (Index k = 0; k < k_count; ++k) {
    log_w[k] = static_cast<T>(std::log(gmm.weights()[k]));
    // U_k = L_k⁻¹ (Σ_k⁻¹ = U_kᵀ U_k), lower triangular, in double.
    const Eigen::MatrixXd& L = gmm.cholesky_factors()[k];
    const Eigen::MatrixXd U =
        L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(d, d)).triangularView<Eigen::Lower>();
    for (Index i = 0; i < d; ++i) {
      mu[k * d + i] = static_cast<T>(gmm.means()(k, i));
      for (Index j = 0; j < d; ++j) u[(k * d + i) * d + j] = static_cast<T>(U(i, j));
    }
  }
  return gaussian_mixture_full_log_density(theta, tape.constant(log_w), tape.constant(mu), tape.constant(u));
}

template Var<float> gmm_log_density(const Gmm&, const Var<float>&);
template Var<double> gmm_log_density(const Gmm&, const Var<double>&);

}  // namespace voxgrasp
