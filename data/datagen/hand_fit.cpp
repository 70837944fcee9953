// The narrowest resting width of an object; see hand_fit.h.
#include "data/datagen/hand_fit.h"

#include <Eigen/Core>

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "data/geometry/convex_hull.h"

namespace voxgrasp {

namespace {

// Andrew's monotone chain: the convex outline of `p`, counter-clockwise.
std::vector<Eigen::Vector2d> outline(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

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
    best = std::min(best, width(outline(shadow)));
  }
  return best;
}

}  // namespace voxgrasp
