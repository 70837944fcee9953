// Config → the planner's Options (plan/planner.h), shared by `voxgrasp plan` and
// `voxgrasp benchmark`. Keys under `prefix` (default "plan"):
//   prior_weight (λ), starts, max_replacements, position_margin (m), palm_above_table,
//   collision_tolerance (m), collision_barrier, start_draws, start_lift (m), collision_geometry (box | voxels),
//   table_clearance (m),
//   max_iterations (L-BFGS-B).
#pragma once

#include <string>

#include "data/perception/scene_perception.h"
#include "plan/planner.h"
#include "tools/config.h"

namespace voxgrasp::tools {

// `defaults` gives the fallback for every key that is absent.
PlannerOptions read_planner_options(Config& config, const std::string& prefix = "plan",
                                    const PlannerOptions& defaults = {});

// The keys read_planner_options reads (but starts and max_replacements), as YAML lines under no
// prefix: what a file records of the planner's settings (datagen grasps' proposals).
std::string planner_options_yaml(const PlannerOptions& options);

// Scene perception of `plan` (data/perception/scene_perception.h), keys under `prefix` (default
// "objects"): link_distance, link_radius, min_object_pixels; filters.{flying_pixel_ratio,
// speckle_max_pixels, speckle_step_ratio}; plane.{stride, max_planes, min_fraction, iterations,
// inlier_distance, quantisation, min_upness, max_tilt_deg, max_distance, parallel_deg};
// graspable.{max_extent, max_width, min_extent, max_distance, border_margin, max_gap}.
// `perception` (the `perception` section, as datagen reads it) fills SceneOptions::perception.
SceneOptions read_scene_perception_options(Config& config, const PerceptionOptions& perception,
                                           const std::string& prefix = "objects");

}  // namespace voxgrasp::tools
