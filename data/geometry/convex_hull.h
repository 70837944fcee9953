// Convex hulls of point sets (3-D quickhull), for hull volumes and convex collision parts.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "data/geometry/mesh.h"

namespace voxgrasp {

// Convex hull of `points` (metres, any frame) as a closed triangle mesh with outward normals whose
// vertices are input points (in the order they joined the hull), in the points' frame. Quickhull,
// the point furthest outside any face first (ties by index), so the result is deterministic.
// Points within `tolerance` metres of a face count as on it (tolerance < 0: 1e-9 × the bounding
// box diagonal), so coplanar and repeated points add no slivers.
// `max_vertices` > 0 stops once the hull has that many vertices (at least 4): an inner hull of
// well-spread extreme points, the furthest ones first, that may leave some input points outside.
// Returns an empty mesh (no vertices, no triangles) when the points span no volume: fewer than 4,
// or all within tolerance of one line or plane. Never throws for finite input.
TriangleMesh convex_hull(const std::vector<Eigen::Vector3d>& points, int max_vertices = 0, double tolerance = -1.0);

// Convex hull of 2-D points (Andrew's monotone chain): its corners counter-clockwise, no collinear
// points; fewer than 3 points come back as given (sorted).
std::vector<Eigen::Vector2d> convex_hull_2d(std::vector<Eigen::Vector2d> points);

}  // namespace voxgrasp
