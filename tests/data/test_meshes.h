// Meshes for tests: a watertight mug (a cup with a wall, a bottom and a handle) and the helpers
// that build it. Metres, outward normals.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "data/geometry/mesh.h"

namespace voxgrasp::test {

constexpr double kPi = 3.14159265358979323846;
// Cup and handle sizes, metres.
constexpr double kCupRadius = 0.04, kCupHeight = 0.09, kWall = 0.004, kBottom = 0.006;

// Flips every triangle when the mesh's signed volume is negative.
void make_outward(TriangleMesh& m);
// Appends `from`'s vertices and triangles to `to`.
void append(TriangleMesh& to, const TriangleMesh& from);
// The surface of revolution about z of a closed (r, z) profile, `segments` around.
TriangleMesh revolve(const std::vector<Eigen::Vector2d>& profile, int segments);
// The mug: the cup (radius kCupRadius, height kCupHeight, wall kWall, bottom kBottom) standing on
// z = 0, its handle on the +x side. Watertight.
TriangleMesh make_test_mug(int segments = 32);

}  // namespace voxgrasp::test
