// L-BFGS-B: known minimisers (quadratics with active bounds, Rosenbrock in 2-D and 10-D with and
// without bounds, an interior optimum), feasibility of every evaluation, Summary fields, the
// Moré–Thuente line search, and the building blocks against brute-force references.
#include "plan/lbfgsb.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>
#include <vector>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/random.h"

namespace voxgrasp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Wraps an objective and records every point it is asked to evaluate; counts points outside the box.
struct BoxRecorder {
  BoxRecorder(LbfgsbObjective fun, VectorXd lo, VectorXd hi)
      : f(std::move(fun)), lower(std::move(lo)), upper(std::move(hi)) {}
  LbfgsbObjective f;
  VectorXd lower, upper;
  int calls = 0;
  int outside = 0;
  std::vector<VectorXd> points;

  LbfgsbObjective objective() {
    return [this](const VectorXd& x, VectorXd* g) {
      ++calls;
      points.push_back(x);
      for (Eigen::Index i = 0; i < x.size(); ++i)
        if (!(x[i] >= lower[i] && x[i] <= upper[i])) {
          ++outside;
          ADD_FAILURE() << "evaluated outside the box: x[" << i << "] = " << x[i] << " not in [" << lower[i] << ", "
                        << upper[i] << "]";
          break;
        }
      return f(x, g);
    };
  }
};

// ---- test problems ----

// Chained Rosenbrock Σ 100 (x[i+1] − x[i]²)² + (1 − x[i])², with its gradient and Hessian.
double rosenbrock(const VectorXd& x, VectorXd* g) {
  double f = 0.0;
  if (g) g->setZero(x.size());
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i + 1] - x[i] * x[i], b = 1.0 - x[i];
    f += 100.0 * a * a + b * b;
    if (g) {
      (*g)[i] += -400.0 * x[i] * a - 2.0 * b;
      (*g)[i + 1] += 200.0 * a;
    }
  }
  return f;
}

MatrixXd rosenbrock_hessian(const VectorXd& x) {
  const Eigen::Index n = x.size();
  MatrixXd H = MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    H(i, i) += 1200.0 * x[i] * x[i] - 400.0 * x[i + 1] + 2.0;
    H(i, i + 1) += -400.0 * x[i];
    H(i + 1, i) += -400.0 * x[i];
    H(i + 1, i + 1) += 200.0;
  }
  return H;
}

// Independent reference for a bounded problem: damped Newton's method with the exact Hessian over
// the variables not in `fixed` (which stay at their given values), converged to machine precision.
VectorXd newton_on_face(const VectorXd& x0, const std::vector<bool>& fixed) {
  VectorXd x = x0;
  const Eigen::Index n = x.size();
  std::vector<Eigen::Index> F;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!fixed[static_cast<size_t>(i)]) F.push_back(i);
  const Eigen::Index nf = static_cast<Eigen::Index>(F.size());
  for (int it = 0; it < 200; ++it) {
    VectorXd g;
    const double f = rosenbrock(x, &g);
    const MatrixXd H = rosenbrock_hessian(x);
    VectorXd gF(nf);
    MatrixXd HF(nf, nf);
    for (Eigen::Index a = 0; a < nf; ++a) {
      gF[a] = g[F[a]];
      for (Eigen::Index b = 0; b < nf; ++b) HF(a, b) = H(F[a], F[b]);
    }
    if (gF.lpNorm<Eigen::Infinity>() < 1e-12) break;
    double shift = 0.0;
    VectorXd step;
    while (true) {
      Eigen::LLT<MatrixXd> llt(HF + shift * MatrixXd::Identity(nf, nf));
      if (llt.info() == Eigen::Success) {
        step = -llt.solve(gF);
        break;
      }
      shift = std::max(1e-3, 10.0 * shift);
    }
    double t = 1.0;
    VectorXd trial = x;
    for (int k = 0; k < 60; ++k, t *= 0.5) {
      trial = x;
      for (Eigen::Index a = 0; a < nf; ++a) trial[F[a]] += t * step[a];
      if (rosenbrock(trial, nullptr) <= f + 1e-4 * t * gF.dot(step)) break;
    }
    x = trial;
  }
  return x;
}

VectorXd constant(Eigen::Index n, double v) { return VectorXd::Constant(n, v); }

LbfgsbOptions tight() {
  LbfgsbOptions o;
  o.pgtol = 1e-10;
  o.ftol = 0.0;
  o.max_iterations = 2000;
  o.max_evaluations = 4000;
  return o;
}

// The driver tests run with both solvers: the own one and the reference Fortran code.
class LbfgsbDriver : public testing::TestWithParam<LbfgsbSolver> {
 protected:
  LbfgsbOptions solver(LbfgsbOptions o = {}) const {
    o.solver = GetParam();
    return o;
  }
};
INSTANTIATE_TEST_SUITE_P(Solvers, LbfgsbDriver, testing::Values(LbfgsbSolver::kOwn, LbfgsbSolver::kReference),
                         [](const testing::TestParamInfo<LbfgsbSolver>& i) { return std::string(to_string(i.param)); });

// ---- known minimisers ----

TEST_P(LbfgsbDriver, Rosenbrock2dUnbounded) {
  BoxRecorder rec{rosenbrock, constant(2, -kInf), constant(2, kInf)};
  VectorXd x(2);
  x << -1.2, 1.0;
  const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), rec.lower, rec.upper, &x, solver(tight()));
  EXPECT_TRUE(s) << s.str();
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  EXPECT_NEAR(x[1], 1.0, 1e-6);
  EXPECT_EQ(s.evaluations, rec.calls);
  EXPECT_DOUBLE_EQ(s.initial_cost, 24.2);
  EXPECT_LT(s.final_cost, 1e-12);
}

TEST_P(LbfgsbDriver, Rosenbrock10dUnbounded) {
  const int n = 10;
  BoxRecorder rec{rosenbrock, constant(n, -kInf), constant(n, kInf)};
  VectorXd x = VectorXd::Zero(n);
  const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), rec.lower, rec.upper, &x, solver(tight()));
  EXPECT_TRUE(s) << s.str();
  EXPECT_LT((x - constant(n, 1.0)).lpNorm<Eigen::Infinity>(), 1e-6) << x.transpose();
}

// Bounds that are present but inactive at the minimiser (1, ..., 1), in 2-D and 10-D: the path
// meets them on the way (the start sits on a bound), the answer must not.
TEST_P(LbfgsbDriver, RosenbrockWithInactiveBounds) {
  for (int n : {2, 10}) {
    SCOPED_TRACE("n " + std::to_string(n));
    const VectorXd lower = constant(n, -0.5), upper = constant(n, 1.5);
    BoxRecorder rec{rosenbrock, lower, upper};
    VectorXd x = constant(n, -0.5);
    const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), lower, upper, &x, solver(tight()));
    EXPECT_TRUE(s) << s.str();
    EXPECT_LT((x - constant(n, 1.0)).lpNorm<Eigen::Infinity>(), 1e-6) << x.transpose();
    EXPECT_EQ(rec.outside, 0);
  }
}

// y <= 0.5 cuts the valley y = x²: the constrained minimiser lies on y = 0.5 (Rosenbrock's only
// stationary point is (1, 1)), so it is the minimiser of r(x) = f(x, 0.5), found here by a grid
// search and bisection on r'(x).
TEST_P(LbfgsbDriver, Rosenbrock2dBoundCutsTheValley) {
  VectorXd lower(2), upper(2);
  lower << -2.0, -1.0;
  upper << 2.0, 0.5;
  auto r = [](double x) { return rosenbrock((VectorXd(2) << x, 0.5).finished(), nullptr); };
  auto dr = [](double x) {
    VectorXd g;
    rosenbrock((VectorXd(2) << x, 0.5).finished(), &g);
    return g[0];
  };
  double best = -2.0;
  for (double x = -2.0; x <= 2.0; x += 1e-4)
    if (r(x) < r(best)) best = x;
  double a = best - 1e-3, b = best + 1e-3;
  ASSERT_LT(dr(a), 0.0);
  ASSERT_GT(dr(b), 0.0);
  for (int i = 0; i < 200; ++i) (dr(0.5 * (a + b)) < 0.0 ? a : b) = 0.5 * (a + b);
  const double x_star = 0.5 * (a + b);
  VectorXd g_star;
  rosenbrock((VectorXd(2) << x_star, 0.5).finished(), &g_star);
  ASSERT_LT(g_star[1], 0.0);  // KKT: the gradient pushes y up against its upper bound

  BoxRecorder rec{rosenbrock, lower, upper};
  VectorXd x(2);
  x << 0.2, -0.5;
  const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), lower, upper, &x, solver(tight()));
  EXPECT_TRUE(s) << s.str();
  EXPECT_NEAR(x[0], x_star, 1e-6);
  EXPECT_EQ(x[1], 0.5);
  EXPECT_EQ(rec.outside, 0);
}

// Bounds on the first and the last variable: the reference fixes them at their bounds and runs
// Newton's method on the other eight, then checks the KKT signs of the two active bounds. The lower
// bound 0 keeps out the other KKT points of the chained Rosenbrock function (the basin near
// x0 = −1, and chains that decay through 0 with x0 = 0.5), so the bounded minimiser is unique and
// every start must reach it.
TEST_P(LbfgsbDriver, Rosenbrock10dWithActiveBounds) {
  const int n = 10;
  VectorXd lower = constant(n, 0.0), upper = constant(n, 2.0);
  upper[0] = 0.5;  // cuts the valley at the start of the chain
  lower[9] = 1.2;  // pushes the end of the chain past 1
  VectorXd ref = constant(n, 1.0);
  ref[0] = upper[0];
  ref[9] = lower[9];
  std::vector<bool> fixed(n, false);
  fixed[0] = fixed[9] = true;
  ref = newton_on_face(ref, fixed);
  VectorXd g_ref;
  rosenbrock(ref, &g_ref);
  ASSERT_LT(g_ref[0], 0.0);  // wants to increase x0 past its upper bound
  ASSERT_GT(g_ref[9], 0.0);  // wants to decrease x9 below its lower bound
  for (int i = 1; i < 9; ++i) {
    ASSERT_LT(std::abs(g_ref[i]), 1e-10);
    ASSERT_GT(ref[i], lower[i]);
    ASSERT_LT(ref[i], upper[i]);
  }
  ASSERT_TRUE(rosenbrock_hessian(ref).block(1, 1, 8, 8).llt().info() == Eigen::Success);

  for (double start : {0.0, 0.5, 1.5}) {
    SCOPED_TRACE("start " + std::to_string(start));
    BoxRecorder rec{rosenbrock, lower, upper};
    VectorXd x = constant(n, start);
    const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), lower, upper, &x, solver(tight()));
    EXPECT_TRUE(s) << s.str();
    EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-6) << "x   " << x.transpose() << "\nref " << ref.transpose();
    EXPECT_EQ(x[0], 0.5);
    EXPECT_EQ(x[9], 1.2);
    EXPECT_EQ(rec.outside, 0);
  }
}

// A convex quadratic ½xᵀAx − bᵀx whose unconstrained minimiser violates several bounds. The
// reference enumerates every active set (3ⁿ: lower, upper or free per variable) and keeps the one
// that satisfies the KKT conditions.
TEST_P(LbfgsbDriver, QuadraticWithSeveralActiveBounds) {
  const int n = 6;
  Rng rng(7);
  MatrixXd R(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) R(i, j) = rng.normal();
  const MatrixXd A = R * R.transpose() + 0.5 * MatrixXd::Identity(n, n);
  VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = 4.0 * rng.normal();
  const VectorXd lower = constant(n, -0.5), upper = constant(n, 0.5);
  const VectorXd x_free = A.ldlt().solve(b);

  VectorXd ref;
  int kkt_points = 0;
  std::vector<int> state(n, 0);
  for (int code = 0; code < 729; ++code) {
    int c = code;
    for (int i = 0; i < n; ++i, c /= 3) state[i] = c % 3;  // 0 free, 1 lower, 2 upper
    VectorXd x = VectorXd::Zero(n);
    std::vector<int> F;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 1) x[i] = lower[i];
      else if (state[i] == 2) x[i] = upper[i];
      else F.push_back(i);
    }
    if (!F.empty()) {
      MatrixXd AF(F.size(), F.size());
      VectorXd rhs(F.size());
      for (size_t a = 0; a < F.size(); ++a) {
        rhs[a] = b[F[a]];
        for (int j = 0; j < n; ++j)
          if (state[j] != 0) rhs[a] -= A(F[a], j) * x[j];
        for (size_t bb = 0; bb < F.size(); ++bb) AF(a, bb) = A(F[a], F[bb]);
      }
      const VectorXd xf = AF.ldlt().solve(rhs);
      for (size_t a = 0; a < F.size(); ++a) x[F[a]] = xf[a];
    }
    const VectorXd g = A * x - b;
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      if (state[i] == 0) ok = x[i] > lower[i] && x[i] < upper[i];
      if (state[i] == 1) ok = g[i] >= 0.0;
      if (state[i] == 2) ok = g[i] <= 0.0;
    }
    if (ok) {
      ref = x;
      ++kkt_points;
    }
  }
  ASSERT_EQ(kkt_points, 1);  // strictly convex: exactly one KKT point
  int active = 0;
  for (int i = 0; i < n; ++i) active += (ref[i] == lower[i] || ref[i] == upper[i]);
  ASSERT_GE(active, 2) << "test problem should have several active bounds; free minimiser " << x_free.transpose();

  auto quad = [&](const VectorXd& x, VectorXd* g) {
    *g = A * x - b;
    return 0.5 * x.dot(A * x) - b.dot(x);
  };
  BoxRecorder rec{quad, lower, upper};
  VectorXd x = constant(n, 3.0);  // outside the box: projected first
  const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), lower, upper, &x, solver(tight()));
  EXPECT_TRUE(s) << s.str();
  EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-6) << x.transpose() << "\n" << ref.transpose();
  ASSERT_FALSE(rec.points.empty());
  EXPECT_EQ(rec.points.front(), upper);  // the start was projected into the box
  EXPECT_EQ(rec.outside, 0);
}

TEST_P(LbfgsbDriver, InteriorOptimumIsFoundWithInactiveBounds) {
  const int n = 5;
  VectorXd c(n), w(n);
  c << 0.3, -1.2, 2.0, 0.0, -0.7;
  w << 1.0, 10.0, 0.1, 3.0, 100.0;
  // Separable quartic-plus-quadratic with a coupling term; the minimiser is c.
  auto fun = [&](const VectorXd& x, VectorXd* g) {
    const VectorXd d = x - c;
    const double coupling = d.sum();
    *g = (2.0 * w.array() * d.array() + 4.0 * d.array().cube()).matrix() + VectorXd::Constant(n, 2.0 * coupling);
    return (w.array() * d.array().square() + d.array().pow(4)).sum() + coupling * coupling;
  };
  const VectorXd lower = constant(n, -3.0), upper = constant(n, 3.0);
  BoxRecorder rec{fun, lower, upper};
  VectorXd x = constant(n, 2.9);
  const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), lower, upper, &x, solver(tight()));
  EXPECT_EQ(s.status, LbfgsbStatus::kConverged) << s.str();
  EXPECT_LT((x - c).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_EQ(rec.outside, 0);
}

// ---- feasibility ----

// An objective that is undefined outside the box (log of a variable bounded below by 0.01) and a
// linear pull that sends the unconstrained iterates far away: every evaluation must be inside.
TEST_P(LbfgsbDriver, NeverEvaluatesOutsideTheBounds) {
  const int n = 4;
  const VectorXd lower = constant(n, 0.01);
  VectorXd upper(n);
  upper << 5.0, kInf, 1.0, 2.0;
  VectorXd pull(n);
  pull << -3.0, 0.5, -10.0, 4.0;
  auto fun = [&](const VectorXd& x, VectorXd* g) {
    double f = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!(x[i] > 0.0)) return std::numeric_limits<double>::quiet_NaN();
      f += pull[i] * x[i] + 0.1 * (x[i] * std::log(x[i]));
      (*g)[i] = pull[i] + 0.1 * (std::log(x[i]) + 1.0);
    }
    return f;
  };
  BoxRecorder rec{fun, lower, upper};
  VectorXd x(n);
  x << -4.0, 100.0, 0.5, 9.0;  // two coordinates outside
  const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), lower, upper, &x, solver(tight()));
  EXPECT_TRUE(s) << s.str();
  EXPECT_EQ(rec.outside, 0);
  EXPECT_GT(rec.calls, 3);
  // ∂f/∂xᵢ = pullᵢ + 0.1 (log xᵢ + 1): negative over the whole box for the negative pulls (upper
  // bound active), positive at xᵢ = 0.01 for the positive ones (0.5 − 0.36 > 0, lower bound active).
  EXPECT_EQ(x[0], 5.0);
  EXPECT_NEAR(x[1], 0.01, 1e-9);  // unbounded above: reached through line searches
  EXPECT_EQ(x[2], 1.0);
  EXPECT_EQ(x[3], 0.01);
}

// Fixed variables (lower == upper), one-sided bounds and a single variable.
TEST_P(LbfgsbDriver, FixedVariablesAndOneSidedBounds) {
  const int n = 4;
  VectorXd lower(n), upper(n);
  lower << 0.3, -kInf, 1.5, -kInf;
  upper << 0.3, kInf, kInf, 0.8;
  BoxRecorder rec{rosenbrock, lower, upper};
  VectorXd x = VectorXd::Zero(n);
  const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), lower, upper, &x, solver(tight()));
  EXPECT_TRUE(s) << s.str();
  EXPECT_EQ(x[0], 0.3);  // fixed
  EXPECT_EQ(rec.outside, 0);
  for (const VectorXd& p : rec.points) EXPECT_EQ(p[0], 0.3);
  // KKT at the result: free variables have zero gradient, active bounds push outwards.
  VectorXd g;
  rosenbrock(x, &g);
  for (int i = 1; i < n; ++i) {
    if (x[i] == lower[i]) {
      EXPECT_GE(g[i], 0.0) << i;
    } else if (x[i] == upper[i]) {
      EXPECT_LE(g[i], 0.0) << i;
    } else {
      EXPECT_NEAR(g[i], 0.0, 1e-8) << i;
    }
  }

  // One variable, bounded on one side: f = (x − 3)², x <= 1.
  auto f1 = [](const VectorXd& x, VectorXd* g) {
    (*g)[0] = 2.0 * (x[0] - 3.0);
    return (x[0] - 3.0) * (x[0] - 3.0);
  };
  VectorXd y = VectorXd::Constant(1, -10.0);
  const LbfgsbSummary t = lbfgsb_minimize(f1, constant(1, -kInf), constant(1, 1.0), &y, solver());
  EXPECT_EQ(t.status, LbfgsbStatus::kConverged) << t.str();
  EXPECT_EQ(y[0], 1.0);
}

// A gradient with the wrong sign never gives a decrease: the search fails after retrying from
// steepest descent, and x stays at the (feasible) best point seen.
TEST_P(LbfgsbDriver, ReportsLineSearchFailureForAWrongGradient) {
  auto wrong = [](const VectorXd& x, VectorXd* g) {
    *g = -2.0 * x;  // true gradient is +2x
    return x.squaredNorm();
  };
  VectorXd x = constant(3, 1.0);
  const LbfgsbSummary s = lbfgsb_minimize(wrong, constant(3, -5.0), constant(3, 5.0), &x, solver());
  EXPECT_EQ(s.status, LbfgsbStatus::kLineSearchFailed) << s.str();  // finite everywhere: not a barrier
  EXPECT_FALSE(s);
  EXPECT_FALSE(s.message.empty());
  EXPECT_LE(s.final_cost, 3.0);
  EXPECT_TRUE(((x.array() >= -5.0) && (x.array() <= 5.0)).all());
}

// Started on the edge of f's finite domain with the minimum beyond it (the planner's collision
// barrier): every step that could lower f is +inf, so the solve ends at the barrier, not in a
// failed line search, and x stays on the edge.
TEST_P(LbfgsbDriver, StopsAtTheBarrierOnTheEdgeOfTheFiniteDomain) {
  auto walled = [](const VectorXd& x, VectorXd* g) {
    if (x[0] > 1.0) return std::numeric_limits<double>::infinity();
    (*g)[0] = 2.0 * (x[0] - 2.0);
    (*g)[1] = 2.0 * x[1];
    return (x[0] - 2.0) * (x[0] - 2.0) + x[1] * x[1];
  };
  VectorXd x(2);
  x << 1.0, 0.0;
  const LbfgsbSummary s = lbfgsb_minimize(walled, constant(2, -5.0), constant(2, 5.0), &x, solver());
  EXPECT_EQ(s.status, LbfgsbStatus::kAtBarrier) << s.str();
  EXPECT_FALSE(s);
  EXPECT_STREQ(to_string(s.status), "at barrier");
  EXPECT_DOUBLE_EQ(s.final_cost, 1.0);
  EXPECT_DOUBLE_EQ(x[0], 1.0);
}

// ---- summary, statuses, errors ----

TEST_P(LbfgsbDriver, SummaryFieldsAreSensible) {
  const int n = 3;
  BoxRecorder rec{rosenbrock, constant(n, -kInf), constant(n, kInf)};
  VectorXd x(n);
  x << -1.0, 2.0, 0.5;
  VectorXd g0;
  const double f0 = rosenbrock(x, &g0);
  LbfgsbOptions o = solver();
  const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), rec.lower, rec.upper, &x, o);
  ASSERT_TRUE(s) << s.str();
  EXPECT_EQ(s.initial_cost, f0);
  VectorXd g;
  EXPECT_DOUBLE_EQ(s.final_cost, rosenbrock(x, &g));
  EXPECT_LE(s.final_cost, s.initial_cost);
  EXPECT_GE(s.iterations, 1);
  EXPECT_LE(s.iterations, o.max_iterations);
  EXPECT_EQ(s.evaluations, rec.calls);
  EXPECT_GE(s.evaluations, s.iterations + 1);
  EXPECT_DOUBLE_EQ(s.projected_gradient_norm, g.lpNorm<Eigen::Infinity>());  // unbounded
  if (s.status == LbfgsbStatus::kConverged) {
    EXPECT_LE(s.projected_gradient_norm, o.pgtol);
  }
  EXPECT_NE(s.str().find("after"), std::string::npos);
  EXPECT_NE(s.str().find(to_string(s.status)), std::string::npos);
}

TEST_P(LbfgsbDriver, StopsAtTheIterationAndEvaluationLimits) {
  const int n = 10;
  const VectorXd lo = constant(n, -kInf), hi = constant(n, kInf);
  LbfgsbOptions o = solver();
  o.max_iterations = 3;
  VectorXd x = VectorXd::Zero(n);
  LbfgsbSummary s = lbfgsb_minimize(rosenbrock, lo, hi, &x, o);
  EXPECT_EQ(s.status, LbfgsbStatus::kMaxIterations) << s.str();
  EXPECT_EQ(s.iterations, 3);
  EXPECT_FALSE(s);
  EXPECT_LT(s.final_cost, s.initial_cost);
  EXPECT_DOUBLE_EQ(s.final_cost, rosenbrock(x, nullptr));

  o = solver();
  o.max_evaluations = 7;
  x = VectorXd::Zero(n);
  s = lbfgsb_minimize(rosenbrock, lo, hi, &x, o);
  EXPECT_EQ(s.status, LbfgsbStatus::kMaxEvaluations) << s.str();
  EXPECT_EQ(s.evaluations, 7);
  EXPECT_DOUBLE_EQ(s.final_cost, rosenbrock(x, nullptr));

  o = solver();
  o.ftol = 1e-3;
  o.pgtol = 0.0;
  x = VectorXd::Zero(n);
  s = lbfgsb_minimize(rosenbrock, lo, hi, &x, o);
  EXPECT_EQ(s.status, LbfgsbStatus::kFunctionTolerance) << s.str();
  EXPECT_TRUE(s);
}

TEST_P(LbfgsbDriver, AlreadyOptimalStartReturnsAtOnce) {
  VectorXd x = constant(4, 1.0);
  const LbfgsbSummary s = lbfgsb_minimize(rosenbrock, constant(4, -kInf), constant(4, kInf), &x, solver());
  EXPECT_EQ(s.status, LbfgsbStatus::kConverged);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(s.evaluations, 1);
  // A point pinned against bounds by its gradient is stationary for the box problem.
  VectorXd y = constant(2, 0.0);
  const LbfgsbSummary t = lbfgsb_minimize(rosenbrock, constant(2, -kInf), constant(2, 0.0), &y, solver());
  EXPECT_NEAR(y[1], 0.0, 1e-12);
  EXPECT_TRUE(t) << t.str();
}

TEST_P(LbfgsbDriver, InvalidInputs) {
  VectorXd x = VectorXd::Zero(2);
  EXPECT_THROW(lbfgsb_minimize(rosenbrock, constant(3, -1.0), constant(2, 1.0), &x, solver()), Error);
  EXPECT_THROW(lbfgsb_minimize(rosenbrock, constant(2, 1.0), constant(2, -1.0), &x, solver()), Error);
  EXPECT_THROW(lbfgsb_minimize(rosenbrock, constant(2, -1.0), constant(2, 1.0), nullptr, solver()), Error);
  VectorXd nan_lower = constant(2, -1.0);
  nan_lower[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lbfgsb_minimize(rosenbrock, nan_lower, constant(2, 1.0), &x, solver()), Error);
  LbfgsbOptions bad = solver();
  bad.wolfe_c2 = 1e-5;  // c2 < c1
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("wolfe_c1"), std::string::npos);
  EXPECT_THROW(lbfgsb_minimize(rosenbrock, constant(2, -1.0), constant(2, 1.0), &x, bad), Error);
  EXPECT_TRUE(LbfgsbOptions{}.IsValid(&why)) << why;

  try {
    lbfgsb_minimize(rosenbrock, constant(2, 1.0), constant(2, -1.0), &x, solver());
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("[1, -1]"), std::string::npos) << e.what();
  }

  auto nan_cost = [](const VectorXd&, VectorXd*) { return std::numeric_limits<double>::quiet_NaN(); };
  const LbfgsbSummary s = lbfgsb_minimize(nan_cost, constant(2, -1.0), constant(2, 1.0), &x, solver());
  EXPECT_EQ(s.status, LbfgsbStatus::kInvalidInput);
  EXPECT_FALSE(s);
  EXPECT_EQ(s.evaluations, 1);

  auto wrong_grad = [](const VectorXd&, VectorXd* g) {
    g->resize(5);
    g->setZero();
    return 0.0;
  };
  EXPECT_THROW(lbfgsb_minimize(wrong_grad, constant(2, -1.0), constant(2, 1.0), &x, solver()), Error);
}

// Classic problems with known minimisers: Beale's function (minimum 0 at (3, 0.5)) inside
// [-4.5, 4.5]², and Booth's function (x + 2y − 7)² + (2x + y − 5)² with x <= 0.5, whose bounded
// minimiser (0.5, 3.4) follows from ∂f/∂y = 0 on x = 0.5 (and ∂f/∂x = −1.8 < 0 there: active).
TEST_P(LbfgsbDriver, ClassicProblemsReachTheirKnownMinima) {
  auto beale = [](const VectorXd& v, VectorXd* g) {
    const double x = v[0], y = v[1];
    const double a = 1.5 - x + x * y, b = 2.25 - x + x * y * y, c = 2.625 - x + x * y * y * y;
    (*g)[0] = 2 * a * (y - 1) + 2 * b * (y * y - 1) + 2 * c * (y * y * y - 1);
    (*g)[1] = 2 * a * x + 2 * b * 2 * x * y + 2 * c * 3 * x * y * y;
    return a * a + b * b + c * c;
  };
  VectorXd x = constant(2, 1.0);
  LbfgsbSummary s = lbfgsb_minimize(beale, constant(2, -4.5), constant(2, 4.5), &x, solver(tight()));
  EXPECT_TRUE(s) << s.str();
  EXPECT_NEAR(x[0], 3.0, 1e-6);
  EXPECT_NEAR(x[1], 0.5, 1e-6);

  auto booth = [](const VectorXd& v, VectorXd* g) {
    const double a = v[0] + 2 * v[1] - 7, b = 2 * v[0] + v[1] - 5;
    (*g)[0] = 2 * a + 4 * b;
    (*g)[1] = 4 * a + 2 * b;
    return a * a + b * b;
  };
  VectorXd upper(2);
  upper << 0.5, kInf;
  x = VectorXd::Zero(2);
  s = lbfgsb_minimize(booth, constant(2, -kInf), upper, &x, solver(tight()));
  EXPECT_TRUE(s) << s.str();
  EXPECT_EQ(x[0], 0.5);
  EXPECT_NEAR(x[1], 3.4, 1e-6);
}

// The planner's barrier: +inf wherever x0 > 1 (a collision), a pull towards (2, 2) from (−1, −1).
// The solver must back off from every infinite cost, keep a finite cost and never return a point
// inside the barrier. It ends against the barrier near (1, 1): every descent direction there
// points into it (the barrier is no constraint the solver knows of).
TEST_P(LbfgsbDriver, BacksOffFromAnInfiniteBarrier) {
  int infinite = 0;
  auto fun = [&](const VectorXd& x, VectorXd* g) {
    if (x[0] > 1.0) {
      ++infinite;
      g->setZero(2);
      return kInf;
    }
    *g = 2.0 * (x - constant(2, 2.0));
    return (x - constant(2, 2.0)).squaredNorm();
  };
  VectorXd x(2);
  x << -1.0, -1.0;
  const LbfgsbSummary s = lbfgsb_minimize(fun, constant(2, -5.0), constant(2, 5.0), &x, solver());
  EXPECT_GT(infinite, 0) << "the test should reach the barrier";
  EXPECT_TRUE(std::isfinite(s.final_cost)) << s.str();
  EXPECT_LE(x[0], 1.0);
  EXPECT_GT(x[0], 0.99) << s.str();
  EXPECT_NEAR(x[1], 1.0, 0.01) << s.str();
  EXPECT_LT(s.final_cost, s.initial_cost);
  VectorXd g;
  EXPECT_DOUBLE_EQ(s.final_cost, fun(x, &g));
}

// The reference code keeps its state in each call's workspace: solves on several threads give
// the serial results bit for bit.
TEST(LbfgsbReference, ConcurrentSolvesEqualSerialOnes) {
  const int n = 10, solves = 8;
  LbfgsbOptions o;
  o.solver = LbfgsbSolver::kReference;
  auto start = [](int k) { return constant(n, 0.1 * k - 0.3); };
  std::vector<VectorXd> serial(solves), threaded(solves);
  for (int k = 0; k < solves; ++k) {
    serial[k] = start(k);
    lbfgsb_minimize(rosenbrock, constant(n, -2.0), constant(n, 2.0), &serial[k], o);
  }
  std::vector<std::thread> threads;
  for (int k = 0; k < solves; ++k)
    threads.emplace_back([&, k] {
      threaded[k] = start(k);
      lbfgsb_minimize(rosenbrock, constant(n, -2.0), constant(n, 2.0), &threaded[k], o);
    });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < solves; ++k) EXPECT_EQ(threaded[k], serial[k]) << k;
}

TEST(LbfgsbSolverNames, RoundTripAndRejectUnknownNames) {
  for (LbfgsbSolver s : {LbfgsbSolver::kOwn, LbfgsbSolver::kReference})
    EXPECT_EQ(lbfgsb_solver_from_string(to_string(s)), s);
  try {
    lbfgsb_solver_from_string("scipy");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'scipy'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("reference"), std::string::npos) << e.what();
  }
}

// ---- line search ----

void expect_strong_wolfe(const lbfgsb::LineSearchResult& r, double phi0, double dphi0, double c1, double c2) {
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LE(r.phi, phi0 + c1 * r.alpha * dphi0);
  EXPECT_LE(std::abs(r.dphi), c2 * std::abs(dphi0));
}

// Moré & Thuente's first test function φ(α) = −α / (α² + β), minimiser √β, from starts that
// need extrapolation (10⁻³) and interpolation (10, 1000).
TEST(LbfgsbLineSearch, SatisfiesStrongWolfeOnMoreThuenteFunction) {
  const double beta = 2.0;
  for (double alpha0 : {1e-3, 1e-1, 1.0, 10.0, 1000.0}) {
    int evals = 0;
    auto phi = [&](double a, double* d) {
      ++evals;
      *d = (a * a - beta) / ((a * a + beta) * (a * a + beta));
      return -a / (a * a + beta);
    };
    const double phi0 = 0.0, dphi0 = -1.0 / beta;
    for (double c2 : {0.9, 0.1}) {
      evals = 0;
      const auto r = lbfgsb::more_thuente(phi, phi0, dphi0, alpha0, 1e10, 1e-3, c2, 30);
      SCOPED_TRACE("alpha0 " + std::to_string(alpha0) + " c2 " + std::to_string(c2));
      expect_strong_wolfe(r, phi0, dphi0, 1e-3, c2);
      EXPECT_EQ(r.evaluations, evals);
      EXPECT_LE(r.evaluations, 15);
    }
  }
}

// The unit step overshoots a narrow minimum: φ(α) = 100 (α − 0.02)² − 0.04 rises to ~96 at α = 1.
TEST(LbfgsbLineSearch, BacktracksWhenTheUnitStepOvershoots) {
  auto phi = [](double a, double* d) {
    *d = 200.0 * (a - 0.02);
    return 100.0 * (a - 0.02) * (a - 0.02) - 0.04;
  };
  const double phi0 = 0.0, dphi0 = -4.0;
  const auto r = lbfgsb::more_thuente(phi, phi0, dphi0, 1.0, 1e10, 1e-4, 0.9, 20);
  expect_strong_wolfe(r, phi0, dphi0, 1e-4, 0.9);
  EXPECT_LT(r.alpha, 0.04);
  EXPECT_GE(r.evaluations, 2);
}

TEST(LbfgsbLineSearch, StopsAtAlphaMaxWhenStillDescending) {
  auto phi = [](double a, double* d) {
    *d = -1.0;
    return -a;
  };
  const auto r = lbfgsb::more_thuente(phi, 0.0, -1.0, 0.5, 2.0, 1e-4, 0.9, 20);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.alpha, 2.0);
}

TEST(LbfgsbLineSearch, RetreatsFromNonFiniteValues) {
  // Defined only for α < 0.3; minimiser at 0.1.
  auto phi = [](double a, double* d) {
    if (a >= 0.3) return std::numeric_limits<double>::quiet_NaN();
    *d = 2.0 * (a - 0.1);
    return (a - 0.1) * (a - 0.1);
  };
  const auto r = lbfgsb::more_thuente(phi, 0.01, -0.2, 1.0, 1e10, 1e-4, 0.9, 30);
  expect_strong_wolfe(r, 0.01, -0.2, 1e-4, 0.9);
  EXPECT_LT(r.alpha, 0.3);
  EXPECT_GT(r.nonfinite, 0);
  EXPECT_TRUE(r.decreased);
}

// The planner's collision barrier (a trace from the benchmark's overhead starts): the unit step
// lands far past a narrow minimum (finite, so the minimum is bracketed), the interpolated step
// inside the barrier (+inf), and the retreat on a finite point still above the sufficient-decrease
// line. The search goes on inside the smaller
// bracket instead of taking the retreat for a rounding error (benchmark overhead starts that
// stopped after one line search, before the fix).
TEST(LbfgsbLineSearch, KeepsSearchingAfterARetreatInsideABracket) {
  std::vector<std::pair<double, double>> trials;  // (α, φ)
  auto phi = [&](double a, double* d) {
    double value = std::numeric_limits<double>::infinity();
    *d = 0.0;
    if (a <= 0.012) {  // narrow minimum at α = 0.001
      *d = -8.0 + 8000.0 * a;
      value = -8.0 * a + 4000.0 * a * a;
    } else if (a >= 0.9) {  // past the barrier, high and rising
      *d = 317.0;
      value = 180.0 + 317.0 * (a - 1.0);
    }
    trials.emplace_back(a, value);
    return value;
  };
  const double c1 = 1e-4, dphi0 = -8.0;
  const auto r = lbfgsb::more_thuente(phi, 0.0, dphi0, 1.0, 1.0, c1, 0.9, 30);
  std::ostringstream steps;
  for (const auto& [a, v] : trials) steps << " (" << a << ", " << v << ")";
  SCOPED_TRACE("trials" + steps.str());
  // The case happened: a finite first trial, then the barrier, then a finite retreat above the line.
  ASSERT_GE(trials.size(), 4u);
  EXPECT_TRUE(std::isfinite(trials[0].second));
  EXPECT_TRUE(std::isinf(trials[1].second));
  const auto retreat =
      std::find_if(trials.begin() + 2, trials.end(), [](const auto& t) { return std::isfinite(t.second); });
  ASSERT_NE(retreat, trials.end());
  EXPECT_GT(retreat->second, c1 * retreat->first * dphi0);
  expect_strong_wolfe(r, 0.0, dphi0, c1, 0.9);
  EXPECT_LT(r.alpha, 0.002);
}

TEST(LbfgsbLineSearch, RejectsAscentDirections) {
  auto phi = [](double a, double* d) {
    *d = 1.0;
    return a;
  };
  const auto r = lbfgsb::more_thuente(phi, 0.0, 1.0, 1.0, 10.0, 1e-4, 0.9, 20);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.evaluations, 0);
}

// The driver's line search is used: the pseudo-Huber cost Σ √(1 + xᵢ²) − 1 (written as
// xᵢ² / (√(1 + xᵢ²) + 1) to avoid cancellation near 0) makes steepest descent and early
// quasi-Newton steps overshoot, so some iterations need more than one evaluation.
TEST_P(LbfgsbDriver, WolfeLineSearchIsExercisedByTheDriver) {
  const int n = 4;
  auto huber = [](const VectorXd& x, VectorXd* g) {
    const Eigen::ArrayXd r = (1.0 + x.array().square()).sqrt();
    *g = (x.array() / r).matrix();
    return (x.array().square() / (r + 1.0)).sum();
  };
  VectorXd x(n);
  x << 8.0, -3.0, 0.5, 20.0;
  BoxRecorder rec{huber, constant(n, -kInf), constant(n, kInf)};
  const LbfgsbSummary s = lbfgsb_minimize(rec.objective(), rec.lower, rec.upper, &x, solver(tight()));
  EXPECT_TRUE(s) << s.str();
  EXPECT_LT(x.lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_GT(s.evaluations, s.iterations + 1) << s.str();
}

// ---- building blocks ----

// Dense BFGS recursion from B₀ = θI (θ of the newest pair) over the given pairs.
MatrixXd dense_bfgs(const std::vector<VectorXd>& S, const std::vector<VectorXd>& Y) {
  const Eigen::Index n = S.front().size();
  const double theta = Y.back().squaredNorm() / S.back().dot(Y.back());
  MatrixXd B = theta * MatrixXd::Identity(n, n);
  for (size_t i = 0; i < S.size(); ++i) {
    const VectorXd Bs = B * S[i];
    B += -Bs * Bs.transpose() / S[i].dot(Bs) + Y[i] * Y[i].transpose() / Y[i].dot(S[i]);
  }
  return B;
}

struct RandomPairs {
  std::vector<VectorXd> S, Y;
};
RandomPairs random_pairs(int n, int count, Rng& rng) {
  MatrixXd R(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) R(i, j) = rng.normal();
  const MatrixXd A = R * R.transpose() + 0.1 * MatrixXd::Identity(n, n);
  RandomPairs p;
  for (int k = 0; k < count; ++k) {
    VectorXd s(n);
    for (int i = 0; i < n; ++i) s[i] = rng.normal();
    p.S.push_back(s);
    p.Y.push_back(A * s + 0.01 * VectorXd::Random(n).cwiseAbs().cwiseProduct(s));
  }
  return p;
}

TEST(LbfgsbCompact, MatchesDenseBfgsRecursion) {
  Rng rng(3);
  const int n = 7, m = 4;
  const RandomPairs p = random_pairs(n, 6, rng);
  lbfgsb::CompactBfgs B(n, m);
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(B.add(p.S[k], p.Y[k]));
    const int first = std::max(0, k + 1 - m);
    const std::vector<VectorXd> S(p.S.begin() + first, p.S.begin() + k + 1);
    const std::vector<VectorXd> Y(p.Y.begin() + first, p.Y.begin() + k + 1);
    const MatrixXd ref = dense_bfgs(S, Y);
    EXPECT_EQ(B.pairs(), std::min(k + 1, m));
    EXPECT_LT((B.dense() - ref).norm(), 1e-8 * ref.norm()) << "after pair " << k;
    const VectorXd v = VectorXd::LinSpaced(n, -1.0, 2.0);
    EXPECT_LT((B.times(v) - ref * v).norm(), 1e-8 * (ref * v).norm());
    // The secant equation holds for the newest pair.
    EXPECT_LT((B.times(p.S[k]) - p.Y[k]).norm(), 1e-8 * p.Y[k].norm());
  }
}

TEST(LbfgsbCompact, SkipsPairsWithoutPositiveCurvature) {
  lbfgsb::CompactBfgs B(3, 5);
  const VectorXd s = VectorXd::Ones(3);
  EXPECT_FALSE(B.add(s, -s));                 // sᵀy < 0
  EXPECT_FALSE(B.add(s, VectorXd::Zero(3)));  // sᵀy = 0
  EXPECT_EQ(B.pairs(), 0);
  EXPECT_TRUE(B.add(s, 2.0 * s));
  EXPECT_EQ(B.pairs(), 1);
  EXPECT_DOUBLE_EQ(B.theta(), 2.0);
}

// The model value along the projected path x(t) = P(x − t g).
double model_on_path(double t, const VectorXd& x, const VectorXd& g, const VectorXd& lo, const VectorXd& hi,
                     const MatrixXd& B, VectorXd* z_out = nullptr) {
  const VectorXd z = (x - t * g).cwiseMax(lo).cwiseMin(hi);
  if (z_out) *z_out = z;
  const VectorXd dz = z - x;
  return g.dot(dz) + 0.5 * dz.dot(B * dz);
}

TEST(LbfgsbCauchy, FindsTheFirstLocalMinimiserAlongTheProjectedPath) {
  Rng rng(11);
  int with_breakpoints = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 6;
    VectorXd x(n), g(n), lo(n), hi(n);
    for (int i = 0; i < n; ++i) {
      x[i] = rng.uniform(-1.0, 1.0);
      g[i] = rng.normal();
      lo[i] = rng.bernoulli(0.2) ? -kInf : x[i] - rng.uniform(0.0, 0.6);
      hi[i] = rng.bernoulli(0.2) ? kInf : x[i] + rng.uniform(0.0, 0.6);
      if (rng.bernoulli(0.1)) lo[i] = x[i];  // starts at a bound
    }
    lbfgsb::CompactBfgs B(n, 5);
    const int pairs = trial % 4;  // 0 pairs: B = I
    const RandomPairs p = random_pairs(n, pairs, rng);
    for (int k = 0; k < pairs; ++k) ASSERT_TRUE(B.add(p.S[k], p.Y[k]));
    const MatrixXd Bd = B.dense();

    const lbfgsb::CauchyPoint cp = lbfgsb::cauchy_point(x, g, lo, hi, B);
    with_breakpoints += cp.breakpoints_passed > 0;

    // Brute force: scan t on a fine grid until the model first rises, then golden-section search.
    double t_end = 0.0;
    for (int i = 0; i < n; ++i) {
      if (g[i] < 0 && std::isfinite(hi[i])) t_end = std::max(t_end, (x[i] - hi[i]) / g[i]);
      if (g[i] > 0 && std::isfinite(lo[i])) t_end = std::max(t_end, (x[i] - lo[i]) / g[i]);
    }
    t_end = 2.0 * t_end + 10.0;
    const int steps = 200000;
    const double h = t_end / steps;
    int j = 0;
    while (j < steps && model_on_path((j + 1) * h, x, g, lo, hi, Bd) < model_on_path(j * h, x, g, lo, hi, Bd)) ++j;
    double a = std::max(0.0, (j - 1) * h), b = (j + 1) * h;
    const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 100; ++it) {
      const double c = b - phi * (b - a), d = a + phi * (b - a);
      if (model_on_path(c, x, g, lo, hi, Bd) < model_on_path(d, x, g, lo, hi, Bd)) b = d;
      else a = c;
    }
    VectorXd z_ref;
    const double m_ref = model_on_path(0.5 * (a + b), x, g, lo, hi, Bd, &z_ref);
    const VectorXd dz = cp.xcp - x;
    const double m_cp = g.dot(dz) + 0.5 * dz.dot(Bd * dz);
    EXPECT_LT((cp.xcp - z_ref).lpNorm<Eigen::Infinity>(), 1e-6) << "trial " << trial;
    EXPECT_NEAR(m_cp, m_ref, 1e-9) << "trial " << trial;
    EXPECT_LE(m_cp, 1e-15);
    // c = Wᵀ(xcp − x) and xcp is inside the box.
    EXPECT_LT((cp.c - B.W().transpose() * dz).norm(), 1e-9);
    EXPECT_TRUE(((cp.xcp - lo).array() >= 0.0).all() && ((hi - cp.xcp).array() >= 0.0).all());
  }
  EXPECT_GT(with_breakpoints, 10);  // the search exercised breakpoints, not only the first segment
}

TEST(LbfgsbSubspace, UnboundedStepIsTheQuasiNewtonStep) {
  Rng rng(5);
  const int n = 5;
  lbfgsb::CompactBfgs B(n, 10);
  const RandomPairs p = random_pairs(n, 3, rng);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(B.add(p.S[k], p.Y[k]));
  VectorXd x(n), g(n);
  for (int i = 0; i < n; ++i) {
    x[i] = rng.normal();
    g[i] = rng.normal();
  }
  const VectorXd lo = constant(n, -kInf), hi = constant(n, kInf);
  const auto cp = lbfgsb::cauchy_point(x, g, lo, hi, B);
  const VectorXd xbar = lbfgsb::subspace_minimization(x, g, lo, hi, cp, B);
  const VectorXd ref = x - B.dense().ldlt().solve(g);
  EXPECT_LT((xbar - ref).norm(), 1e-8 * (1.0 + ref.norm()));
}

TEST(LbfgsbSubspace, MinimisesTheModelOverTheFreeVariables) {
  Rng rng(9);
  const int n = 6;
  lbfgsb::CompactBfgs B(n, 10);
  const RandomPairs p = random_pairs(n, 4, rng);
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(B.add(p.S[k], p.Y[k]));
  const MatrixXd Bd = B.dense();
  VectorXd x = VectorXd::Zero(n), g(n);
  g << 1.0, -2.0, 0.5, 3.0, -0.2, 0.1;
  const VectorXd lo = constant(n, -0.2), hi = constant(n, 100.0);  // wide upper bound
  const auto cp = lbfgsb::cauchy_point(x, g, lo, hi, B);
  const VectorXd xbar = lbfgsb::subspace_minimization(x, g, lo, hi, cp, B);
  EXPECT_TRUE(((xbar - lo).array() >= 0.0).all() && ((hi - xbar).array() >= 0.0).all());
  // Model at x̄ is no worse than at the Cauchy point, and x̄ − x is a descent direction.
  auto model = [&](const VectorXd& z) { return g.dot(z - x) + 0.5 * (z - x).dot(Bd * (z - x)); };
  EXPECT_LE(model(xbar), model(cp.xcp) + 1e-12);
  EXPECT_LT(g.dot(xbar - x), 0.0);
  // If no bound had to be applied, the reduced gradient of the model vanishes on the free set.
  bool interior = true;
  for (int i = 0; i < n; ++i)
    if (cp.free[i] && (xbar[i] == lo[i] || xbar[i] == hi[i])) interior = false;
  if (interior) {
    const VectorXd r = g + Bd * (xbar - x);
    for (int i = 0; i < n; ++i)
      if (cp.free[i]) {
        EXPECT_NEAR(r[i], 0.0, 1e-9);
      }
  }
}

}  // namespace
}  // namespace voxgrasp
