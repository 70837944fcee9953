// What the simulated planning benchmark runs (plan/benchmark.h): the planners, the objects, the
// scenes and the settings of every stage, with their validity check.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "data/hand/grasp_config.h"
#include "data/hand/heuristic_planner.h"
#include "data/perception/perception.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/render/sensor_noise.h"
#include "data/sim/convex_decomposition.h"
#include "data/sim/grasp_simulator.h"
#include "data/sim/judge_choice.h"
#include "data/sim/physics_judge.h"
#include "plan/planner.h"
#include "plan/priors.h"

namespace voxgrasp {

enum class BenchmarkPlanner { kHeuristic = 0, kUniform = 1, kGmm = 2, kMdn = 3 };
constexpr int kNumBenchmarkPlanners = 4;
const char* benchmark_planner_name(BenchmarkPlanner p);                   // "heuristic", "uniform", ...
BenchmarkPlanner benchmark_planner_from_string(const std::string& name);  // throws listing the names

// Which loop runs in parallel. kTrials: trials on `threads` threads, each plan on one thread (the
// models are loaded once per thread). kStarts: trials in order, each plan's starts on `threads`.
enum class BenchmarkParallel { kTrials, kStarts };
const char* benchmark_parallel_name(BenchmarkParallel p);  // "trials", "starts"
BenchmarkParallel benchmark_parallel_from_string(const std::string& name);

struct BenchmarkOptions {
  std::vector<std::string> mesh_paths;  // one object per mesh (its file stem names it)
  double mesh_scale = 1.0;
  std::string models_dir;  // classifier.h5, gmm.h5, mdn.h5 (needed for the planners named)
  std::string hand_yaml = "configs/hands/allegro.yaml";
  int poses_per_object = 2;  // scenes per object
  std::vector<GraspType> types = {GraspType::kSide, GraspType::kOverhead};
  std::vector<BenchmarkPlanner> planners = {BenchmarkPlanner::kHeuristic, BenchmarkPlanner::kUniform,
                                            BenchmarkPlanner::kGmm, BenchmarkPlanner::kMdn};
  std::uint64_t seed = 7;
  SceneSamplerOptions scene;  // as datagen grasps (stable resting poses)
  SensorNoiseOptions noise;
  RenderOptions render;
  PerceptionOptions perception;
  HeuristicPlannerOptions heuristic;  // usually load_heuristic_planner_options(hand_yaml)
  UniformPriorOptions uniform;
  SimulatorOptions simulator;
  // Which judge grades the plans: the quasi-static simulator always runs (cheap); kMujoco and
  // kBoth also judge every simulated plan θ with the MuJoCo physics judge (data/sim/physics_judge.h,
  // ~10-100 ms a plan; the start θ0 is not), at the same true pose and palm pose.
  JudgeChoice judge = JudgeChoice::kQuasiStatic;
  PhysicsOptions physics;              // used unless judge is kQuasiStatic
  DecompositionOptions decomposition;  // the objects' collision geometry for MuJoCo
  std::string physics_cache;           // folder caching the decompositions ("" = none)
  PlannerOptions planner;              // its type, seed and threads are set per trial
  BenchmarkParallel parallel = BenchmarkParallel::kTrials;
  int threads = 0;               // 0: OpenMP's default
  std::FILE* progress = stderr;  // nullptr: no progress bar
  // A montage PNG of every plan of one planner and grasp type over its scene's depth image, each
  // framed by the simulator's verdict, or by the MuJoCo judge's when it ran, and labelled with
  // both (plan/plan_picture.h); "" = none. The planner and the type
  // must be among those run.
  std::string montage_path;
  BenchmarkPlanner montage_planner = BenchmarkPlanner::kMdn;
  GraspType montage_type = GraspType::kSide;

  bool IsValid(std::string* why) const;
  void validate() const;  // throws "benchmark: ..."
};

}  // namespace voxgrasp
