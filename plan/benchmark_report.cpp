// The report of a benchmark run: the tables as text, JSON, the per-trial and per-start CSV; see
// BenchmarkResult (plan/benchmark_stats.h).
#include "plan/benchmark_stats.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/error.h"
#include "core/json_text.h"
#include "core/progress.h"

namespace voxgrasp {

namespace {

std::string jnum(double v) { return json_number(v, 8); }
std::string jstr(const std::string& s) { return json_string(s); }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c == '\n' ? ' ' : c;
  }
  return o + "\"";
}

// One cell, counted by judge `which`: the quasi-static cells as they always were; the MuJoCo
// cells' "outcomes" are PhysicsOutcome counts and they have no held_at_start (θ0 is not judged).
std::string cell_json(const BenchmarkCell& c, JudgeChoice which = JudgeChoice::kQuasiStatic) {
  std::ostringstream os;
  double lo = 0.0, hi = 0.0;
  c.rate_interval(&lo, &hi);
  os << "{\"trials\": " << c.trials << ", \"held\": " << c.held << ", \"rate\": " << jnum(c.rate())
     << ", \"rate_ci95\": [" << jnum(lo) << ", " << jnum(hi) << "]"
     << ", \"mean_predicted\": " << jnum(c.mean_predicted()) << ", \"status\": {\"success\": " << c.status[0]
     << ", \"collision\": " << c.status[1] << ", \"failed\": " << c.status[2] << "}, \"outcomes\": {";
  if (which == JudgeChoice::kMujoco) {
    for (int k = 0; k < 5; ++k)
      os << (k ? ", " : "") << jstr(physics_outcome_name(static_cast<PhysicsOutcome>(k))) << ": "
         << c.physics_outcomes[k];
    os << "}, \"judged\": " << c.physics_judged << ", \"held_when_plan_collision_free\": " << c.held_when_plan_free;
  } else {
    for (int k = 0; k < kNumGraspOutcomes; ++k)
      os << (k ? ", " : "") << jstr(grasp_outcome_name(static_cast<GraspOutcome>(k))) << ": " << c.outcomes[k];
    os << "}, \"held_when_plan_collision_free\": " << c.held_when_plan_free
       << ", \"held_at_start\": " << c.held_at_start;
  }
  os << ", \"starts\": " << c.starts << ", \"raised_starts\": " << c.raised_starts
     << ", \"outside_bounds\": " << c.outside_bounds << "}";
  return os.str();
}

std::string agreement_json(const JudgeAgreement& a) {
  std::ostringstream os;
  os << "{\"pairs\": " << a.pairs() << ", \"both_held\": " << a.both_held
     << ", \"quasi_static_only\": " << a.quasi_static_only << ", \"mujoco_only\": " << a.mujoco_only
     << ", \"neither\": " << a.neither << ", \"agreement\": " << jnum(a.agreement())
     << ", \"kappa\": " << (a.kappa_defined() ? jnum(a.kappa()) : std::string("null")) << "}";
  return os.str();
}

// "side grasps: the judges agree on 14/16 plans (0.88), Cohen's kappa 0.71; both held 5, ..."
std::string agreement_line(const std::string& what, const JudgeAgreement& a) {
  char buf[320];
  char kappa[32];
  if (a.kappa_defined()) std::snprintf(kappa, sizeof kappa, "%.2f", a.kappa());
  else std::snprintf(kappa, sizeof kappa, "-");
  std::snprintf(buf, sizeof buf,
                "%s: the judges agree on %lld/%lld plans (%.2f), Cohen's kappa %s; both held %lld, qs only %lld, "
                "mujoco only %lld, neither %lld\n",
                what.c_str(), static_cast<long long>(a.both_held + a.neither), static_cast<long long>(a.pairs()),
                a.agreement(), kappa, static_cast<long long>(a.both_held), static_cast<long long>(a.quasi_static_only),
                static_cast<long long>(a.mujoco_only), static_cast<long long>(a.neither));
  return buf;
}

bool has_heuristic(const std::vector<BenchmarkPlanner>& planners) {
  return std::find(planners.begin(), planners.end(), BenchmarkPlanner::kHeuristic) != planners.end();
}

}  // namespace

std::string BenchmarkResult::table_text() const {
  std::ostringstream os;
  size_t name_w = 6;
  for (const auto& n : objects) name_w = std::max(name_w, n.size());
  const int col_w = 14;
  const int all = static_cast<int>(objects.size());
  int perceived = 0;
  for (const auto& s : scenes) perceived += s.perceived ? 1 : 0;
  os << "benchmark: " << objects.size() << " objects, " << scenes.size() << " scenes (" << skipped_scenes()
     << " skipped: perception failed), " << trials.size() << " trials in " << format_duration(seconds) << " ("
     << threads << " threads over " << benchmark_parallel_name(parallel) << ")\n";
  // One table of one grasp type by one judge; `heading` names the type (and the judge).
  const auto type_table = [&](GraspType type, JudgeChoice which, const std::string& heading) {
    os << "\n" << heading << perceived << " scenes\n";
    os << std::left << std::setw(static_cast<int>(name_w) + 2) << "object";
    for (BenchmarkPlanner p : planners) os << std::left << std::setw(col_w) << benchmark_planner_name(p);
    os << "\n";
    for (int o = 0; o <= all; ++o) {
      os << std::left << std::setw(static_cast<int>(name_w) + 2)
         << (o == all ? std::string("all") : objects[static_cast<size_t>(o)]);
      for (BenchmarkPlanner p : planners) {
        const BenchmarkCell c = cell(o, p, type, which);
        char buf[64];
        if (c.trials == 0) std::snprintf(buf, sizeof buf, "-");
        else std::snprintf(buf, sizeof buf, "%.2f [%.2f]", c.rate(), c.mean_predicted());
        os << std::left << std::setw(col_w) << buf;
      }
      os << "\n";
    }
    os << std::left << std::setw(static_cast<int>(name_w) + 2) << "  95% (Wilson)";
    for (BenchmarkPlanner p : planners) {
      double lo = 0.0, hi = 0.0;
      cell(all, p, type, which).rate_interval(&lo, &hi);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f-%.2f", lo, hi);
      os << std::left << std::setw(col_w) << buf;
    }
    os << "\n";
    if (has_heuristic(planners)) {
      os << "success ratio to the heuristic (paired bootstrap over scenes, 95%):";
      for (BenchmarkPlanner p : planners) {
        if (p == BenchmarkPlanner::kHeuristic) continue;
        const BenchmarkRatio r = success_ratio(p, BenchmarkPlanner::kHeuristic, type, which);
        char buf[96];
        if (r.defined)
          std::snprintf(buf, sizeof buf, " %s %.2f (%.2f-%.2f)", benchmark_planner_name(p), r.ratio, r.lo, r.hi);
        else std::snprintf(buf, sizeof buf, " %s - (the heuristic never held)", benchmark_planner_name(p));
        os << buf;
      }
      os << "\n";
    }
  };
  // Per grasp type: the quasi-static table (as it always was when it is the only judge), the
  // MuJoCo table under it, then how often the two agree.
  for (GraspType type : types) {
    const std::string name = grasp_type_name(type);
    if (judge == JudgeChoice::kQuasiStatic)
      type_table(type, JudgeChoice::kQuasiStatic, name + " grasps: simulated success rate [mean predicted p], ");
    if (judge == JudgeChoice::kBoth)
      type_table(type, JudgeChoice::kQuasiStatic,
                 name + " grasps, quasi-static judge: simulated success rate [mean predicted p], ");
    if (mujoco_ran()) {
      type_table(type, JudgeChoice::kMujoco, name + " grasps, MuJoCo judge: physics success rate [mean predicted p], ");
      os << "\n" << agreement_line(name + " grasps", agreement(type));
    }
  }
  if (mujoco_ran()) os << agreement_line("all grasps", agreement());
  os << "\nper planner (both types): planning time (perception and encoder excluded), plan status, "
        "simulated outcome\n";
  os << std::left << std::setw(11) << "planner" << std::right << std::setw(7) << "trials" << std::setw(11)
     << "median ms" << std::setw(9) << "p95 ms" << std::setw(9) << "success" << std::setw(10) << "collision"
     << std::setw(7) << "failed" << std::setw(7) << "held" << std::setw(10) << "collided" << std::setw(11)
     << "no_contact" << std::setw(8) << "slipped" << std::setw(7) << "pushed" << std::setw(16) << "held|plan free"
     << std::setw(15) << "held at start" << std::setw(14) << "p raised"
     << "\n";
  int outside = 0, planned = 0;  // planning must never return a θ outside its bounds
  for (BenchmarkPlanner p : planners) {
    const BenchmarkCell c = planner_cell(p);
    if (p != BenchmarkPlanner::kHeuristic) {
      outside += c.outside_bounds;
      planned += c.starts;
    }
    const BenchmarkTiming tm = timing(p);
    char med[32], p95[32], free_rate[32], raised[32];
    std::snprintf(med, sizeof med, "%.2f", tm.median * 1e3);
    std::snprintf(p95, sizeof p95, "%.2f", tm.p95 * 1e3);
    if (c.status[0] > 0) std::snprintf(free_rate, sizeof free_rate, "%d/%d", c.held_when_plan_free, c.status[0]);
    else std::snprintf(free_rate, sizeof free_rate, "-");
    // Starts whose optimised p(y=1 | θ, z) is above their θ0's (at least 90% of them should be).
    if (p != BenchmarkPlanner::kHeuristic) std::snprintf(raised, sizeof raised, "%d/%d", c.raised_starts, c.starts);
    else std::snprintf(raised, sizeof raised, "-");
    os << std::left << std::setw(11) << benchmark_planner_name(p) << std::right << std::setw(7) << c.trials
       << std::setw(11) << med << std::setw(9) << p95 << std::setw(9) << c.status[0] << std::setw(10) << c.status[1]
       << std::setw(7) << c.status[2] << std::setw(7) << c.outcomes[0] << std::setw(10) << c.outcomes[1]
       << std::setw(11) << c.outcomes[2] << std::setw(8) << c.outcomes[3] << std::setw(7) << c.outcomes[4]
       << std::setw(16) << free_rate << std::setw(15) << c.held_at_start << std::setw(14) << raised << "\n";
  }
  if (mujoco_ran()) {
    os << "\nper planner (both types): MuJoCo outcome of the simulated plans\n";
    os << std::left << std::setw(11) << "planner" << std::right << std::setw(7) << "judged";
    for (int k = 0; k < 5; ++k) os << std::setw(11) << physics_outcome_name(static_cast<PhysicsOutcome>(k));
    os << std::setw(16) << "held|plan free"
       << "\n";
    for (BenchmarkPlanner p : planners) {
      const BenchmarkCell c = planner_cell(p, JudgeChoice::kMujoco);
      char free_rate[32];
      if (c.status[0] > 0) std::snprintf(free_rate, sizeof free_rate, "%d/%d", c.held_when_plan_free, c.status[0]);
      else std::snprintf(free_rate, sizeof free_rate, "-");
      os << std::left << std::setw(11) << benchmark_planner_name(p) << std::right << std::setw(7) << c.physics_judged;
      for (int k = 0; k < 5; ++k) os << std::setw(11) << c.physics_outcomes[k];
      os << std::setw(16) << free_rate << "\n";
    }
  }
  if (planned > 0) os << "optimised starts outside their bounds: " << outside << " of " << planned << "\n";
  double perception_s = 0.0, encoder_s = 0.0;
  scene_medians(&perception_s, &encoder_s);
  char once[128];
  std::snprintf(once, sizeof once, "per scene (median): perception %.2f ms, encoder %.2f ms\n", perception_s * 1e3,
                encoder_s * 1e3);
  os << once;
  for (const auto& s : scenes)
    if (!s.perceived) {
      os << "first skipped scene (" << objects[static_cast<size_t>(s.object)] << " pose " << s.pose
         << "): " << s.skip_reason << "\n";
      break;
    }
  return os.str();
}

std::string BenchmarkResult::to_json() const {
  std::ostringstream os;
  const int all = static_cast<int>(objects.size());
  os << "{\"objects\": [";
  for (size_t i = 0; i < objects.size(); ++i) os << (i ? ", " : "") << jstr(objects[i]);
  os << "], \"scenes\": " << scenes.size() << ", \"skipped_scenes\": " << skipped_scenes()
     << ", \"trials\": " << trials.size() << ", \"seconds\": " << jnum(seconds) << ", \"threads\": " << threads
     << ", \"classifiers\": " << classifiers << ", \"parallel\": " << jstr(benchmark_parallel_name(parallel))
     << ", \"judge\": " << jstr(judge_choice_name(judge));
  double perception_s = 0.0, encoder_s = 0.0;
  scene_medians(&perception_s, &encoder_s);
  os << ", \"scene_time_s\": {\"perception_median\": " << jnum(perception_s)
     << ", \"encoder_median\": " << jnum(encoder_s) << "}, ";
  // "table": {...}[, "ratio_to_heuristic": {...}] of one judge.
  const auto tables = [&](JudgeChoice which) {
    os << "\"table\": {";
    for (size_t ti = 0; ti < types.size(); ++ti) {
      os << (ti ? ", " : "") << jstr(grasp_type_name(types[ti])) << ": {";
      for (int o = 0; o <= all; ++o) {
        os << (o ? ", " : "") << jstr(o == all ? std::string("all") : objects[static_cast<size_t>(o)]) << ": {";
        for (size_t pi = 0; pi < planners.size(); ++pi)
          os << (pi ? ", " : "") << jstr(benchmark_planner_name(planners[pi])) << ": "
             << cell_json(cell(o, planners[pi], types[ti], which), which);
        os << "}";
      }
      os << "}";
    }
    os << "}";
    // Success ratios to the heuristic (paired bootstrap), when it ran.
    if (!has_heuristic(planners)) return;
    os << ", \"ratio_to_heuristic\": {";
    for (size_t ti = 0; ti < types.size(); ++ti) {
      os << (ti ? ", " : "") << jstr(grasp_type_name(types[ti])) << ": {";
      bool first = true;
      for (BenchmarkPlanner p : planners) {
        if (p == BenchmarkPlanner::kHeuristic) continue;
        const BenchmarkRatio r = success_ratio(p, BenchmarkPlanner::kHeuristic, types[ti], which);
        os << (first ? "" : ", ") << jstr(benchmark_planner_name(p)) << ": ";
        first = false;
        if (r.defined)
          os << "{\"ratio\": " << jnum(r.ratio) << ", \"ci95\": [" << jnum(r.lo) << ", " << jnum(r.hi)
             << "], \"scenes\": " << r.scenes << ", \"resamples\": " << r.resamples << "}";
        else os << "null";
      }
      os << "}";
    }
    os << "}";
  };
  tables(JudgeChoice::kQuasiStatic);
  os << ", \"planners\": {";
  for (size_t pi = 0; pi < planners.size(); ++pi) {
    const BenchmarkTiming tm = timing(planners[pi]);
    os << (pi ? ", " : "") << jstr(benchmark_planner_name(planners[pi]))
       << ": {\"time_s\": {\"median\": " << jnum(tm.median) << ", \"p95\": " << jnum(tm.p95)
       << ", \"mean\": " << jnum(tm.mean) << "}, \"all\": " << cell_json(planner_cell(planners[pi])) << "}";
  }
  os << "}";
  if (mujoco_ran()) {
    os << ", \"mujoco\": {";
    tables(JudgeChoice::kMujoco);
    os << ", \"planners\": {";
    for (size_t pi = 0; pi < planners.size(); ++pi)
      os << (pi ? ", " : "") << jstr(benchmark_planner_name(planners[pi]))
         << ": {\"all\": " << cell_json(planner_cell(planners[pi], JudgeChoice::kMujoco), JudgeChoice::kMujoco) << "}";
    os << "}}, \"agreement\": {";
    for (GraspType type : types) os << jstr(grasp_type_name(type)) << ": " << agreement_json(agreement(type)) << ", ";
    os << "\"all\": " << agreement_json(agreement()) << "}";
  }
  os << "}";
  return os.str();
}

void BenchmarkResult::write_csv(const std::string& path) const {
  std::ofstream f(path);
  VG_CHECK(f.good(), "benchmark: cannot write " << path);
  f << "object,scene,pose,type,planner,predicted,initial_predicted,outcome,held,reason,status,iterations,"
       "starts,colliding_starts,colliding_initial,seconds,initial_outcome,raised_starts,outside_bounds,"
       "physics_outcome,physics_held,physics_reason\n";
  for (const auto& t : trials) {
    f << csv_field(objects[static_cast<size_t>(t.object)]) << ',' << t.scene << ',' << t.pose << ','
      << grasp_type_name(t.type) << ',' << benchmark_planner_name(t.planner) << ',' << jnum(t.predicted) << ','
      << jnum(t.initial_predicted) << ',' << (t.simulated ? grasp_outcome_name(t.outcome) : "not_simulated") << ','
      << (t.held() && t.simulated ? 1 : 0) << ',' << csv_field(t.reason) << ',' << to_string(t.status) << ','
      << t.iterations << ',' << t.starts_run << ',' << t.colliding_starts << ',' << t.colliding_initial << ','
      << jnum(t.seconds) << ',' << (t.simulated ? grasp_outcome_name(t.initial_outcome) : "not_simulated") << ','
      << t.raised_starts << ',' << t.outside_bounds << ','
      << (t.physics_judged ? physics_outcome_name(t.physics_outcome) : "not_judged") << ','
      << (t.physics_judged ? (t.held_by(JudgeChoice::kMujoco) ? "1" : "0") : "") << ',' << csv_field(t.physics_reason)
      << '\n';
  }
  VG_CHECK(f.good(), "benchmark: error writing " << path);
}

void BenchmarkResult::write_starts_csv(const std::string& path) const {
  std::ofstream f(path);
  VG_CHECK(f.good(), "benchmark: cannot write " << path);
  long dims = 0;
  for (const auto& t : trials)
    for (const PlanStart& st : t.starts) dims = std::max(dims, static_cast<long>(st.theta.size()));
  f << "object,scene,pose,type,planner,start,initial_predicted,predicted,raised,initial_log_prior,log_prior,"
       "initial_cost,cost,iterations,evaluations,lbfgsb_status,collides,chosen";
  for (const char* name : {"theta0_", "theta_"})
    for (long d = 0; d < dims; ++d) f << ',' << name << d;
  f << '\n';
  auto put_vector = [&](const Eigen::VectorXd& v) {
    for (long d = 0; d < dims; ++d) f << ',' << (d < v.size() ? jnum(v[d]) : std::string());
  };
  for (const auto& t : trials)
    for (size_t i = 0; i < t.starts.size(); ++i) {
      const PlanStart& st = t.starts[i];
      f << csv_field(objects[static_cast<size_t>(t.object)]) << ',' << t.scene << ',' << t.pose << ','
        << grasp_type_name(t.type) << ',' << benchmark_planner_name(t.planner) << ',' << st.index << ','
        << jnum(st.initial_probability) << ',' << jnum(st.probability) << ','
        << (st.probability > st.initial_probability ? 1 : 0) << ',' << jnum(st.initial_prior_log_density) << ','
        << jnum(st.prior_log_density) << ',' << jnum(st.initial_cost) << ',' << jnum(st.cost) << ',' << st.iterations
        << ',' << st.evaluations << ',' << to_string(st.status) << ',' << (st.collision ? 1 : 0) << ','
        << (static_cast<int>(i) == t.chosen_start ? 1 : 0);
      put_vector(st.theta0);
      put_vector(st.theta);
      f << '\n';
    }
  VG_CHECK(f.good(), "benchmark: error writing " << path);
}

}  // namespace voxgrasp
