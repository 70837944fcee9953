// Random proximity queries of the hand's collision shapes against a mesh, drawn like the
// simulator's and the planner's: a shape of the hand (box or sphere, the URDF's sizes) at a
// uniformly random orientation, its centre placed along the normal of a random surface point
// (area-weighted) so that the shape's extent along the normal ends `gap` from that point. For the
// comparison of the own queries with FCL's (tests/data/test_fcl_collision.cpp) and their benchmark.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/hand/hand_model.h"

namespace voxgrasp {

struct ShapeQuery {
  HandShape shape;
  Eigen::Isometry3d mesh_from_shape = Eigen::Isometry3d::Identity();  // metres
  double gap = 0.0;  // m, the drawn offset from the surface point (< 0: pushed into the surface)
};

// The gap is drawn from three equally likely ranges, metres: penetrating [-penetrating, 0),
// touching-close [0, close) (the simulator's contact distance is 2 mm) and separate
// [close, separate). The mesh surface is curved and scans are noisy, so the true distance of a
// query is near its gap, not equal to it.
struct ShapeQueryOptions {
  double penetrating = 0.005;
  double close = 0.002;
  double separate = 0.02;
};

// `count` queries near `mesh`'s surface, each shape drawn uniformly from `shapes`; query i uses
// Rng::stream(seed, i). Throws for an empty mesh or shape list.
std::vector<ShapeQuery> sample_shape_queries(const TriangleMesh& mesh, const std::vector<HandShape>& shapes, int count,
                                             std::uint64_t seed,
                                             const ShapeQueryOptions& options = ShapeQueryOptions());

}  // namespace voxgrasp
