// GMM with EM: parameter recovery on a known 14-D two-component mixture, monotone EM,
// restarts, densities, gradients, sampling and the overhead component.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "core/error.h"
#include "core/ops_reduce.h"
#include "core/random.h"
#include "nn/gmm.h"
#include "nn/gmm_tape.h"

namespace voxgrasp {
namespace {

constexpr int kDim = 14;

// A random SPD matrix with standard deviations in [lo, hi] and moderate correlations.
Eigen::MatrixXd random_covariance(Rng& rng, double lo, double hi) {
  Eigen::MatrixXd a(kDim, kDim);
  for (int i = 0; i < kDim; ++i)
    for (int j = 0; j < kDim; ++j) a(i, j) = rng.normal();
  Eigen::MatrixXd corr = a * a.transpose() / kDim + Eigen::MatrixXd::Identity(kDim, kDim);
  Eigen::VectorXd s = corr.diagonal().array().rsqrt();
  corr = s.asDiagonal() * corr * s.asDiagonal();
  Eigen::VectorXd sd(kDim);
  for (int i = 0; i < kDim; ++i) sd[i] = rng.uniform(lo, hi);
  return sd.asDiagonal() * corr * sd.asDiagonal();
}

struct Truth {
  Eigen::VectorXd weights;
  Eigen::MatrixXd means;
  std::vector<Eigen::MatrixXd> cov;
};

// Side grasps around palm z = 0.02, overhead grasps around palm z = 0.16 (metres).
Truth make_truth() {
  Rng rng(7);
  Truth t;
  t.weights = Eigen::Vector2d(0.35, 0.65);
  t.means.resize(2, kDim);
  for (int j = 0; j < kDim; ++j) {
    t.means(0, j) = rng.uniform(-0.3, 0.3);
    t.means(1, j) = rng.uniform(-0.3, 0.3);
  }
  t.means(0, 2) = 0.02;
  t.means(1, 2) = 0.16;
  t.cov = {random_covariance(rng, 0.02, 0.06), random_covariance(rng, 0.02, 0.06)};
  return t;
}

Eigen::MatrixXd draw(const Truth& t, int n, std::uint64_t seed) {
  Gmm g(t.weights, t.means, t.cov);
  Rng rng(seed);
  Eigen::MatrixXd x(n, kDim);
  for (int i = 0; i < n; ++i) x.row(i) = g.sample(rng).transpose();
  return x;
}

TEST(Gmm, RecoversKnownTwoComponentMixture) {
  const Truth t = make_truth();
  const Eigen::MatrixXd x = draw(t, 6000, 11);
  GmmOptions opt;
  opt.restarts = 3;
  GmmFitSummary summary;
  const Gmm g = Gmm::fit(x, opt, &summary);
  ASSERT_EQ(g.components(), 2);
  ASSERT_EQ(g.dim(), kDim);
  EXPECT_TRUE(summary.converged) << summary.str();
  // Match components by palm z.
  const int over = g.overhead_component();
  const int side = g.side_component();
  ASSERT_NE(over, side);
  EXPECT_NEAR(g.weights()[side], 0.35, 0.02);
  EXPECT_NEAR(g.weights()[over], 0.65, 0.02);
  const int fitted[2] = {side, over};
  for (int k = 0; k < 2; ++k) {
    const int f = fitted[k];
    const double mean_err = (g.means().row(f) - t.means.row(k)).cwiseAbs().maxCoeff();
    EXPECT_LT(mean_err, 0.01) << "component " << k;
    const double cov_rel = (g.covariances()[f] - t.cov[k]).norm() / t.cov[k].norm();
    EXPECT_LT(cov_rel, 0.1) << "component " << k;
  }
  // The fitted mixture explains held-out data about as well as the truth.
  const Eigen::MatrixXd held = draw(t, 2000, 12);
  const Gmm truth(t.weights, t.means, t.cov);
  EXPECT_NEAR(g.mean_log_likelihood(held), truth.mean_log_likelihood(held), 0.1);
}

// Three overlapping clusters in 3-D (fitted with two components, EM takes many iterations).
Eigen::MatrixXd three_clusters(int n, std::uint64_t seed, double sd) {
  Rng rng(seed);
  Eigen::MatrixXd x(n, 3);
  for (int i = 0; i < n; ++i) {
    const int c = i % 3;
    x(i, 0) = rng.normal(c == 1 ? 1.0 : 0.0, sd);
    x(i, 1) = rng.normal(c == 2 ? 1.0 : 0.0, sd);
    x(i, 2) = rng.normal(0.0, sd);
  }
  return x;
}

TEST(Gmm, LogLikelihoodNeverDecreasesBetweenIterations) {
  const Truth t = make_truth();
  const Eigen::MatrixXd datasets[2] = {draw(t, 3000, 21), three_clusters(1500, 22, 0.4)};
  int checked = 0;
  for (const Eigen::MatrixXd& x : datasets) {
    GmmOptions opt;
    opt.restarts = 4;
    opt.kmeans_iterations = 0;  // seeding only: more EM iterations to check
    opt.tol = 1e-10;
    GmmFitSummary summary;
    Gmm::fit(x, opt, &summary);
    ASSERT_EQ(summary.restart_histories.size(), 4u);
    for (const auto& h : summary.restart_histories) {
      for (size_t i = 1; i < h.size(); ++i) {
        EXPECT_GE(h[i], h[i - 1] - 1e-12) << "iteration " << i;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(Gmm, SummaryLogLikelihoodIsThatOfReturnedModel) {
  const Truth t = make_truth();
  const Eigen::MatrixXd x = draw(t, 2000, 31);
  GmmFitSummary summary;
  const Gmm g = Gmm::fit(x, {}, &summary);
  EXPECT_NEAR(g.mean_log_likelihood(x), summary.mean_log_likelihood, 1e-9);
  EXPECT_DOUBLE_EQ(summary.history.back(), summary.mean_log_likelihood);
}

// Three clusters fitted with two components: initialisations differ, so restarts matter.
TEST(Gmm, RestartsNeverReturnWorseThanTheFirst) {
  const Eigen::MatrixXd x = three_clusters(1500, 5, 0.1);
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    GmmOptions one;
    one.restarts = 1;
    one.seed = seed;
    GmmOptions many = one;
    many.restarts = 6;
    GmmFitSummary s1, s6;
    Gmm::fit(x, one, &s1);
    const Gmm g6 = Gmm::fit(x, many, &s6);
    ASSERT_EQ(s6.restart_log_likelihoods.size(), 6u);
    // Restart 0 of the many-restart fit is the one-restart fit (same stream).
    EXPECT_DOUBLE_EQ(s6.restart_log_likelihoods[0], s1.mean_log_likelihood);
    EXPECT_GE(s6.mean_log_likelihood, s1.mean_log_likelihood);
    for (double ll : s6.restart_log_likelihoods) EXPECT_GE(s6.mean_log_likelihood, ll);
    EXPECT_NEAR(g6.mean_log_likelihood(x), s6.mean_log_likelihood, 1e-9);
  }
}

TEST(Gmm, LogDensityMatchesDirectFormula) {
  const Truth t = make_truth();
  const Gmm g(t.weights, t.means, t.cov);
  Rng rng(3);
  Eigen::VectorXd x = t.means.row(0).transpose();
  for (int i = 0; i < kDim; ++i) x[i] += rng.normal(0.0, 0.05);
  double p = 0.0;
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd d = x - t.means.row(k).transpose();
    const double maha = d.dot(t.cov[k].inverse() * d);
    p += t.weights[k] * std::exp(-0.5 * maha) / std::sqrt(std::pow(2.0 * M_PI, kDim) * t.cov[k].determinant());
  }
  EXPECT_NEAR(g.log_density(x), std::log(p), 1e-9);
  const Eigen::MatrixXd r = g.responsibilities(Eigen::MatrixXd(x.transpose()));
  EXPECT_NEAR(r.sum(), 1.0, 1e-12);
  EXPECT_GT(r(0, 0), r(0, 1));
}

// The gradient of the tape-side log-density (nn/gmm_tape.h) against central differences of the
// plain log-density.
TEST(Gmm, TapeGradientMatchesFiniteDifferences) {
  const Truth t = make_truth();
  const Gmm g(t.weights, t.means, t.cov);
  // A point between the components, where both responsibilities matter.
  Eigen::VectorXd x = 0.5 * (t.means.row(0) + t.means.row(1)).transpose();
  TapeD tape;
  TensorD xt(Shape{1, kDim});
  for (int i = 0; i < kDim; ++i) xt[i] = x[i];
  VarD xv = tape.input(xt);
  VarD lp = gmm_log_density(g, xv);
  EXPECT_NEAR(lp.value()[0], g.log_density(x), 1e-10);
  tape.backward(sum(lp));
  const TensorD grad = tape.grad(xv);
  const double h = 1e-6;
  for (int i = 0; i < kDim; ++i) {
    Eigen::VectorXd a = x, b = x;
    a[i] += h;
    b[i] -= h;
    const double num = (g.log_density(a) - g.log_density(b)) / (2 * h);
    EXPECT_NEAR(grad[i], num, 1e-5 * std::max(1.0, std::abs(num))) << "element " << i;
  }
}

TEST(Gmm, SamplesFromChosenComponent) {
  const Truth t = make_truth();
  const Gmm g(t.weights, t.means, t.cov);
  EXPECT_EQ(g.overhead_component(), 1);
  EXPECT_EQ(g.side_component(), 0);
  Rng rng(9);
  const Eigen::MatrixXd s = g.sample(1, 20000, rng);
  const Eigen::RowVectorXd mean = s.colwise().mean();
  EXPECT_LT((mean - t.means.row(1)).cwiseAbs().maxCoeff(), 0.003);
  const Eigen::MatrixXd c = s.rowwise() - mean;
  const Eigen::MatrixXd cov = c.transpose() * c / (s.rows() - 1);
  EXPECT_LT((cov - t.cov[1]).norm() / t.cov[1].norm(), 0.05);
}

TEST(Gmm, RejectsBadInput) {
  GmmOptions bad;
  bad.tol = 0.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("tol"), std::string::npos) << why;
  EXPECT_THROW(Gmm::fit(Eigen::MatrixXd::Zero(10, 3), bad), Error);
  EXPECT_THROW(Gmm::fit(Eigen::MatrixXd::Zero(1, 3)), Error);  // fewer samples than components
  const Truth t = make_truth();
  const Gmm g(t.weights, t.means, t.cov);
  EXPECT_THROW(g.log_density(Eigen::MatrixXd(Eigen::MatrixXd::Zero(2, 3))), Error);
  Rng rng(1);
  EXPECT_THROW(g.sample(2, rng), Error);
}

}  // namespace
}  // namespace voxgrasp
