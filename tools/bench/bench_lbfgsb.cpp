// Benchmarks of plan/lbfgsb: one full solve of the chained Rosenbrock function (cheap objective, so
// the time is the optimiser's own overhead: Cauchy point, subspace step, line search, updates).
// Arguments: n, bounded (0/1), solver (0 own, 1 the reference Fortran code). The planner's problem
// is n = 14 with every variable boxed.
#include <benchmark/benchmark.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "plan/lbfgsb.h"

namespace {

double chained_rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  double f = 0.0;
  g->setZero(x.size());
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i + 1] - x[i] * x[i], b = 1.0 - x[i];
    f += 100.0 * a * a + b * b;
    (*g)[i] += -400.0 * x[i] * a - 2.0 * b;
    (*g)[i + 1] += 200.0 * a;
  }
  return f;
}

void BM_LbfgsbRosenbrock(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool bounded = state.range(1) != 0;
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(n, bounded ? 0.0 : -INFINITY);
  Eigen::VectorXd upper = Eigen::VectorXd::Constant(n, bounded ? 2.0 : INFINITY);
  if (bounded) {
    upper[0] = 0.5;
    lower[n - 1] = 1.2;
  }
  voxgrasp::LbfgsbOptions options;
  options.solver = state.range(2) == 0 ? voxgrasp::LbfgsbSolver::kOwn : voxgrasp::LbfgsbSolver::kReference;
  int iterations = 0, evaluations = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 0.5);
    const voxgrasp::LbfgsbSummary s = voxgrasp::lbfgsb_minimize(chained_rosenbrock, lower, upper, &x, options);
    iterations = s.iterations;
    evaluations = s.evaluations;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["iterations"] = iterations;
  state.counters["evaluations"] = evaluations;
  state.counters["time_per_iteration"] =
      benchmark::Counter(static_cast<double>(iterations) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LbfgsbRosenbrock)
    ->ArgsProduct({{14}, {0, 1}, {0, 1}})
    ->ArgsProduct({{100, 1000}, {1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// ---- classic bound-constrained problems with known minimisers ----
// Hock and Schittkowski, "Test Examples for Nonlinear Programming Codes" (1981), the problems
// with bounds only (3, 4, 5, 38 = Wood's function in a box, 45), their standard starts; Booth's
// function with x <= 0.5 (minimiser (0.5, 3.4), see tests/plan/test_lbfgsb.cpp); Rosenbrock's
// function unbounded from (−1.2, 1). Counters: f − f*, ‖x − x*‖∞, iterations, evaluations.
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Classic {
  std::string name;
  std::function<double(const Eigen::VectorXd&, Eigen::VectorXd*)> f;
  Eigen::VectorXd lower, upper, start, x_star;
  double f_star;
};

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double a : v) x[i++] = a;
  return x;
}

const std::vector<Classic>& classic_problems() {
  static const std::vector<Classic> problems = [] {
    std::vector<Classic> p;
    p.push_back({"hs3",
                 [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
                   const double d = x[1] - x[0];
                   (*g)[0] = -2e-5 * d;
                   (*g)[1] = 1.0 + 2e-5 * d;
                   return x[1] + 1e-5 * d * d;
                 },
                 vec({-kInf, 0.0}), vec({kInf, kInf}), vec({10.0, 1.0}), vec({0.0, 0.0}), 0.0});
    p.push_back({"hs4",
                 [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
                   (*g)[0] = (x[0] + 1) * (x[0] + 1);
                   (*g)[1] = 1.0;
                   return std::pow(x[0] + 1, 3) / 3 + x[1];
                 },
                 vec({1.0, 0.0}), vec({kInf, kInf}), vec({1.125, 0.125}), vec({1.0, 0.0}), 8.0 / 3.0});
    p.push_back({"hs5",
                 [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
                   const double c = std::cos(x[0] + x[1]), d = x[0] - x[1];
                   (*g)[0] = c + 2 * d - 1.5;
                   (*g)[1] = c - 2 * d + 2.5;
                   return std::sin(x[0] + x[1]) + d * d - 1.5 * x[0] + 2.5 * x[1] + 1;
                 },
                 vec({-1.5, -3.0}), vec({4.0, 3.0}), vec({0.0, 0.0}), vec({0.5 - M_PI / 3, -0.5 - M_PI / 3}),
                 -std::sqrt(3.0) / 2 - M_PI / 3});
    p.push_back({"hs38",
                 [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
                   const double a = x[1] - x[0] * x[0], b = x[3] - x[2] * x[2];
                   (*g)[0] = -400 * x[0] * a - 2 * (1 - x[0]);
                   (*g)[1] = 200 * a + 20.2 * (x[1] - 1) + 19.8 * (x[3] - 1);
                   (*g)[2] = -360 * x[2] * b - 2 * (1 - x[2]);
                   (*g)[3] = 180 * b + 20.2 * (x[3] - 1) + 19.8 * (x[1] - 1);
                   return 100 * a * a + (1 - x[0]) * (1 - x[0]) + 90 * b * b + (1 - x[2]) * (1 - x[2]) +
                          10.1 * ((x[1] - 1) * (x[1] - 1) + (x[3] - 1) * (x[3] - 1)) + 19.8 * (x[1] - 1) * (x[3] - 1);
                 },
                 Eigen::VectorXd::Constant(4, -10.0), Eigen::VectorXd::Constant(4, 10.0), vec({-3, -1, -3, -1}),
                 Eigen::VectorXd::Ones(4), 0.0});
    p.push_back({"hs45",
                 [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
                   const double prod = x.prod();
                   for (int i = 0; i < 5; ++i) {
                     double others = 1.0;
                     for (int j = 0; j < 5; ++j)
                       if (j != i) others *= x[j];
                     (*g)[i] = -others / 120;
                   }
                   return 2.0 - prod / 120;
                 },
                 Eigen::VectorXd::Zero(5), vec({1, 2, 3, 4, 5}), Eigen::VectorXd::Constant(5, 2.0),
                 vec({1, 2, 3, 4, 5}), 1.0});
    p.push_back({"booth_bounded",
                 [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
                   const double a = x[0] + 2 * x[1] - 7, b = 2 * x[0] + x[1] - 5;
                   (*g)[0] = 2 * a + 4 * b;
                   (*g)[1] = 4 * a + 2 * b;
                   return a * a + b * b;
                 },
                 vec({-kInf, -kInf}), vec({0.5, kInf}), vec({0.0, 0.0}), vec({0.5, 3.4}), 0.45});
    p.push_back({"rosenbrock", [](const Eigen::VectorXd& x, Eigen::VectorXd* g) { return chained_rosenbrock(x, g); },
                 vec({-kInf, -kInf}), vec({kInf, kInf}), vec({-1.2, 1.0}), vec({1.0, 1.0}), 0.0});
    return p;
  }();
  return problems;
}

// Args: problem index, solver (0 own, 1 reference). Tolerances: pgtol 1e-10, ftol 0.
void BM_LbfgsbClassic(benchmark::State& state) {
  const Classic& p = classic_problems()[static_cast<size_t>(state.range(0))];
  voxgrasp::LbfgsbOptions options;
  options.solver = state.range(1) == 0 ? voxgrasp::LbfgsbSolver::kOwn : voxgrasp::LbfgsbSolver::kReference;
  options.pgtol = 1e-10;
  options.ftol = 0.0;
  options.max_iterations = 1000;
  options.max_evaluations = 2000;
  voxgrasp::LbfgsbSummary s;
  Eigen::VectorXd x;
  for (auto _ : state) {
    x = p.start;
    s = voxgrasp::lbfgsb_minimize(p.f, p.lower, p.upper, &x, options);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["f_error"] = s.final_cost - p.f_star;
  state.counters["x_error"] = (x - p.x_star).lpNorm<Eigen::Infinity>();
  state.counters["iterations"] = s.iterations;
  state.counters["evaluations"] = s.evaluations;
  state.SetLabel(p.name + std::string(", ") + to_string(options.solver) + ", " + to_string(s.status));
}
BENCHMARK(BM_LbfgsbClassic)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6}, {0, 1}})->Unit(benchmark::kMicrosecond);

}  // namespace
