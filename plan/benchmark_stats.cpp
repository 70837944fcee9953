// Statistics of a benchmark run; see benchmark_stats.h.
#include "plan/benchmark_stats.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "core/random.h"

namespace voxgrasp {

static_assert(static_cast<int>(PhysicsOutcome::kNoContact) == 4, "BenchmarkCell::physics_outcomes has 5 slots");

bool BenchmarkTrial::held_by(JudgeChoice which) const {
  switch (which) {
    case JudgeChoice::kQuasiStatic: return held();
    case JudgeChoice::kMujoco: return physics_judged && physics_outcome == PhysicsOutcome::kHeld;
    case JudgeChoice::kBoth: break;
  }
  VG_FAIL("benchmark: held_by needs one judge (quasi_static or mujoco), got '" << judge_choice_name(which) << "'");
}

void BenchmarkCell::add(const BenchmarkTrial& t, JudgeChoice which) {
  const bool h = t.held_by(which);
  ++trials;
  if (h) ++held;
  predicted_sum += t.predicted;
  ++status[static_cast<int>(t.status)];
  if (t.simulated) ++outcomes[static_cast<int>(t.outcome)];
  if (t.physics_judged) {
    ++physics_judged;
    ++physics_outcomes[static_cast<int>(t.physics_outcome)];
  }
  if (t.status == PlanStatus::kSuccess && h) ++held_when_plan_free;
  if (t.simulated && t.initial_outcome == GraspOutcome::kHeld) ++held_at_start;
  starts += t.starts_run;
  raised_starts += t.raised_starts;
  outside_bounds += t.outside_bounds;
}

void BenchmarkCell::rate_interval(double* lo, double* hi) const {
  *lo = *hi = 0.0;
  if (trials <= 0) return;
  const double z = 1.959963984540054, n = trials, p = rate();
  const double denom = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denom;
  *lo = std::max(0.0, centre - half);
  *hi = std::min(1.0, centre + half);
}

int BenchmarkResult::skipped_scenes() const {
  int n = 0;
  for (const auto& s : scenes) n += s.perceived ? 0 : 1;
  return n;
}

BenchmarkCell BenchmarkResult::cell(int object, BenchmarkPlanner planner, GraspType type, JudgeChoice which) const {
  BenchmarkCell c;
  const bool all = object >= static_cast<int>(objects.size());
  for (const auto& t : trials)
    if ((all || t.object == object) && t.planner == planner && t.type == type) c.add(t, which);
  return c;
}

BenchmarkCell BenchmarkResult::planner_cell(BenchmarkPlanner planner, JudgeChoice which) const {
  BenchmarkCell c;
  for (const auto& t : trials)
    if (t.planner == planner) c.add(t, which);
  return c;
}

JudgeAgreement BenchmarkResult::agreement(std::optional<GraspType> type) const {
  std::vector<std::pair<bool, bool>> pairs;
  for (const auto& t : trials)
    if (t.simulated && t.physics_judged && (!type || t.type == *type))
      pairs.emplace_back(t.held_by(JudgeChoice::kQuasiStatic), t.held_by(JudgeChoice::kMujoco));
  return judge_agreement(pairs);
}

BenchmarkRatio BenchmarkResult::success_ratio(BenchmarkPlanner planner, BenchmarkPlanner baseline, GraspType type,
                                              JudgeChoice which, int resamples, std::uint64_t seed) const {
  VG_CHECK(resamples >= 0, "benchmark: resamples is " << resamples << ", expected >= 0");
  // Per scene: held by planner, held by baseline (-1: no trial).
  std::vector<std::array<int, 2>> per_scene(scenes.size(), {-1, -1});
  for (const auto& t : trials) {
    if (t.type != type || t.scene < 0 || t.scene >= static_cast<int>(scenes.size())) continue;
    if (t.planner == planner) per_scene[static_cast<size_t>(t.scene)][0] = t.held_by(which) ? 1 : 0;
    if (t.planner == baseline) per_scene[static_cast<size_t>(t.scene)][1] = t.held_by(which) ? 1 : 0;
  }
  std::vector<std::array<int, 2>> paired;
  for (const auto& s : per_scene)
    if (s[0] >= 0 && s[1] >= 0) paired.push_back(s);
  BenchmarkRatio r;
  r.scenes = static_cast<int>(paired.size());
  int a = 0, b = 0;
  for (const auto& s : paired) {
    a += s[0];
    b += s[1];
  }
  if (b == 0) return r;
  r.defined = true;
  r.ratio = static_cast<double>(a) / b;
  Rng rng(seed);
  std::vector<double> ratios;
  ratios.reserve(static_cast<size_t>(resamples));
  const auto n = static_cast<std::int64_t>(paired.size());
  for (int k = 0; k < resamples; ++k) {
    int ra = 0, rb = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      const auto& s = paired[static_cast<size_t>(rng.integer(0, n - 1))];
      ra += s[0];
      rb += s[1];
    }
    if (rb > 0) ratios.push_back(static_cast<double>(ra) / rb);
  }
  r.resamples = static_cast<int>(ratios.size());
  r.lo = r.hi = r.ratio;
  if (!ratios.empty()) {
    std::sort(ratios.begin(), ratios.end());
    auto at = [&](double q) {
      return ratios[static_cast<size_t>(std::floor(q * static_cast<double>(ratios.size() - 1)))];
    };
    r.lo = at(0.025);
    r.hi = at(0.975);
  }
  return r;
}

BenchmarkTiming BenchmarkResult::timing(BenchmarkPlanner planner) const {
  std::vector<double> v;
  for (const auto& t : trials)
    if (t.planner == planner) v.push_back(t.seconds);
  BenchmarkTiming out;
  out.count = static_cast<int>(v.size());
  if (v.empty()) return out;
  std::sort(v.begin(), v.end());
  // Linear interpolation between order statistics.
  auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(pos));
    const size_t hi = std::min(v.size() - 1, lo + 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  out.median = quantile(0.5);
  out.p95 = quantile(0.95);
  double sum = 0.0;
  for (double x : v) sum += x;
  out.mean = sum / static_cast<double>(v.size());
  return out;
}

namespace {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void BenchmarkResult::scene_medians(double* perception, double* encoder) const {
  std::vector<double> p, e;
  for (const auto& s : scenes)
    if (s.perceived) {
      p.push_back(s.perception_seconds);
      e.push_back(s.encoder_seconds);
    }
  *perception = median_of(p);
  *encoder = median_of(e);
}

}  // namespace voxgrasp
