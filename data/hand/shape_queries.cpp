// Hand-shape queries near a mesh's surface.
#include "data/hand/shape_queries.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/random.h"

namespace voxgrasp {

std::vector<ShapeQuery> sample_shape_queries(const TriangleMesh& mesh, const std::vector<HandShape>& shapes, int count,
                                             std::uint64_t seed, const ShapeQueryOptions& options) {
  VG_CHECK(!shapes.empty(), "sample_shape_queries: no shapes");
  VG_CHECK(count >= 0, "sample_shape_queries: count is " << count << ", expected >= 0");
  // Cumulative triangle areas, for area-weighted surface points.
  std::vector<double> cumulative;
  std::vector<int> triangle;
  double total = 0.0;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const double area =
        0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm();
    if (!(area > 0.0)) continue;
    total += area;
    cumulative.push_back(total);
    triangle.push_back(t);
  }
  VG_CHECK(total > 0.0, "sample_shape_queries: mesh '" << mesh.name << "' has no surface");

  std::vector<ShapeQuery> queries(count);
  for (int i = 0; i < count; ++i) {
    Rng rng = Rng::stream(seed, static_cast<std::uint64_t>(i));
    ShapeQuery& q = queries[i];
    q.shape = shapes[rng.integer(0, static_cast<std::int64_t>(shapes.size()) - 1)];
    // Surface point and its normal (the file's winding; scans may point either way).
    const size_t pick =
        std::min(cumulative.size() - 1,
                 static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), rng.uniform(0.0, total)) -
                                     cumulative.begin()));
    const Eigen::Vector3i& f = mesh.triangles[triangle[pick]];
    const Eigen::Vector3d a = mesh.vertices[f[0]], b = mesh.vertices[f[1]], c = mesh.vertices[f[2]];
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Eigen::Vector3d point = a + u * (b - a) + v * (c - a);
    const Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
    // Uniform rotation: a normalised Gaussian quaternion.
    Eigen::Quaterniond rot(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    rot.normalize();
    const Eigen::Matrix3d R = rot.toRotationMatrix();
    const int range = static_cast<int>(rng.integer(0, 2));
    q.gap = range == 0   ? rng.uniform(-options.penetrating, 0.0)
            : range == 1 ? rng.uniform(0.0, options.close)
                         : rng.uniform(options.close, options.separate);
    // Extent of the shape from its centre along the normal.
    const double reach = q.shape.kind == HandShape::Kind::kSphere
                             ? q.shape.radius
                             : (R.transpose() * normal).cwiseAbs().dot(q.shape.half_extents);
    q.mesh_from_shape.linear() = R;
    q.mesh_from_shape.translation() = point + normal * (reach + q.gap);
  }
  return queries;
}

}  // namespace voxgrasp
