// GMM log-density composed from core ops: full-covariance Gaussian log-densities (Cholesky
// factors as constants), log-weights, log-sum-exp over components.
#include "nn/gmm_tape.h"

#include "core/error.h"
#include "core/ops_elementwise.h"
#include "core/ops_loss.h"
#include "core/ops_reduce.h"
#include "core/ops_shape.h"

namespace voxgrasp {

template <typename T>
Var<T> gmm_log_density(const Gmm& gmm, const Var<T>& theta) {
  VG_CHECK(!gmm.empty(), "gmm_log_density: empty mixture");
  const Index d = gmm.dim(), k_count = gmm.components();
  VG_CHECK(theta.ndim() == 2 && theta.dim(1) == d,
           "gmm_log_density: theta " << theta.shape() << ", expected [N," << d << "]");
  const Index n = theta.dim(0);
  Tape<T>& tape = theta.tape();
  std::vector<Var<T>> comps;
  Tensor<T> log_w(Shape{k_count});
  for (Index k = 0; k < k_count; ++k) {
    Tensor<T> mu(Shape{d}), l(Shape{d, d});
    for (Index i = 0; i < d; ++i) {
      mu[i] = static_cast<T>(gmm.means()(k, i));
      for (Index j = 0; j < d; ++j) l[i * d + j] = static_cast<T>(gmm.cholesky_factors()[k](i, j));
    }
    Var<T> lp = gaussian_full_log_density(theta, tape.constant(mu), tape.constant(l));
    comps.push_back(reshape(lp, Shape{n, 1}));
    log_w[k] = static_cast<T>(std::log(gmm.weights()[k]));
  }
  Var<T> all = k_count == 1 ? comps[0] : concat<T>(comps, 1);  // [N, K]
  return logsumexp(all + tape.constant(log_w), 1);             // [N]
}

template Var<float> gmm_log_density(const Gmm&, const Var<float>&);
template Var<double> gmm_log_density(const Gmm&, const Var<double>&);

}  // namespace voxgrasp
