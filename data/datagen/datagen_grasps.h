// The grasp-data job (`voxgrasp datagen grasps`): for every mesh and view, a random scene (object
// in a stable resting pose on the table), a noisy depth render, perception (object frame, size,
// partial 32³ grid), then `grasps_per_view` heuristic preshapes in the *perceived* object frame,
// each labelled on the true mesh by the quasi-static grasp simulator or, with judge kMujoco, by
// the MuJoCo physics judge (label = physics held; the `outcome` column, GraspOutcome codes of the
// quasi-static simulator, is then not written); one grasps.h5 row per grasp
// (data/io/grasp_dataset.h: voxels, size, config, label, type, quality, object, outcome, scene, and
// attributes naming the hand, the simulator settings, the job's config, seed and code version).
//
// Item g (a view of object m = ViewLayout::object_of(g), data/datagen/view_layout.h; g / views when
// every object has as many) draws all its randomness from Rng::stream(seed, g):
// the output depends on the seed only, not on the thread count, the batch size or interruptions.
// Items run in parallel batches (OpenMP) and are written in item order by one thread, one flushed
// append of grasps_per_view rows per view. A view whose perception fails is skipped and counted.
// With resume, an existing file is continued after its last written view (a partial last view is
// dropped and made again): interrupted + resumed = uninterrupted, row for row. With a proposer,
// some of a view's grasps come from it instead of the heuristic (GraspJobOptions::proposer). The closing
// summary counts the whole file (read back), by grasp type and outcome. With a shard
// (data/datagen/shards.h) the job makes only the shard's views, into out_path (the caller names it
// shard_path(out, shard)), records the shard in the file and marks it complete at the end.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "data/datagen/grasp_proposer.h"
#include "data/datagen/grasp_set_summary.h"
#include "data/datagen/shards.h"
#include "data/hand/heuristic_planner.h"
#include "data/perception/perception.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/render/sensor_noise.h"
#include "data/sim/convex_decomposition.h"
#include "data/sim/grasp_simulator.h"
#include "data/sim/judge_choice.h"
#include "data/sim/physics_judge.h"

namespace voxgrasp {

struct GraspJobOptions {
  std::string out_path;                 // grasps.h5 (its folder must exist)
  std::vector<std::string> mesh_paths;  // one object per mesh, object index = position
  double mesh_scale = 1.0;
  std::vector<double> mesh_scales;        // [M] per-object scales (objects.sources); empty: mesh_scale for all
  std::vector<std::string> mesh_sources;  // [M] source names (objects.sources); empty: the folders\' names
  std::string hand_yaml = "configs/hands/allegro.yaml";
  int views_per_object = 5;
  std::vector<std::int64_t>
      object_views;  // [M] views of each object (objects.sources); empty: views_per_object for all
  int grasps_per_view = 20;
  double overhead_fraction = -1.0;  // < 0: the planner's overhead_probability
  std::uint64_t seed = 1;
  SceneSamplerOptions scene;
  SensorNoiseOptions noise;
  RenderOptions render;
  PerceptionOptions perception;
  HeuristicPlannerOptions planner;                // usually load_heuristic_planner_options(hand_yaml)
  SimulatorOptions simulator;                     // also recorded, as YAML, in the `simulator` attribute
  JudgeChoice judge = JudgeChoice::kQuasiStatic;  // kQuasiStatic or kMujoco (kBoth: `voxgrasp agreement`)
  PhysicsOptions physics;                         // judge kMujoco
  DecompositionOptions decomposition;             // judge kMujoco: the objects' collision geometry
  std::string physics_cache;                      // judge kMujoco: decomposition cache folder ("" = none)
  std::string physics_yaml;                       // judge kMujoco: recorded with the simulator settings
  bool resume = true;                             // continue an existing out_path; false: start it afresh
  std::int64_t max_items = -1;                    // stop after writing this many new views; -1: run to the end
  int batch_size = 0;                             // views per parallel batch; 0: 4 per thread
  int threads = 0;                                // OpenMP threads; 0: the OpenMP default
  Shard shard;                                    // the views of one shard; count 0: all of them
  // Proposals (data/datagen/grasp_proposer.h): on the views of the objects that proposal_objects
  // marks (empty: every object), the first proposals_per_view of the view's grasps_per_view grasps
  // come from `proposer` (fewer when it finds fewer; the heuristic fills the rest); its seed is the
  // view's next draw. The config attribute records the proposals' settings (`proposals`).
  std::shared_ptr<const GraspProposer> proposer;  // null: heuristic grasps only
  std::vector<std::uint8_t> proposal_objects;     // [M] or empty
  int proposals_per_view = 0;
  // The proposals' settings as YAML (tools: models folder, its files' SHA-256, prior, per_view,
  // objects), recorded in the file's `proposals` attribute; a resume with other settings is refused.
  std::string proposals_yaml;
  std::string config_yaml;       // recorded in the file's `config` attribute
  std::FILE* progress = stderr;  // nullptr: none

  bool IsValid(std::string* why) const;
  void validate() const;  // throws "datagen grasps: ..."
};

struct GraspJobSummary {
  // This run.
  std::int64_t total_items = 0;  // views of the job: the sum of the objects' views
  std::int64_t first_item = 0;   // the shard's views [first_item, end_item) (all views when not sharded)
  std::int64_t end_item = 0;
  Shard shard;
  std::int64_t start_item = 0;     // first view of this run (> first_item when resumed)
  std::int64_t attempted = 0;      // views processed in this run
  std::int64_t written = 0;        // views written in this run (grasps_per_view rows each)
  std::int64_t skipped = 0;        // views of this run whose perception failed
  std::int64_t written_rows = 0;   // grasps written in this run
  std::int64_t proposed_rows = 0;  // of them, grasps from the proposer
  std::int64_t proposed_held = 0;  // of those, labelled held
  bool complete = false;           // every view has been processed
  double seconds = 0.0;
  int threads_used = 0;           // OpenMP threads that computed views (max over batches)
  std::string first_skip_reason;  // the error of the first skipped view of this run
  // This run's objects wider than the hand in every resting pose (data/datagen/hand_fit.h): their
  // views are skipped (counted in `skipped`) and their paths added to the file's wide_objects.
  std::vector<std::string> wide_objects;
  double hand_span = 0.0;  // metres, HeuristicPlanner::span()
  // The whole file at the end (read back from it, so a resumed file counts its earlier rows too).
  std::string out_path;
  GraspSetSummary file;  // rows by type × outcome, views with rows (file.scenes)
  std::int64_t rows() const { return file.rows(); }
  // Views processed so far but not in the file (perception failed), over all runs.
  std::int64_t file_skipped() const { return start_item + attempted - first_item - file.scenes; }

  // The closing lines: "datagen grasps: R grasps from V views (S skipped) in T -> F" for the whole
  // file (the time moves to a "this run: ..." line when the run was resumed or is incomplete), a
  // line "skipped K objects wider than the hand (span S m): NAMES" when there were any, a line
  // "proposals: P of this run's grasps planned, H held (x%)" with a proposer, then the table by
  // type and outcome (GraspSetSummary::table).
  std::string str() const;
};

GraspJobSummary run_grasp_job(const GraspJobOptions& options);

}  // namespace voxgrasp
