// The object as the physics judge sees it (physics_judge.h PhysicsObject), from a triangle mesh:
// convex parts for MuJoCo's collisions (convex_decomposition.h: the hull of a convex mesh, HACD
// parts of a concave one, the hull of an open one) and the mass properties of the solid.
#pragma once

#include <string>

#include "data/geometry/mesh.h"
#include "data/sim/convex_decomposition.h"
#include "data/sim/physics_judge.h"

namespace voxgrasp {

// Mass properties: those of the enclosed solid (mesh_volume, mesh_center_of_mass, mesh_inertia),
// or of the convex hull when the mesh is open (the decomposition's hull fallback; its warning is
// kept in PhysicsObject::warning). With a cache_dir, the decomposition is cached there under the
// SHA-256 of the mesh's vertices and triangles. Throws naming the mesh when it has no volume.
PhysicsObject make_physics_object(const TriangleMesh& mesh, const DecompositionOptions& options = {},
                                  const std::string& cache_dir = "");

}  // namespace voxgrasp
