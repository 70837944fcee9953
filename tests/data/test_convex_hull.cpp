// Quickhull: exact boxes, random clouds (closed, outward, containing every point), coplanar and
// tiny inputs, and the vertex-limited inner hull.
#include <gtest/gtest.h>

#include <random>

#include "data/geometry/convex_hull.h"
#include "data/geometry/mesh.h"
#include "data/geometry/primitives.h"

namespace voxgrasp {
namespace {

// Largest distance of a point above any face plane of the hull (<= 0 inside).
double max_outside(const TriangleMesh& hull, const Eigen::Vector3d& p) {
  double worst = -1e300;
  for (int t = 0; t < hull.num_triangles(); ++t)
    worst = std::max(worst, triangle_normal(hull, t).dot(p - hull.vertices[hull.triangles[t][0]]));
  return worst;
}

TEST(ConvexHull, BoxWithCoplanarAndInteriorPointsHasItsEightCorners) {
  // make_box puts a grid of coplanar points on every face; add interior points and duplicates.
  std::vector<Eigen::Vector3d> points = make_box(Eigen::Vector3d(0.1, 0.2, 0.05), 6).vertices;
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (int i = 0; i < 500; ++i) points.emplace_back(u(gen), u(gen), u(gen) * 0.5);
  points.push_back(points[0]);
  const TriangleMesh hull = convex_hull(points);
  EXPECT_EQ(hull.num_vertices(), 8);
  EXPECT_EQ(hull.num_triangles(), 12);
  EXPECT_NEAR(mesh_volume(hull), 0.1 * 0.2 * 0.05, 1e-15);
  EXPECT_TRUE(inspect_mesh(hull).watertight);
}

TEST(ConvexHull, RandomCloudsAreClosedOutwardAndContainEveryPoint) {
  std::mt19937 gen(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int n : {5, 50, 5000}) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d p(g(gen), g(gen), g(gen));
      if (i % 2) p = 0.05 * p.normalized();  // half on a sphere: many hull vertices
      points.push_back(Eigen::Vector3d(0.3, -0.2, 1.0) + 0.01 * p);
    }
    const TriangleMesh hull = convex_hull(points);
    const MeshReport r = inspect_mesh(hull);
    EXPECT_TRUE(r.watertight) << n << ": " << r.str();
    EXPECT_GT(r.volume, 0) << n;
    EXPECT_EQ(r.triangles, 2 * hull.num_vertices() - 4) << "a closed triangulated sphere, n = " << n;
    double worst = -1;
    for (const auto& p : points) worst = std::max(worst, max_outside(hull, p));
    EXPECT_LT(worst, 1e-9) << n;
    EXPECT_EQ(hull.vertices, convex_hull(points).vertices) << "deterministic";
  }
}

TEST(ConvexHull, DegenerateInputGivesAnEmptyMesh) {
  EXPECT_TRUE(convex_hull({}).vertices.empty());
  EXPECT_TRUE(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).triangles.empty());
  std::vector<Eigen::Vector3d> flat, line;
  for (int i = 0; i < 100; ++i) {
    flat.emplace_back(0.01 * (i % 10), 0.01 * (i / 10), 0.2);
    line.emplace_back(0.001 * i, 0.002 * i, -0.001 * i);
  }
  EXPECT_TRUE(convex_hull(flat).triangles.empty());
  EXPECT_TRUE(convex_hull(line).triangles.empty());
  EXPECT_TRUE(convex_hull(std::vector<Eigen::Vector3d>(10, Eigen::Vector3d(1, 2, 3))).triangles.empty());
}

TEST(ConvexHull, VertexLimitKeepsSpreadExtremePoints) {
  const TriangleMesh sphere = make_sphere(0.05, 64, 32);  // 1986 vertices
  const TriangleMesh full = convex_hull(sphere.vertices);
  const TriangleMesh limited = convex_hull(sphere.vertices, 64);
  EXPECT_GT(full.num_vertices(), 1000);
  EXPECT_LE(limited.num_vertices(), 64);
  EXPECT_GE(limited.num_vertices(), 32);
  EXPECT_TRUE(inspect_mesh(limited).watertight);
  EXPECT_GT(mesh_volume(limited), 0.85 * mesh_volume(full)) << "spread points keep most of the volume";
  const Eigen::Vector3d ext = limited.bounds().sizes();
  EXPECT_GT(ext.minCoeff(), 0.095) << "the axis extremes come first";
}

}  // namespace
}  // namespace voxgrasp
