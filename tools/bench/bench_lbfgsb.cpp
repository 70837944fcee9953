// Benchmarks of plan/lbfgsb: one full solve of the chained Rosenbrock function (cheap objective, so
// the time is the optimiser's own overhead: Cauchy point, subspace step, line search, updates).
// Arguments: n, bounded (0/1). The planner's problem is n = 14 with every variable boxed.
#include <benchmark/benchmark.h>

#include <cmath>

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
  int iterations = 0, evaluations = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 0.5);
    const voxgrasp::LbfgsbSummary s = voxgrasp::lbfgsb_minimize(chained_rosenbrock, lower, upper, &x);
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
    ->Args({14, 0})
    ->Args({14, 1})
    ->Args({100, 1})
    ->Args({1000, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
