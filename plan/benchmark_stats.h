// The records of a benchmark run (one per trial and per scene) and their statistics: success
// rates with 95% Wilson intervals, paired-bootstrap success ratios between planners, planning-time
// quantiles, each by either judge (the quasi-static simulator or MuJoCo), and how often the two
// judges agree. BenchmarkResult's report (tables, JSON, CSV) is in plan/benchmark_report.cpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "data/hand/grasp_config.h"
#include "data/sim/grasp_simulator.h"
#include "data/sim/judge_agreement.h"
#include "data/sim/judge_choice.h"
#include "data/sim/physics_judge.h"
#include "plan/benchmark_options.h"
#include "plan/planner.h"

namespace voxgrasp {

// One planned and simulated grasp.
struct BenchmarkTrial {
  int object = 0;  // index into BenchmarkResult::objects
  int scene = 0;   // global scene index (object · poses + pose)
  int pose = 0;    // pose of the object
  GraspType type = GraspType::kSide;
  BenchmarkPlanner planner = BenchmarkPlanner::kHeuristic;
  double predicted = 0.0;          // the classifier's p(y=1 | θ, z) of the plan (heuristic: of its sample)
  double initial_predicted = 0.0;  // p of the chosen start (heuristic: same as predicted)
  bool simulated = false;          // false only when the planner failed (no θ to simulate)
  GraspOutcome outcome = GraspOutcome::kNoContact;  // the simulator's verdict on the true mesh
  std::string reason;                               // SimulationResult::detail (or why nothing was simulated)
  // The simulator's verdict on the chosen start θ0 before optimisation (heuristic: the sample
  // itself): separates what the prior's samples give from what inference adds.
  GraspOutcome initial_outcome = GraspOutcome::kNoContact;
  PlanStatus status = PlanStatus::kFailed;  // heuristic: success / collision by the same perceived test
  int iterations = 0;                       // L-BFGS-B iterations of the chosen start (heuristic: 0)
  int starts_run = 0;                       // starts incl. replacements (heuristic: 1)
  int colliding_starts = 0;                 // starts whose optimised preshape collides with the perceived scene
  int colliding_initial = 0;                // starts whose initial θ0 already collides
  int raised_starts = 0;                    // starts whose optimised θ has a higher classifier p than their θ0
  int outside_bounds = 0;                   // starts whose optimised θ lies outside the planning bounds
  Eigen::VectorXd theta;                    // the simulated plan θ [14], perceived object frame (empty if none)
  std::vector<PlanStart> starts;            // every start of the plan, in start order (heuristic: none)
  int chosen_start = -1;                    // index into starts of the one the plan kept (-1: none)
  double seconds = 0.0;                     // planning time (plan_grasp, or the heuristic sample); excludes
                                            // perception and the encoder (once per scene, in BenchmarkScene)
  // The MuJoCo judge's verdict on θ (judge mujoco or both; θ0 is not judged by it).
  bool physics_judged = false;  // false when MuJoCo did not run or nothing was simulated
  PhysicsOutcome physics_outcome = PhysicsOutcome::kNoContact;
  std::string physics_reason;                                   // PhysicsResult::detail
  bool held() const { return outcome == GraspOutcome::kHeld; }  // by the quasi-static simulator
  // Held by one judge: kQuasiStatic = held(); kMujoco = judged and held in MuJoCo. kBoth throws.
  bool held_by(JudgeChoice which) const;
};

struct BenchmarkScene {
  int object = 0, pose = 0, index = 0;
  bool perceived = false;  // false: perception failed, no trials
  std::string skip_reason;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // perceived extent, metres
  double perception_seconds = 0.0, encoder_seconds = 0.0;
};

// Counts of a set of trials (one table cell, or one planner), `held` by one judge.
struct BenchmarkCell {
  int trials = 0;
  int held = 0;
  double predicted_sum = 0.0;
  int status[3] = {0, 0, 0};                  // by PlanStatus: success, collision, failed
  int outcomes[kNumGraspOutcomes] = {};       // by GraspOutcome: held, collision, no_contact, slipped, pushed
  int physics_judged = 0;                     // trials the MuJoCo judge graded
  int physics_outcomes[5] = {0, 0, 0, 0, 0};  // by PhysicsOutcome: held, dropped, pushed, collision, no_contact
  int held_when_plan_free = 0;                // held (by the judge add() counted) among status success
  int held_at_start = 0;                      // simulated trials whose chosen start θ0 was held (quasi-static)
  int starts = 0, raised_starts = 0;          // all starts of the trials, and those whose p rose
  int outside_bounds = 0;                     // starts whose optimised θ left the planning bounds
  double rate() const { return trials > 0 ? static_cast<double>(held) / trials : 0.0; }
  // 95% Wilson score interval of the success rate (both 0 without trials).
  void rate_interval(double* lo, double* hi) const;
  double mean_predicted() const { return trials > 0 ? predicted_sum / trials : 0.0; }
  // Counts t, `held` and `held_when_plan_free` by `which` (kQuasiStatic or kMujoco).
  void add(const BenchmarkTrial& t, JudgeChoice which = JudgeChoice::kQuasiStatic);
};

// How many times as often `planner` held as `baseline` on the same scenes of one grasp type,
// with a 95% percentile interval from a paired bootstrap over scenes (each resample draws scenes
// with replacement and keeps both planners' trials of a drawn scene together).
struct BenchmarkRatio {
  bool defined = false;  // false when the baseline never held (no ratio)
  double ratio = 0.0;    // held(planner) / held(baseline) over all the scenes
  double lo = 0.0, hi = 0.0;
  int scenes = 0;     // scenes with a trial of both
  int resamples = 0;  // bootstrap resamples with a defined ratio
};

struct BenchmarkTiming {
  int count = 0;
  double median = 0.0, p95 = 0.0, mean = 0.0;  // seconds
};

struct BenchmarkResult {
  std::vector<std::string> objects;  // names (mesh file stems)
  std::vector<BenchmarkPlanner> planners;
  std::vector<GraspType> types;
  std::vector<BenchmarkScene> scenes;
  std::vector<BenchmarkTrial> trials;  // in (scene, type, planner) order
  double seconds = 0.0;                // wall time of the whole run
  int threads = 1;
  int classifiers = 1;  // the classifier ensemble's members (classifier.h5, classifier_2.h5, ...)
  BenchmarkParallel parallel = BenchmarkParallel::kTrials;
  JudgeChoice judge = JudgeChoice::kQuasiStatic;  // the run's options.judge
  bool mujoco_ran() const { return uses_mujoco(judge); }

  int skipped_scenes() const;
  // Cell of object o (o == objects.size(): all objects), planner, type; held by `which`
  // (kQuasiStatic or kMujoco).
  BenchmarkCell cell(int object, BenchmarkPlanner planner, GraspType type,
                     JudgeChoice which = JudgeChoice::kQuasiStatic) const;
  // Every trial of one planner (both types).
  BenchmarkCell planner_cell(BenchmarkPlanner planner, JudgeChoice which = JudgeChoice::kQuasiStatic) const;
  BenchmarkTiming timing(BenchmarkPlanner planner) const;
  // Median perception and encoder seconds over the perceived scenes (0 without any).
  void scene_medians(double* perception, double* encoder) const;
  // Paired bootstrap (`resamples` draws, Rng(seed): deterministic) of held(planner) / held(baseline),
  // held by `which`.
  BenchmarkRatio success_ratio(BenchmarkPlanner planner, BenchmarkPlanner baseline, GraspType type,
                               JudgeChoice which = JudgeChoice::kQuasiStatic, int resamples = 2000,
                               std::uint64_t seed = 1) const;
  // The judges' agreement over the trials both judged, of one grasp type (nullopt: all types).
  JudgeAgreement agreement(std::optional<GraspType> type = std::nullopt) const;

  // The report, in plan/benchmark_report.cpp. The tables as text: per grasp type and per judge
  // the run used (quasi-static, MuJoCo, one after the other), rows objects + "all", columns
  // planners, each cell "rate [mean predicted p]", then the all row's 95% intervals and, when the
  // heuristic is among the planners, each planner's success ratio to it; with MuJoCo, the judges'
  // agreement per type and overall; then time and plan status / outcome counts per planner (and
  // the MuJoCo outcome counts).
  std::string table_text() const;
  // The same as one JSON object: the quasi-static tables at the top level ("table",
  // "ratio_to_heuristic", "planners"), "judge", and when MuJoCo ran "mujoco" (the same layout)
  // and "agreement" (per type and "all").
  std::string to_json() const;
  // One row per trial: object, scene, pose, type, planner, predicted, initial_predicted, outcome,
  // held, reason, status, iterations, starts, colliding_starts, colliding_initial, seconds,
  // initial_outcome, raised_starts, outside_bounds, physics_outcome ("not_judged" when MuJoCo did
  // not judge the trial), physics_held (1/0, empty when not judged), physics_reason.
  void write_csv(const std::string& path) const;
  // One row per start of every planned trial (the heuristic has none): object, scene, pose, type,
  // planner, start, initial_predicted, predicted, raised, initial_log_prior, log_prior,
  // initial_cost, cost, iterations, evaluations, lbfgsb_status, collides, chosen (the start the plan kept),
  // theta0_0..theta0_{D-1}, theta_0..theta_{D-1}.
  void write_starts_csv(const std::string& path) const;
};

}  // namespace voxgrasp
