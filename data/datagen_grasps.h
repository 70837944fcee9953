// The grasp-data job (`voxgrasp datagen grasps`): for every mesh and view, a random scene (object
// in a stable resting pose on the table), a noisy depth render, perception (object frame, size,
// partial 32³ grid), then `grasps_per_view` heuristic preshapes in the *perceived* object frame,
// each labelled by the grasp simulator on the true mesh; one grasps.h5 row per grasp
// (data/grasp_dataset.h: voxels, size, config, label, type, quality, object, scene).
//
// Item g (view g % views of object g / views) draws all its randomness from Rng::stream(seed, g):
// the output depends on the seed only, not on the thread count. Items run in parallel batches
// (OpenMP) and are written in item order. A view whose perception fails is skipped and counted.
// The file is written afresh (GraspSetWriter has no append-to-existing mode yet: no resume).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "data/grasp_simulator.h"
#include "data/heuristic_planner.h"
#include "data/perception.h"
#include "data/renderer.h"
#include "data/scene.h"
#include "data/sensor_noise.h"

namespace voxgrasp {

struct GraspJobOptions {
  std::string out_path;                 // grasps.h5 (its folder must exist)
  std::vector<std::string> mesh_paths;  // one object per mesh, object index = position
  double mesh_scale = 1.0;
  std::string hand_yaml = "configs/hands/allegro.yaml";
  int views_per_object = 5;
  int grasps_per_view = 20;
  double overhead_fraction = -1.0;      // < 0: the planner's overhead_probability
  std::uint64_t seed = 1;
  SceneSamplerOptions scene;
  SensorNoiseOptions noise;
  RenderOptions render;
  PerceptionOptions perception;
  HeuristicPlannerOptions planner;      // usually load_heuristic_planner_options(hand_yaml)
  SimulatorOptions simulator;
  int threads = 0;                      // OpenMP threads; 0: the OpenMP default
  std::FILE* progress = stderr;         // nullptr: none

  bool IsValid(std::string* why) const;
  void validate() const;  // throws "datagen grasps: ..."
};

struct GraspJobSummary {
  std::int64_t views = 0;          // objects × views
  std::int64_t skipped_views = 0;  // perception failed
  std::int64_t rows = 0;           // grasps written
  std::int64_t held = 0;           // of which label 1
  std::int64_t outcomes[4] = {0, 0, 0, 0};  // by GraspOutcome
  double seconds = 0.0;
  std::string first_skip_reason;
  std::string str() const;
};

GraspJobSummary run_grasp_job(const GraspJobOptions& options);

}  // namespace voxgrasp
