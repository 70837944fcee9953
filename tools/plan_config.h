// Config → the planner's Options (plan/planner.h), shared by `voxgrasp plan` and
// `voxgrasp benchmark`. Keys under `prefix` (default "plan"):
//   prior_weight (λ), starts, max_replacements, position_margin (m), palm_above_table,
//   collision_tolerance (m), collision_barrier, start_draws, collision_geometry (box | voxels),
//   table_clearance (m),
//   max_iterations (L-BFGS-B).
#pragma once

#include <string>

#include "plan/planner.h"
#include "tools/config.h"

namespace voxgrasp::tools {

// `defaults` gives the fallback for every key that is absent.
PlannerOptions read_planner_options(Config& config, const std::string& prefix = "plan",
                                    const PlannerOptions& defaults = {});

}  // namespace voxgrasp::tools
