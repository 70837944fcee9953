// The objects of a data-generation or benchmark job, prepared once and then shared read-only by
// the worker threads: the mesh, its depth renderer, its scene sampler (resting poses) and, when
// asked for, the simulator's view of it (collision mesh, mass properties).
//
// Meshes as real users have them (docs/hand_and_simulator.md "Objects from mesh files"): every
// sub-mesh of a file is merged into the one object (load_mesh); holes of scans are closed before
// anything else sees the mesh (close_holes: a fan per boundary loop; non-manifold edges are kept,
// the solid voxelization's vote of three axes and the convex-hull resting poses tolerate them);
// a mesh more than kMaxObjectExtent across after its scale is refused as a likely millimetre file.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/geometry/mesh_repair.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/sim/grasp_simulator.h"

namespace voxgrasp {

// The largest extent (metres, after the source's scale) an object may have: more suggests a file
// in millimetres read as metres (a 5 cm mug would be 50 m).
constexpr double kMaxObjectExtent = 2.0;

// Throws "mesh 'F' is E m across at scale S: more than 2 m suggests a file in millimetres; give its
// objects.sources entry 'units: mm' (or 'scale: 0.001')" when the mesh's largest extent is too big.
void check_metre_extent(const TriangleMesh& mesh, double scale);

struct SceneObject {
  TriangleMesh mesh;  // as loaded and scaled, holes closed
  HoleRepair repair;  // what close_holes did to it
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
