// Meshes and grasps for tests: a watertight mug (a cup with a wall, a bottom and a handle) and
// the helpers that build it; the overhead pinch of a box both judges are tested on. Metres,
// outward normals.
#pragma once

#include <Eigen/Core>
#include <vector>

#include <Eigen/Geometry>

#include "data/geometry/mesh.h"
#include "data/hand/hand_model.h"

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

// An overhead pinch across the 5 cm width of a 5 × 8 × 16 cm box standing on the table (world
// z = 0): palm normal down above the box's top face, fingers along +x, the thumb (opposition
// 1.3 rad) reaching down the -x side, the fingers curling down the +x side.
struct BoxPinch {
  TriangleMesh box;
  Eigen::Isometry3d world_from_mesh;
  Eigen::Isometry3d world_from_palm;
  Eigen::VectorXd joints;  // [J] the preshape
};
BoxPinch make_box_pinch(const HandModel& hand);

}  // namespace voxgrasp::test
