// The reconstruction-data job (`voxgrasp datagen reconstruction`): for every mesh and view, a random
// scene (object in a random orientation on the table), a noisy depth render, perception, the
// partial grid of the perceived points and the full grid of the true mesh voxelized (solid) in the
// *estimated* object frame and size, appended to reconstruction.h5 (data/io/reconstruction_dataset.h).
//
// Item g (0 <= g < the sum of the objects' views) is a view of object ViewLayout::object_of(g)
// (data/datagen/view_layout.h; view g % views of object g / views when all have as many) and draws all
// its randomness from Rng::stream(seed, g), so the output depends on the seed only, not on the
// thread count or on interruptions. Items are computed in parallel batches (OpenMP) and written in
// item order by one thread, one flushed row each. A view where perception fails (object occluded
// or cut off, nothing above the table, ...) is skipped and counted. With resume, an existing file
// is continued after its last written item: interrupted + resumed = uninterrupted, row for row.
// With a shard (data/datagen/shards.h) the job makes only the shard's items, into out_path (the
// caller names it shard_path(out, shard)), records the shard in the file and marks it complete at
// the end.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "data/datagen/shards.h"
#include "data/perception/perception.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/render/sensor_noise.h"

namespace voxgrasp {

struct ReconstructionJobOptions {
  std::string out_path;                   // reconstruction.h5 (its folder must exist)
  std::vector<std::string> mesh_paths;    // one object per mesh, object index = position
  double mesh_scale = 1.0;                // applied to every mesh on load (e.g. 0.001 for mm files)
  std::vector<double> mesh_scales;        // [M] per-object scales (objects.sources); empty: mesh_scale for all
  std::vector<std::string> mesh_sources;  // [M] source names (objects.sources); empty: the folders\' names
  int views_per_object = 10;
  std::vector<std::int64_t>
      object_views;  // [M] views of each object (objects.sources); empty: views_per_object for all
  std::uint64_t seed = 1;
  SceneSamplerOptions scene = [] {
    SceneSamplerOptions s;
    s.random_orientation = true;  // reconstruction data: random orientations
    return s;
  }();
  SensorNoiseOptions noise;
  RenderOptions render;
  PerceptionOptions perception;
  bool resume = true;            // continue an existing out_path; false: start it afresh
  std::int64_t max_items = -1;   // stop after writing this many new rows; -1: run to the end
  int batch_size = 0;            // items per parallel batch; 0: 8 per thread
  int threads = 0;               // OpenMP threads; 0: the OpenMP default
  Shard shard;                   // the items of one shard; count 0: all of them
  std::string config_yaml;       // recorded in the file's `config` attribute
  std::FILE* progress = stderr;  // progress bar / lines; nullptr: none

  bool IsValid(std::string* why) const;
  void validate() const;  // throws voxgrasp::Error "datagen reconstruction: ..."
};

struct ReconstructionJobSummary {
  std::int64_t total_items = 0;  // the sum of the objects' views
  std::int64_t first_item = 0;   // the shard's items [first_item, end_item) (all when not sharded)
  std::int64_t end_item = 0;
  Shard shard;
  std::int64_t start_item = 0;  // first item of this run (> first_item when resumed)
  std::int64_t attempted = 0;   // items processed in this run
  std::int64_t written = 0;     // rows written in this run
  std::int64_t skipped = 0;     // items whose perception failed
  std::int64_t rows = 0;        // rows in the file at the end
  bool complete = false;        // every item has been processed
  double seconds = 0.0;
  int threads_used = 0;           // OpenMP threads that computed items (max over batches)
  std::string first_skip_reason;  // the error of the first skipped item, for the log
  std::string str() const;        // one closing line: items written, skipped, time, rate
};

ReconstructionJobSummary run_reconstruction_job(const ReconstructionJobOptions& options);

// The mesh files (obj, ply, stl, off, dae, glb, gltf, fbx; any case) directly in `folder`, sorted by
// name. Throws when the folder is missing or holds none.
std::vector<std::string> list_mesh_files(const std::string& folder);

}  // namespace voxgrasp
