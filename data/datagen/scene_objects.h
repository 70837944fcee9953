// The objects of a data-generation or benchmark job, prepared once and then shared read-only by
// the worker threads: the mesh, its depth renderer, its scene sampler (resting poses) and, when
// asked for, the simulator's view of it (collision mesh, mass properties).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/sim/grasp_simulator.h"

namespace voxgrasp {

struct SceneObject {
  TriangleMesh mesh;
  std::unique_ptr<DepthRenderer> renderer;
  std::unique_ptr<SceneSampler> sampler;
  SimObject sim;  // empty unless loaded with_sim
};

// One SceneObject per path (index = object index), loaded in parallel on `threads` threads;
// objects before `first` and from `end` on (end < 0: none) are left empty (a resumed job or a
// shard does not need them). Mesh i is scaled by scales[i] (one scale for all when scales has one
// entry). Throws "<who>: <the first error>" when a mesh cannot be loaded or prepared.
std::vector<SceneObject> load_scene_objects(const std::vector<std::string>& mesh_paths,
                                            const std::vector<double>& scales, const RenderOptions& render,
                                            const SceneSamplerOptions& scene, bool with_sim, std::int64_t first,
                                            int threads, const std::string& who, std::int64_t end = -1);

}  // namespace voxgrasp
