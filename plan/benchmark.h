// The simulated planning benchmark (issue 7, the paper's Figures 4 and 5 in simulation): objects
// never used in training, several scenes (poses) each, both grasp types, four planners:
//   heuristic  the data-collection heuristic planner alone (data/heuristic_planner.h), one sample
//              per trial, in the perceived object frame;
//   uniform, gmm, mdn
//              plan_grasp() (plan/planner.h) with that prior, the models of a models folder loaded
//              as `voxgrasp plan` loads them (plan/plan_from_depth.h load_plan_models).
// Every scene goes through exactly the sequence of `datagen grasps` (data/datagen_grasps.cpp):
// SceneSampler (stable resting pose) → noisy depth render → perception → partial 32³ grid in the
// perceived object frame, so the planners see what training saw. Every plan is simulated on the
// TRUE mesh at its true pose (GraspSimulator, palm in world = perceived world_from_object · plan),
// exactly as datagen labels grasps.
//
// Randomness: scene g = object · poses_per_object + pose uses Rng::stream(seed, g) (scene, noise);
// the trials of one scene and grasp type share one planner seed and one heuristic stream (common
// random numbers across planners), so results depend on the seed only, not on the thread count.
// Parallelism (OpenMP): either over trials (each thread its own copy of the models, planner
// single-threaded) or over the planner's starts (trials in order); see BenchmarkParallel.
//
//   BenchmarkOptions o;  o.mesh_paths = list_mesh_files(dir);  o.models_dir = "runs/x/models";
//   BenchmarkResult r = run_benchmark(o);
//   std::puts(r.table_text().c_str());  r.write_csv("out/benchmark.csv");
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "data/grasp_config.h"
#include "data/grasp_simulator.h"
#include "data/heuristic_planner.h"
#include "data/perception.h"
#include "data/renderer.h"
#include "data/scene.h"
#include "data/sensor_noise.h"
#include "plan/planner.h"
#include "plan/priors.h"

namespace voxgrasp {

enum class BenchmarkPlanner { kHeuristic = 0, kUniform = 1, kGmm = 2, kMdn = 3 };
constexpr int kNumBenchmarkPlanners = 4;
const char* benchmark_planner_name(BenchmarkPlanner p);                // "heuristic", "uniform", ...
BenchmarkPlanner benchmark_planner_from_string(const std::string& name);  // throws listing the names

// Which loop runs in parallel. kTrials: trials on `threads` threads, each plan on one thread (the
// models are loaded once per thread). kStarts: trials in order, each plan's starts on `threads`.
enum class BenchmarkParallel { kTrials, kStarts };
const char* benchmark_parallel_name(BenchmarkParallel p);                 // "trials", "starts"
BenchmarkParallel benchmark_parallel_from_string(const std::string& name);

struct BenchmarkOptions {
  std::vector<std::string> mesh_paths;  // one object per mesh (its file stem names it)
  double mesh_scale = 1.0;
  std::string models_dir;               // classifier.h5, gmm.h5, mdn.h5 (needed for the planners named)
  std::string hand_yaml = "configs/hands/allegro.yaml";
  int poses_per_object = 2;             // scenes per object
  std::vector<GraspType> types = {GraspType::kSide, GraspType::kOverhead};
  std::vector<BenchmarkPlanner> planners = {BenchmarkPlanner::kHeuristic, BenchmarkPlanner::kUniform,
                                            BenchmarkPlanner::kGmm, BenchmarkPlanner::kMdn};
  std::uint64_t seed = 7;
  SceneSamplerOptions scene;            // as datagen grasps (stable resting poses)
  SensorNoiseOptions noise;
  RenderOptions render;
  PerceptionOptions perception;
  HeuristicPlannerOptions heuristic;    // usually load_heuristic_planner_options(hand_yaml)
  UniformPriorOptions uniform;
  SimulatorOptions simulator;
  PlannerOptions planner;               // its type, seed and threads are set per trial
  BenchmarkParallel parallel = BenchmarkParallel::kTrials;
  int threads = 0;                      // 0: OpenMP's default
  std::FILE* progress = stderr;         // nullptr: no progress bar

  bool IsValid(std::string* why) const;
  void validate() const;  // throws "benchmark: ..."
};

// One planned and simulated grasp.
struct BenchmarkTrial {
  int object = 0;                 // index into BenchmarkResult::objects
  int scene = 0;                  // global scene index (object · poses + pose)
  int pose = 0;                   // pose of the object
  GraspType type = GraspType::kSide;
  BenchmarkPlanner planner = BenchmarkPlanner::kHeuristic;
  double predicted = 0.0;         // the classifier's p(y=1 | θ, z) of the plan (heuristic: of its sample)
  double initial_predicted = 0.0; // p of the chosen start (heuristic: same as predicted)
  bool simulated = false;         // false only when the planner failed (no θ to simulate)
  GraspOutcome outcome = GraspOutcome::kNoContact;  // the simulator's verdict on the true mesh
  std::string reason;             // SimulationResult::detail (or why nothing was simulated)
  // The simulator's verdict on the chosen start θ0 before optimisation (heuristic: the sample
  // itself): separates what the prior's samples give from what inference adds.
  GraspOutcome initial_outcome = GraspOutcome::kNoContact;
  PlanStatus status = PlanStatus::kFailed;  // heuristic: success / collision by the same perceived test
  int iterations = 0;             // L-BFGS-B iterations of the chosen start (heuristic: 0)
  int starts_run = 0;             // starts incl. replacements (heuristic: 1)
  int colliding_starts = 0;       // starts whose optimised preshape collides with the perceived scene
  int colliding_initial = 0;      // starts whose initial θ0 already collides
  int raised_starts = 0;          // starts whose optimised θ has a higher classifier p than their θ0
  int outside_bounds = 0;         // starts whose optimised θ lies outside the planning bounds
  std::vector<PlanStart> starts;  // every start of the plan, in start order (heuristic: none)
  int chosen_start = -1;          // index into starts of the one the plan kept (-1: none)
  double seconds = 0.0;           // planning time (plan_grasp, or the heuristic sample); excludes
                                  // perception and the encoder (once per scene, in BenchmarkScene)
  bool held() const { return outcome == GraspOutcome::kHeld; }
};

struct BenchmarkScene {
  int object = 0, pose = 0, index = 0;
  bool perceived = false;         // false: perception failed, no trials
  std::string skip_reason;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // perceived extent, metres
  double perception_seconds = 0.0, encoder_seconds = 0.0;
};

// Counts of a set of trials (one table cell, or one planner).
struct BenchmarkCell {
  int trials = 0;
  int held = 0;
  double predicted_sum = 0.0;
  int status[3] = {0, 0, 0};      // by PlanStatus: success, collision, failed
  int outcomes[4] = {0, 0, 0, 0}; // by GraspOutcome: held, collision, no_contact, slipped
  int held_when_plan_free = 0;    // held among status success
  int held_at_start = 0;          // simulated trials whose chosen start θ0 was held
  int starts = 0, raised_starts = 0;  // all starts of the trials, and those whose p rose
  int outside_bounds = 0;             // starts whose optimised θ left the planning bounds
  double rate() const { return trials > 0 ? static_cast<double>(held) / trials : 0.0; }
  // 95% Wilson score interval of the success rate (both 0 without trials).
  void rate_interval(double* lo, double* hi) const;
  double mean_predicted() const { return trials > 0 ? predicted_sum / trials : 0.0; }
  void add(const BenchmarkTrial& t);
};

// How many times as often `planner` held as `baseline` on the same scenes of one grasp type,
// with a 95% percentile interval from a paired bootstrap over scenes (each resample draws scenes
// with replacement and keeps both planners' trials of a drawn scene together).
struct BenchmarkRatio {
  bool defined = false;   // false when the baseline never held (no ratio)
  double ratio = 0.0;     // held(planner) / held(baseline) over all the scenes
  double lo = 0.0, hi = 0.0;
  int scenes = 0;         // scenes with a trial of both
  int resamples = 0;      // bootstrap resamples with a defined ratio
};

struct BenchmarkTiming {
  int count = 0;
  double median = 0.0, p95 = 0.0, mean = 0.0;  // seconds
};

struct BenchmarkResult {
  std::vector<std::string> objects;   // names (mesh file stems)
  std::vector<BenchmarkPlanner> planners;
  std::vector<GraspType> types;
  std::vector<BenchmarkScene> scenes;
  std::vector<BenchmarkTrial> trials; // in (scene, type, planner) order
  double seconds = 0.0;               // wall time of the whole run
  int threads = 1;
  BenchmarkParallel parallel = BenchmarkParallel::kTrials;

  int skipped_scenes() const;
  // Cell of object o (o == objects.size(): all objects), planner, type.
  BenchmarkCell cell(int object, BenchmarkPlanner planner, GraspType type) const;
  // Every trial of one planner (both types).
  BenchmarkCell planner_cell(BenchmarkPlanner planner) const;
  BenchmarkTiming timing(BenchmarkPlanner planner) const;
  // Paired bootstrap (`resamples` draws, Rng(seed): deterministic) of held(planner) / held(baseline).
  BenchmarkRatio success_ratio(BenchmarkPlanner planner, BenchmarkPlanner baseline, GraspType type,
                               int resamples = 2000, std::uint64_t seed = 1) const;

  // The tables as text: per grasp type, rows objects + "all", columns planners, each cell
  // "rate [mean predicted p]", then the all row's 95% intervals and, when the heuristic is among the
  // planners, each planner's success ratio to it; then time and plan status / outcome counts per
  // planner.
  std::string table_text() const;
  // The same as one JSON object.
  std::string to_json() const;
  // One row per trial: object, scene, pose, type, planner, predicted, initial_predicted, outcome,
  // held, reason, status, iterations, starts, colliding_starts, colliding_initial, seconds,
  // initial_outcome, raised_starts, outside_bounds.
  void write_csv(const std::string& path) const;
  // One row per start of every planned trial (the heuristic has none): object, scene, pose, type,
  // planner, start, initial_predicted, predicted, raised, initial_log_prior, log_prior,
  // initial_cost, cost, iterations, lbfgsb_status, collides, chosen (the start the plan kept),
  // theta0_0..theta0_{D-1}, theta_0..theta_{D-1}.
  void write_starts_csv(const std::string& path) const;
};

// Loads the hand and the models, runs every trial. Throws voxgrasp::Error for invalid options, a
// missing model file ("models: DIR/gmm.h5 is missing (needed for --prior gmm)") or a mesh that
// does not load.
BenchmarkResult run_benchmark(const BenchmarkOptions& options);

}  // namespace voxgrasp
