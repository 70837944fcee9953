// Fills SimulatorOptions (and PhysicsOptions) from a Config (configs/sim/simulator.yaml keys, optionally under a
// prefix), with the struct's in-class defaults as fallbacks. Shared by `simulate` and the grasp
// data job so that a key means the same thing everywhere.
#pragma once

#include <string>

#include "data/sim/convex_decomposition.h"
#include "data/sim/grasp_simulator.h"
#include "data/sim/physics_judge.h"
#include "tools/config.h"

namespace voxgrasp::tools {

// prefix "" reads top-level keys (friction, disturbance.lateral, ...); "sim" reads sim.friction...
SimulatorOptions read_simulator_options(Config& config, const std::string& prefix = "",
                                        const SimulatorOptions& defaults = {});

// PhysicsOptions from configs/sim/physics.yaml keys (world.*, contact.*, object.*, hand.*,
// protocol.*), optionally under a prefix.
PhysicsOptions read_physics_options(Config& config, const std::string& prefix = "",
                                    const PhysicsOptions& defaults = {});
// The physics YAML's object.decomposition section (convex_ratio, max_parts, concavity,
// max_vertices_per_part, max_triangles).
DecompositionOptions read_decomposition_options(Config& config, const std::string& prefix = "object.decomposition");

}  // namespace voxgrasp::tools
