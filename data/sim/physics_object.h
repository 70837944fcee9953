// The object as the physics judge sees it (physics_judge.h PhysicsObject): convex parts for
// MuJoCo's collisions and the mass properties of the solid, from a triangle mesh.
#pragma once

#include <string>

#include "data/geometry/mesh.h"
#include "data/sim/physics_judge.h"

namespace voxgrasp {

// Convex parts: the mesh's hull. Mass properties: the enclosed solid. Throws naming the mesh
// when it has no volume.
PhysicsObject make_physics_object(const TriangleMesh& mesh);

}  // namespace voxgrasp
