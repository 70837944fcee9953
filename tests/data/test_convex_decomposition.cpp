// Convex decomposition: a box is its hull, a mug splits into parts that keep its cavity, open and
// flat meshes, the on-disk cache (reuse, corrupt files) and determinism.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "core/error.h"
#include "data/geometry/convex_hull.h"
#include "data/geometry/mesh.h"
#include "data/geometry/primitives.h"
#include "data/render/mesh_file.h"
#include "data/sim/convex_decomposition.h"
#include "tests/data/test_meshes.h"
#include "tests/expect_error.h"

namespace fs = std::filesystem;

namespace voxgrasp {
namespace {

using test::append;
using test::kCupHeight;
using test::kCupRadius;
using test::kPi;
using test::kWall;
using test::make_outward;

TriangleMesh make_mug(int segments = 32) { return test::make_test_mug(segments); }

// Torus about z (major radius R, tube radius r), outward, segments × rings quads.
TriangleMesh make_torus(double R, double r, int segments, int rings) {
  TriangleMesh m;
  m.name = "test_torus";
  for (int i = 0; i < segments; ++i)
    for (int j = 0; j < rings; ++j) {
      const double u = 2 * kPi * i / segments, v = 2 * kPi * j / rings;
      m.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                              r * std::sin(v));
    }
  for (int i = 0; i < segments; ++i)
    for (int j = 0; j < rings; ++j) {
      const int a = i * rings + j, b = ((i + 1) % segments) * rings + j;
      const int c = i * rings + (j + 1) % rings, d = ((i + 1) % segments) * rings + (j + 1) % rings;
      m.triangles.emplace_back(a, b, d);
      m.triangles.emplace_back(a, d, c);
    }
  make_outward(m);
  return m;
}

bool inside_part(const ConvexPart& part, const Eigen::Vector3d& p) {
  const TriangleMesh hull = convex_hull(part.vertices);
  for (int t = 0; t < hull.num_triangles(); ++t)
    if (triangle_normal(hull, t).dot(p - hull.vertices[hull.triangles[t][0]]) > 0) return false;
  return !hull.triangles.empty();
}

double part_volume(const ConvexPart& part) { return mesh_volume(convex_hull(part.vertices)); }

bool same_result(const ConvexDecomposition& a, const ConvexDecomposition& b) {
  if (a.method != b.method || a.warning != b.warning || a.parts.size() != b.parts.size()) return false;
  if (a.mesh_volume != b.mesh_volume || a.hull_volume != b.hull_volume) return false;
  for (size_t i = 0; i < a.parts.size(); ++i)
    if (a.parts[i].vertices != b.parts[i].vertices) return false;
  return true;
}

// The mug is decomposed once for all tests that only read the result.
const ConvexDecomposition& mug_decomposition(double* seconds = nullptr) {
  static double time = 0;
  static const ConvexDecomposition d = [] {
    const auto start = std::chrono::steady_clock::now();
    ConvexDecomposition r = decompose_convex(make_mug());
    time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }();
  if (seconds) *seconds = time;
  return d;
}

fs::path temp_dir(const std::string& name) {
  return fs::temp_directory_path() / ("voxgrasp_decomp_" + name + "_" + std::to_string(::getpid()));
}

TEST(ConvexDecomposition, BoxIsItsOwnHull) {
  const TriangleMesh box = make_box(Eigen::Vector3d(0.1, 0.06, 0.04), 4);
  const ConvexDecomposition d = decompose_convex(box);
  EXPECT_EQ(d.method, "hull") << d.str();
  EXPECT_TRUE(d.warning.empty());
  ASSERT_EQ(d.parts.size(), 1u);
  EXPECT_EQ(d.parts[0].vertices.size(), 8u) << "coplanar face-grid points are not hull vertices";
  EXPECT_NEAR(d.mesh_volume, 0.1 * 0.06 * 0.04, 1e-12);
  EXPECT_NEAR(d.hull_volume, d.mesh_volume, 1e-12);
  // A dense sphere is one hull too, cut to max_vertices_per_part well-spread vertices.
  const ConvexDecomposition s = decompose_convex(make_sphere(0.05, 64, 32));
  EXPECT_EQ(s.method, "hull");
  ASSERT_EQ(s.parts.size(), 1u);
  EXPECT_LE(s.parts[0].vertices.size(), 64u);
  EXPECT_GT(part_volume(s.parts[0]), 0.85 * s.hull_volume);
}

TEST(ConvexDecomposition, MugSplitsIntoPartsThatKeepItsCavity) {
  const TriangleMesh mug = make_mug();
  const MeshReport report = inspect_mesh(mug);
  ASSERT_TRUE(report.watertight) << report.str();
  ASSERT_GT(report.volume, 0) << "outward normals";
  double seconds = 0;
  const ConvexDecomposition& d = mug_decomposition(&seconds);
  std::printf("mug: %d triangles, %s in %.2f s\n", mug.num_triangles(), d.str().c_str(), seconds);
  EXPECT_EQ(d.method, "hacd") << d.str();
  EXPECT_TRUE(d.warning.empty()) << d.warning;
  EXPECT_GE(d.parts.size(), 2u);
  EXPECT_LE(d.parts.size(), 16u);
  EXPECT_LT(d.mesh_volume, 0.5 * d.hull_volume) << "a mug is far from convex";
  Eigen::AlignedBox3d bounds;
  double sum = 0;
  for (const auto& p : d.parts) {
    EXPECT_GE(p.vertices.size(), 4u);
    EXPECT_LE(p.vertices.size(), 64u);
    for (const auto& v : p.vertices) bounds.extend(v);
    sum += part_volume(p);
  }
  EXPECT_LT((bounds.min() - mug.bounds().min()).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((bounds.max() - mug.bounds().max()).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_GT(sum, 0.9 * d.mesh_volume);
  EXPECT_LT(sum, 3.0 * d.mesh_volume) << "parts overlap, but do not fill the cavity";
  // The cavity stays open: its middle, and a point 1 cm inside the wall, lie in no part.
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0, 0, 0.6 * kCupHeight), Eigen::Vector3d(-(kCupRadius - kWall - 0.01), 0, 0.7 * kCupHeight)})
    for (size_t i = 0; i < d.parts.size(); ++i) EXPECT_FALSE(inside_part(d.parts[i], p)) << "part " << i;
  // The handle's hole too.
  const Eigen::Vector3d hole(kCupRadius + 0.015, 0, kCupHeight / 2);
  for (size_t i = 0; i < d.parts.size(); ++i) EXPECT_FALSE(inside_part(d.parts[i], hole)) << "part " << i;
}

TEST(ConvexDecomposition, DeterministicAndBoundedByMaxParts) {
  const ConvexDecomposition again = decompose_convex(make_mug());
  EXPECT_TRUE(same_result(again, mug_decomposition())) << again.str() << " vs " << mug_decomposition().str();
  // HACD stops above 16 clusters on the mug; fewer allowed parts merge the cheapest neighbours.
  DecompositionOptions few;
  few.max_parts = 4;
  const ConvexDecomposition d = decompose_convex(make_mug(), few);
  EXPECT_EQ(d.method, "hacd");
  EXPECT_GE(d.parts.size(), 2u);
  EXPECT_LE(d.parts.size(), 4u) << d.str();
  Eigen::AlignedBox3d bounds;
  for (const auto& p : d.parts)
    for (const auto& v : p.vertices) bounds.extend(v);
  EXPECT_LT((bounds.sizes() - make_mug().bounds().sizes()).cwiseAbs().maxCoeff(), 2e-3);
}

TEST(ConvexDecomposition, BigMeshIsSimplifiedFirstAndKeepsItsHole) {
  // 9216 triangles > max_triangles: vertex clustering first, then HACD; the parts take the
  // original vertices back, so the extent is kept exactly.
  const TriangleMesh torus = make_torus(0.05, 0.015, 96, 48);
  ASSERT_GT(torus.num_triangles(), DecompositionOptions().max_triangles);
  const ConvexDecomposition d = decompose_convex(torus);
  EXPECT_EQ(d.method, "hacd") << d.str();
  EXPECT_GE(d.parts.size(), 4u) << d.str();
  Eigen::AlignedBox3d bounds;
  for (const auto& p : d.parts)
    for (const auto& v : p.vertices) bounds.extend(v);
  EXPECT_LT((bounds.min() - torus.bounds().min()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((bounds.max() - torus.bounds().max()).cwiseAbs().maxCoeff(), 1e-3);
  for (size_t i = 0; i < d.parts.size(); ++i)
    EXPECT_FALSE(inside_part(d.parts[i], Eigen::Vector3d::Zero())) << "the hole stays open: part " << i;
}

TEST(ConvexDecomposition, ClosedMeshWithANonManifoldEdgeIsDecomposed) {
  // Two boxes touching along one edge: no boundary edges, 2 non-manifold ones (not watertight by
  // inspect_mesh), which real scans have too; not a reason to fall back to the hull.
  TriangleMesh m = make_box(Eigen::Vector3d(0.04, 0.04, 0.04), 2);
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(0.04, 0.04, 0);
  append(m, transform_mesh(m, shift));
  m.name = "two_boxes";
  const MeshReport r = inspect_mesh(m);
  ASSERT_EQ(r.boundary_edges, 0);
  ASSERT_GT(r.nonmanifold_edges, 0);
  const ConvexDecomposition d = decompose_convex(m);
  EXPECT_EQ(d.method, "hacd") << d.str();
  EXPECT_TRUE(d.warning.empty()) << d.warning;
  EXPECT_GE(d.parts.size(), 2u);
  EXPECT_NEAR(d.mesh_volume, 2 * std::pow(0.04, 3), 1e-12);
}

TEST(ConvexDecomposition, OpenMeshFallsBackToItsHullWithAWarning) {
  TriangleMesh open = make_box(Eigen::Vector3d(0.05, 0.05, 0.05), 1);
  open.name = "open_box";
  std::vector<Eigen::Vector3i> kept;
  for (int t = 0; t < open.num_triangles(); ++t)
    if (triangle_normal(open, t).z() < 0.5) kept.push_back(open.triangles[t]);  // drop the top face
  open.triangles = kept;
  const ConvexDecomposition d = decompose_convex(open);
  EXPECT_EQ(d.method, "hull_fallback");
  EXPECT_NE(d.warning.find("open_box"), std::string::npos) << d.warning;
  EXPECT_NE(d.warning.find("not watertight (4 boundary edges"), std::string::npos) << d.warning;
  ASSERT_EQ(d.parts.size(), 1u);
  EXPECT_EQ(d.parts[0].vertices.size(), 8u);
  EXPECT_NEAR(d.hull_volume, 0.05 * 0.05 * 0.05, 1e-12);
}

TEST(ConvexDecomposition, FlatMeshesHaveNoVolume) {
  TriangleMesh square;
  square.name = "flat_square";
  square.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};  // both sides: watertight, flat
  test::expect_error([&] { decompose_convex(square); }, "mesh 'flat_square' has no volume");
  TriangleMesh triangle;
  triangle.name = "one_triangle";
  triangle.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  triangle.triangles = {{0, 1, 2}};
  test::expect_error([&] { decompose_convex(triangle); }, "mesh 'one_triangle' has no volume");
  DecompositionOptions bad;
  bad.concavity = -1;
  test::expect_error([&] { decompose_convex(make_box(Eigen::Vector3d::Constant(0.1)), bad); }, "concavity");
}

TEST(ConvexDecomposition, CacheIsReusedAndCorruptFilesAreRecomputed) {
  const fs::path dir = temp_dir("cache") / "nested";  // created on demand
  fs::remove_all(dir.parent_path());
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  TriangleMesh box = transform_mesh(make_box(Eigen::Vector3d(0.08, 0.05, 0.03), 2), turn);  // unround numbers
  const DecompositionOptions options;
  const std::string path = decomposition_cache_path("box-key", options, dir.string());
  const ConvexDecomposition first = decompose_convex_cached(box, "box-key", options, dir.string());
  EXPECT_FALSE(first.from_cache);
  ASSERT_TRUE(fs::exists(path));
  const ConvexDecomposition second = decompose_convex_cached(box, "box-key", options, dir.string());
  EXPECT_TRUE(second.from_cache);
  EXPECT_TRUE(same_result(first, second)) << "doubles round-trip exactly";
  // Other options or another key: another file.
  DecompositionOptions other = options;
  other.max_vertices_per_part = 32;
  EXPECT_NE(decomposition_cache_path("box-key", other, dir.string()), path);
  EXPECT_NE(decomposition_cache_path("box-key2", options, dir.string()), path);
  // Truncated, garbage, and a changed digit: recomputed (not from the cache), then valid again.
  std::string text;
  {
    std::ifstream is(path);
    text.assign(std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>());
  }
  std::string flipped = text;
  flipped[flipped.find("\nparts ") + 9] ^= 1;  // the first part's vertex count
  for (const std::string& bad :
       {text.substr(0, text.size() / 2), std::string("\x01\xff garbage"), flipped, std::string()}) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bad;
    const ConvexDecomposition d = decompose_convex_cached(box, "box-key", options, dir.string());
    EXPECT_FALSE(d.from_cache);
    EXPECT_TRUE(same_result(d, first));
    EXPECT_TRUE(decompose_convex_cached(box, "box-key", options, dir.string()).from_cache) << "rewritten";
  }
  // No temporary files are left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  fs::remove_all(dir.parent_path());
}

TEST(ConvexDecomposition, RealCupScanKeepsItsCavity) {
  // A YCB scan (16k triangles, simplified first), skipped when the meshes are absent; the folder is
  // found as in test_ycb.cpp.
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("VOXGRASP_YCB_DIR")) candidates.emplace_back(env);
  candidates.push_back(fs::path(VOXGRASP_SOURCE_DIR) / "shared" / "meshes" / "ycb");
  candidates.push_back(fs::path(VOXGRASP_SOURCE_DIR).parent_path() / "shared" / "meshes" / "ycb");
  candidates.push_back("/work/shared/meshes/ycb");
  fs::path file;
  for (const auto& c : candidates)
    if (fs::exists(c / "065-a_cups.ply")) {
      file = c / "065-a_cups.ply";
      break;
    }
  if (file.empty()) GTEST_SKIP() << "065-a_cups.ply not found (set VOXGRASP_YCB_DIR)";
  const TriangleMesh cup = load_mesh(file.string());
  const ConvexDecomposition d = decompose_convex(cup);
  EXPECT_EQ(d.method, "hacd") << d.str();
  EXPECT_GE(d.parts.size(), 4u) << d.str();
  for (size_t i = 0; i < d.parts.size(); ++i)
    EXPECT_FALSE(inside_part(d.parts[i], cup.bounds().center())) << "the cavity stays open: part " << i;
}

TEST(ConvexDecomposition, ConcurrentCacheUsersSeeWholeFiles) {
  const fs::path dir = temp_dir("threads");
  fs::remove_all(dir);
  const TriangleMesh mesh = make_sphere(0.04, 48, 24);
  const ConvexDecomposition expected = decompose_convex(mesh);
  std::vector<ConvexDecomposition> results(16);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < results.size(); ++i)
    threads.emplace_back([&, i] { results[i] = decompose_convex_cached(mesh, "sphere", {}, dir.string()); });
  for (auto& t : threads) t.join();
  for (const auto& r : results) EXPECT_TRUE(same_result(r, expected)) << r.str();
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1) << "one cache file, no temporaries left";
  test::expect_error([&] { decompose_convex_cached(mesh, "sphere", {}, ""); }, "cache folder");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace voxgrasp
