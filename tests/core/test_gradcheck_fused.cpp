// Gradcheck.<Op> for the fused ops (core/ops_fused.h) in double, and their values against the
// chains of ops they replace.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/gradcheck.h"
#include "core/ops.h"
#include "gradcheck_expect.h"
#include "test_util.h"

namespace voxgrasp {
namespace {

using test::away_from_zero;
using test::uniform;
using Ins = std::vector<VarD>;

const Act kActs[] = {Act::Identity, Act::Relu, Act::Elu, Act::Sigmoid, Act::Tanh, Act::Softplus};

VarD chain_act(const VarD& u, Act act, double alpha) {
  switch (act) {
    case Act::Identity: return u;
    case Act::Relu: return relu(u);
    case Act::Elu: return elu(u, alpha);
    case Act::Sigmoid: return sigmoid(u);
    case Act::Tanh: return tanh(u);
    case Act::Softplus: return softplus(u);
  }
  return u;
}

// x [N, 5] → [N, 3]; the weights are chosen so that no pre-activation sits near ReLU's kink.
void check_linear_bn_act(Index N, bool bn, bool bias, std::uint64_t seed) {
  const Index in = 5, out = 3;
  Tensor<double> rm = uniform({out}, seed + 5), rv = uniform({out}, seed + 6, 0.5, 2.0);
  for (Act act : kActs) {
    LinearBnActOptions opt;
    opt.act = act;
    opt.alpha = 0.7;
    const std::string name = std::string("linear_bn_act_") + std::to_string(static_cast<int>(act)) + (bn ? "_bn" : "") +
                             (bias ? "_bias" : "") + "_N" + std::to_string(N);
    std::vector<GradcheckInput> ins{{"x", away_from_zero({N, in}, seed, 0.3, 1.0)},
                                    {"w", away_from_zero({out, in}, seed + 1, 0.3, 1.0)}};
    if (bias) ins.push_back({"b", uniform({out}, seed + 2)});
    if (bn) {
      ins.push_back({"gamma", uniform({out}, seed + 3, 0.5, 1.5)});
      ins.push_back({"beta", uniform({out}, seed + 4)});
    }
    auto f = [&](TapeD&, const Ins& v) {
      size_t k = 2;
      VarD b = bias ? v[k++] : VarD();
      VarD g = bn ? v[k++] : VarD();
      VarD be = bn ? v[k] : VarD();
      return linear_bn_act(v[0], v[1], b, g, be, bn ? &rm : nullptr, bn ? &rv : nullptr, opt);
    };
    EXPECT_GRADCHECK(gradcheck(name, f, ins));
    // The value equals linear → batch_norm (eval) → activation.
    TapeD t;
    std::vector<VarD> v;
    for (const GradcheckInput& i : ins) v.push_back(t.input(i.value));
    VarD fused = f(t, v);
    size_t k = 2;
    VarD u = bias ? linear(v[0], v[1], v[k++]) : linear(v[0], v[1]);
    if (bn) {
      BatchNormOptions bo;
      bo.training = false;
      u = batch_norm(u, v[k], v[k + 1], &rm, &rv, bo);
    }
    VarD chain = chain_act(u, act, opt.alpha);
    for (Index i = 0; i < fused.size(); ++i) EXPECT_NEAR(fused.value()[i], chain.value()[i], 1e-12) << name;
  }
}

TEST(Gradcheck, LinearBnAct) {
  check_linear_bn_act(1, true, true, 200);
  check_linear_bn_act(4, true, true, 210);
  check_linear_bn_act(3, true, false, 220);
  check_linear_bn_act(3, false, true, 230);
  check_linear_bn_act(1, false, false, 240);
}

TEST(LinearBnAct, RejectsGammaWithoutStatistics) {
  TapeD t;
  VarD x = t.input(uniform({2, 3}, 1)), w = t.input(uniform({4, 3}, 2)), g = t.input(uniform({4}, 3));
  EXPECT_THROW(linear_bn_act(x, w, VarD(), g, VarD(), nullptr, nullptr, {}), Error);
  VarD bad = t.input(uniform({4, 2}, 4));
  EXPECT_THROW(linear_bn_act(x, bad, VarD(), VarD(), VarD(), nullptr, nullptr, {}), Error);
}

// The diagonal mixture against the chain Mdn::log_density used: per-component Gaussians,
// log-softmax of the logits, log-sum-exp.
VarD diag_chain(const VarD& x, const VarD& logits, const VarD& means, const VarD& ls, Index K, Index D) {
  std::vector<VarD> comps;
  const Index N = x.dim(0);
  for (Index k = 0; k < K; ++k)
    comps.push_back(
        reshape(gaussian_diag_log_density(x, slice_cols(means, k * D, D), slice_cols(ls, k * D, D)), Shape{N, 1}));
  VarD lp = K == 1 ? comps[0] : concat<double>(comps, 1);
  return logsumexp(lp + (logits - logsumexp(logits, 1, true)), 1);
}

TEST(Gradcheck, GaussianMixtureDiagLogDensity) {
  const Index N = 4, K = 3, D = 5;
  auto f = [](TapeD&, const Ins& in) { return gaussian_mixture_diag_log_density(in[0], in[1], in[2], in[3]); };
  EXPECT_GRADCHECK(gradcheck("gaussian_mixture_diag_log_density", f,
                             {{"x", uniform({N, D}, 300)},
                              {"logits", uniform({N, K}, 301)},
                              {"means", uniform({N, K * D}, 302)},
                              {"log_scales", uniform({N, K * D}, 303, -0.7, 0.3)}}));
  EXPECT_GRADCHECK(gradcheck("gaussian_mixture_diag_log_density_shared_rows", f,
                             {{"x", uniform({N, D}, 304)},
                              {"logits", uniform({1, K}, 305)},
                              {"means", uniform({1, K * D}, 306)},
                              {"log_scales", uniform({1, K * D}, 307, -0.7, 0.3)}}));
  EXPECT_GRADCHECK(gradcheck("gaussian_mixture_diag_log_density_one_component", f,
                             {{"x", uniform({2, D}, 308)},
                              {"logits", uniform({2, 1}, 309)},
                              {"means", uniform({2, D}, 310)},
                              {"log_scales", uniform({2, D}, 311, -0.7, 0.3)}}));
  TapeD t;
  VarD x = t.input(uniform({N, D}, 312)), lg = t.input(uniform({N, K}, 313)), mu = t.input(uniform({N, K * D}, 314)),
       ls = t.input(uniform({N, K * D}, 315, -0.7, 0.3));
  VarD fused = gaussian_mixture_diag_log_density(x, lg, mu, ls);
  VarD chain = diag_chain(x, lg, mu, ls, K, D);
  for (Index i = 0; i < N; ++i) EXPECT_NEAR(fused.value()[i], chain.value()[i], 1e-12);
}

// K lower-triangular factors [K, D, D] with a positive diagonal (upper triangle left random: ignored).
Tensor<double> cholesky_factors(Index K, Index D, std::uint64_t seed) {
  Tensor<double> L = uniform({K, D, D}, seed, -0.4, 0.4);
  for (Index k = 0; k < K; ++k)
    for (Index i = 0; i < D; ++i) L[(k * D + i) * D + i] = 0.6 + 0.2 * static_cast<double>(i + k);
  return L;
}

// The precision factors U_k = L_k⁻¹ [K, D, D] of lower factors L (upper triangles read as zero).
Tensor<double> precision_factors(const Tensor<double>& L, Index K, Index D) {
  Tensor<double> U({K, D, D});
  for (Index k = 0; k < K; ++k) {
    Eigen::MatrixXd Lk = Eigen::MatrixXd::Zero(D, D);
    for (Index i = 0; i < D; ++i)
      for (Index j = 0; j <= i; ++j) Lk(i, j) = L[(k * D + i) * D + j];
    const Eigen::MatrixXd Uk = Lk.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(D, D));
    for (Index i = 0; i < D; ++i)
      for (Index j = 0; j < D; ++j) U[(k * D + i) * D + j] = j <= i ? Uk(i, j) : 0.7;  // upper: not read
  }
  return U;
}

TEST(Gradcheck, GaussianMixtureFullLogDensity) {
  const Index N = 3, K = 2, D = 4;
  Tensor<double> L = cholesky_factors(K, D, 320);
  const Tensor<double> U = precision_factors(L, K, D);
  auto f = [&](TapeD& t, const Ins& in) {
    return gaussian_mixture_full_log_density(in[0], in[1], in[2], t.constant(U));
  };
  EXPECT_GRADCHECK(gradcheck(
      "gaussian_mixture_full_log_density", f,
      {{"x", uniform({N, D}, 321)}, {"log_weights", uniform({K}, 322, -1.5, -0.2)}, {"means", uniform({K, D}, 323)}}));
  // Against per-component gaussian_full_log_density on L + log-sum-exp (upper triangles zeroed there).
  TapeD t;
  VarD x = t.input(uniform({N, D}, 324)), lw = t.input(uniform({K}, 325, -1.5, -0.2)),
       mu = t.input(uniform({K, D}, 326));
  VarD fused = gaussian_mixture_full_log_density(x, lw, mu, t.constant(U));
  std::vector<VarD> comps;
  for (Index k = 0; k < K; ++k) {
    Tensor<double> Lk({D, D}), mk({D});
    for (Index i = 0; i < D; ++i)
      for (Index j = 0; j < D; ++j) Lk[i * D + j] = j <= i ? L[(k * D + i) * D + j] : 0.0;
    comps.push_back(reshape(gaussian_full_log_density(x, slice(mu, 0, k, 1), t.constant(Lk)), Shape{N, 1}));
  }
  VarD chain = logsumexp(concat<double>(comps, 1) + lw, 1);
  for (Index i = 0; i < N; ++i) EXPECT_NEAR(fused.value()[i], chain.value()[i], 1e-12);
}

// The log-determinant is cached per diagonal: a new factor set by set_value must be seen.
TEST(GaussianMixtureFullLogDensity, ReplaySeesANewFactor) {
  const Index K = 2, D = 3;
  const Tensor<double> U1 = precision_factors(cholesky_factors(K, D, 330), K, D);
  const Tensor<double> U2 = precision_factors(cholesky_factors(K, D, 331), K, D);
  Tensor<double> U3 = U1;
  U3[(1 * D + 2) * D + 2] *= 1.5;  // one diagonal entry only
  TapeD t;
  VarD x = t.input(uniform({2, D}, 332)), lw = t.constant(uniform({K}, 333, -1.5, -0.2)),
       mu = t.constant(uniform({K, D}, 334));
  VarD u = t.constant(U1);
  VarD y = gaussian_mixture_full_log_density(x, lw, mu, u);
  for (const Tensor<double>* next : std::vector<const Tensor<double>*>{&U2, &U3, &U1}) {
    t.set_value(u, *next);
    t.replay();
    TapeD fresh;
    VarD expected = gaussian_mixture_full_log_density(fresh.input(x.value()), fresh.constant(lw.value()),
                                                      fresh.constant(mu.value()), fresh.constant(*next));
    for (Index i = 0; i < 2; ++i) EXPECT_EQ(y.value()[i], expected.value()[i]);
  }
}

TEST(Gradcheck, NegLogPosterior) {
  auto f = [](TapeD&, const Ins& in) { return neg_log_posterior(in[0], in[1], 0.5); };
  // Logits on both sides of 0 and far out (the stable branches).
  Tensor<double> logits = uniform({5}, 340, -3.0, 3.0);
  logits[0] = -30.0;
  logits[1] = 25.0;
  EXPECT_GRADCHECK(gradcheck("neg_log_posterior", f, {{"logit", logits}, {"log_prior", uniform({5}, 341, -9.0, 2.0)}}));
  // The value of softplus(−logit) − log_prior·w on the elementwise ops, bit for bit.
  TapeD t;
  VarD l = t.input(logits), lp = t.input(uniform({5}, 342, -9.0, 2.0));
  VarD fused = neg_log_posterior(l, lp, 0.5);
  VarD chain = softplus(neg(l)) - lp * 0.5;
  for (Index i = 0; i < 5; ++i) EXPECT_EQ(fused.value()[i], chain.value()[i]) << i;
  VarD a = t.input(uniform({1, 1}, 343));
  EXPECT_THROW(neg_log_posterior(a, lp, 0.5), Error);  // 1 value against 5
}

TEST(GaussianMixtureFullLogDensity, RejectsAFactorThatNeedsAGradient) {
  TapeD t;
  VarD x = t.input(uniform({2, 3}, 1)), lw = t.input(uniform({2}, 2)), mu = t.input(uniform({2, 3}, 3));
  EXPECT_THROW(gaussian_mixture_full_log_density(x, lw, mu, t.input(cholesky_factors(2, 3, 4))), Error);
  Tensor<double> bad = cholesky_factors(2, 3, 5);
  bad[0] = -1.0;
  EXPECT_THROW(gaussian_mixture_full_log_density(x, lw, mu, t.constant(bad)), Error);
}

}  // namespace
}  // namespace voxgrasp
