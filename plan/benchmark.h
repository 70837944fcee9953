// The simulated planning benchmark (the paper's Figures 4 and 5 in simulation): objects
// never used in training, several scenes (poses) each, both grasp types, four planners:
//   heuristic  the data-collection heuristic planner alone (data/hand/heuristic_planner.h), one sample
//              per trial, in the perceived object frame;
//   uniform, gmm, mdn
//              plan_grasp() (plan/planner.h) with that prior, the models of a models folder loaded
//              as `voxgrasp plan` loads them (plan/plan_from_depth.h load_plan_models).
// Every scene goes through the view pipeline of `datagen grasps` (data/datagen/view_pipeline.h make_view):
// SceneSampler (stable resting pose) → noisy depth render → perception → partial 32³ grid in the
// perceived object frame, so the planners see what training saw. Every plan is simulated on the
// TRUE mesh at its true pose (GraspSimulator, palm in world = perceived world_from_object · plan),
// exactly as datagen labels grasps; with options.judge mujoco or both also by the MuJoCo physics
// judge (data/sim/physics_judge.h; one PhysicsScene per object) at the same poses.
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
//
// The options are in plan/benchmark_options.h, the records and their statistics in
// plan/benchmark_stats.h, the report (tables, JSON, CSV) in plan/benchmark_report.cpp.
#pragma once

#include "plan/benchmark_options.h"
#include "plan/benchmark_stats.h"

namespace voxgrasp {

// Loads the hand and the models, runs every trial. Throws voxgrasp::Error for invalid options, a
// missing model file ("models: DIR/gmm.h5 is missing (needed for --prior gmm)") or a mesh that
// does not load.
BenchmarkResult run_benchmark(const BenchmarkOptions& options);

}  // namespace voxgrasp
