// The narrowest resting width of an object; see hand_fit.h.
#include "data/datagen/hand_fit.h"

#include <Eigen/Core>

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "data/geometry/convex_hull.h"

namespace voxgrasp {

namespace {

// The least width of a convex outline: over its edges' normals, the outline's extent along the
// normal (both sides of the edge's line, so a sliver edge of rounding cannot undercut it).
double width(const std::vector<Eigen::Vector2d>& h) {
  if (h.size() < 3) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d e = h[(i + 1) % h.size()] - h[i];
    const double len = e.norm();
    if (len <= 0) continue;
    const Eigen::Vector2d n(-e.y() / len, e.x() / len);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& q : h) {
      lo = std::min(lo, n.dot(q));
      hi = std::max(hi, n.dot(q));
    }
    best = std::min(best, hi - lo);
  }
  return best;
}

}  // namespace

double narrowest_resting_width(const TriangleMesh& mesh, const std::vector<RestingPose>& poses) {
  VG_CHECK(!poses.empty(), "narrowest resting width: mesh '" << mesh.name << "' has no resting poses");
  TriangleMesh hull = convex_hull(mesh.vertices);
  const std::vector<Eigen::Vector3d>& points = hull.vertices.empty() ? mesh.vertices : hull.vertices;
  double best = std::numeric_limits<double>::infinity();
  for (const RestingPose& pose : poses) {
    std::vector<Eigen::Vector2d> shadow;
    shadow.reserve(points.size());
    for (const auto& v : points) shadow.push_back((pose.table_from_object.linear() * v).head<2>());
    best = std::min(best, width(convex_hull_2d(shadow)));
  }
  return best;
}

}  // namespace voxgrasp
