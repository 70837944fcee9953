// The own collision queries (CollisionMesh) against FCL's (FclCollisionMesh) and against an exact
// brute-force reference, on the hand's boxes and spheres near generated meshes (always run) and
// near the YCB scans (skipped when absent; the folder is $VOXGRASP_YCB_DIR, else
// /work/shared/meshes/ycb). The YCB case prints the comparison of docs/hand_and_simulator.md:
//   build/bin/test_data --gtest_filter='FclCollision.*Ycb*'
//   VOXGRASP_FCL_TOLERANCE=1e-6 build/bin/test_data --gtest_filter='FclCollision.*Ycb*'  # FCL's default; fails
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/random.h"
#include "data/geometry/primitives.h"
#include "data/hand/fcl_collision.h"
#include "data/hand/hand_collision.h"
#include "data/hand/hand_model.h"
#include "data/hand/shape_queries.h"
#include "data/render/mesh_file.h"

namespace fs = std::filesystem;
using namespace voxgrasp;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxDistance = 0.05;  // m, the own queries' cut-off (every drawn gap is below 0.02)
// m, SimulatorOptions' default; configs/sim/simulator.yaml ships 5 mm, but the drawn queries
// penetrate at most 5 mm, so 1 mm keeps both sides of the decision covered.
constexpr double kPenetrationTolerance = 0.001;
constexpr double kAgree = 1e-6;  // m, the agreement required between the two
// FCL's GJK stopping tolerance for box distances, metres: its default 1e-6 leaves errors up to
// 0.17 mm on the YCB queries, 1e-9 up to 3.4 µm (docs/hand_and_simulator.md).
constexpr double kFclTolerance = 1e-12;

std::string ycb_dir() {
  if (const char* env = std::getenv("VOXGRASP_YCB_DIR")) return env;
  return "/work/shared/meshes/ycb";
}

std::shared_ptr<const HandModel> allegro() {
  return HandModel::load(std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml");
}

// The mesh's non-degenerate triangles with their bounds, for the brute-force reference.
struct Triangles {
  std::vector<std::array<Eigen::Vector3d, 3>> v;
  std::vector<Eigen::AlignedBox3d> box;
  explicit Triangles(const TriangleMesh& mesh) {
    for (const Eigen::Vector3i& f : mesh.triangles) {
      std::array<Eigen::Vector3d, 3> t = {mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]};
      if (!((t[1] - t[0]).cross(t[2] - t[0]).norm() > 0.0)) continue;
      Eigen::AlignedBox3d b;
      for (const auto& p : t) b.extend(p);
      v.push_back(t);
      box.push_back(b);
    }
  }
};

// Exact distance of one query to the mesh, by brute force over every triangle whose bounds lie
// within `upper` (an upper bound of the distance, metres) of the shape's bounds. `certificate`:
// for the nearest triangle, its distance minus the separating-plane lower bound (the plane through
// the box's closest point normal to the closest pair), 0 for an exact pair; spheres are exact.
struct Reference {
  double distance = kInf;
  double certificate = 0.0;
};

Reference exact_distance(const Triangles& tris, const ShapeQuery& q, double upper) {
  const Eigen::Matrix3d R = q.mesh_from_shape.linear();
  const Eigen::Vector3d c = q.mesh_from_shape.translation();
  const bool sphere = q.shape.kind == HandShape::Kind::kSphere;
  const Eigen::Vector3d ext =
      sphere ? Eigen::Vector3d::Constant(q.shape.radius) : Eigen::Vector3d(R.cwiseAbs() * q.shape.half_extents);
  const Eigen::AlignedBox3d shape_box(c - ext, c + ext);
  Reference r;
  for (size_t t = 0; t < tris.v.size(); ++t) {
    const Eigen::Vector3d gap =
        (tris.box[t].min() - shape_box.max()).cwiseMax(shape_box.min() - tris.box[t].max()).cwiseMax(0.0);
    if (gap.norm() > upper + 1e-4) continue;
    const auto& v = tris.v[t];
    if (sphere) {
      const double d = std::max(0.0, (closest_point_on_triangle(c, v[0], v[1], v[2]) - c).norm() - q.shape.radius);
      if (d < r.distance) r = {d, 0.0};
      continue;
    }
    const Eigen::Vector3d a = R.transpose() * (v[0] - c), b = R.transpose() * (v[1] - c),
                          e = R.transpose() * (v[2] - c);
    // The gap along the box's axes bounds the distance from below.
    const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(e), hi = a.cwiseMax(b).cwiseMax(e);
    const double axis_gap = (lo - q.shape.half_extents).cwiseMax(-q.shape.half_extents - hi).maxCoeff();
    if (axis_gap > std::min(r.distance, upper + 1e-9)) continue;
    if (box_triangle_overlap(q.shape.half_extents, a, b, e)) {
      r = {0.0, 0.0};
      continue;
    }
    Eigen::Vector3d on_tri, on_box;
    const double d = box_triangle_distance(q.shape.half_extents, a, b, e, &on_tri, &on_box);
    if (d < r.distance) {
      const Eigen::Vector3d n = (on_tri - on_box) / d;
      const double lower = std::min({n.dot(a), n.dot(b), n.dot(e)}) - n.cwiseAbs().dot(q.shape.half_extents);
      r = {d, d - lower};
    }
  }
  return r;
}

// Counts of one comparison; index 0 = boxes, 1 = spheres.
struct Agreement {
  int queries = 0;
  int both_separate[2] = {0, 0};        // queries where both give a distance > 0
  int within_contact[2] = {0, 0};       // ... of which the exact distance is below 2 mm (the simulator's)
  double own_vs_fcl[2] = {0.0, 0.0};    // max |own − FCL| over both_separate, metres
  int beyond[2] = {0, 0};               // ... of which |own − FCL| > kAgree
  double own_vs_exact[2] = {0.0, 0.0};  // max |own − exact| over every query
  double fcl_vs_exact[2] = {0.0, 0.0};  // max |FCL − exact| over both_separate
  double max_certificate = 0.0;         // max duality gap of the exact box pairs
  int contact_mismatches = 0;           // one says distance 0, the other > 0
  int own_contact_wrong = 0;            // the own distance is 0 where the exact one is not, or the reverse
  int decisions = 0;                    // collide / not collide, full and shrunk shapes
  int decision_mismatches = 0;
  int own_not_found = 0;  // own found nothing within kMaxDistance
  void add(const Agreement& o) {
    queries += o.queries;
    for (int k = 0; k < 2; ++k) {
      both_separate[k] += o.both_separate[k];
      within_contact[k] += o.within_contact[k];
      own_vs_fcl[k] = std::max(own_vs_fcl[k], o.own_vs_fcl[k]);
      beyond[k] += o.beyond[k];
      own_vs_exact[k] = std::max(own_vs_exact[k], o.own_vs_exact[k]);
      fcl_vs_exact[k] = std::max(fcl_vs_exact[k], o.fcl_vs_exact[k]);
    }
    max_certificate = std::max(max_certificate, o.max_certificate);
    contact_mismatches += o.contact_mismatches;
    own_contact_wrong += o.own_contact_wrong;
    decisions += o.decisions;
    decision_mismatches += o.decision_mismatches;
    own_not_found += o.own_not_found;
  }
  void print(const std::string& what) const {
    std::printf("%s: %d queries; distances both computed (> 0): box %d, sphere %d (exact < 2 mm: %d, %d)\n",
                what.c_str(), queries, both_separate[0], both_separate[1], within_contact[0], within_contact[1]);
    std::printf(
        "  max |own - fcl|: box %.3g m, sphere %.3g m (beyond 1e-6 m: %d, %d); max |own - exact|: box %.3g, "
        "sphere %.3g; max |fcl - exact|: box %.3g, sphere %.3g; box certificate gap %.3g\n",
        own_vs_fcl[0], own_vs_fcl[1], beyond[0], beyond[1], own_vs_exact[0], own_vs_exact[1], fcl_vs_exact[0],
        fcl_vs_exact[1], max_certificate);
    std::printf(
        "  contact (distance 0) mismatches %d (own against exact: %d); collision decisions %d, mismatches %d; "
        "own not found %d\n",
        contact_mismatches, own_contact_wrong, decisions, decision_mismatches, own_not_found);
  }
};

Agreement compare(const TriangleMesh& mesh, const std::vector<ShapeQuery>& queries, FclSolver solver,
                  double fcl_tolerance, int* reports) {
  const CollisionMesh own(mesh);
  const FclCollisionMesh fcl(mesh, solver, fcl_tolerance);
  const Triangles tris(mesh);
  Agreement a;
  for (const ShapeQuery& q : queries) {
    const int k = q.shape.kind == HandShape::Kind::kSphere ? 1 : 0;
    ++a.queries;
    const SurfacePoint o = shape_distance(own, q.shape, q.mesh_from_shape, kMaxDistance);
    const FclDistance f = fcl.shape_distance(q.shape, q.mesh_from_shape);
    if (!o.found) ++a.own_not_found;
    const double upper = std::min(o.found ? o.distance : kInf, f.separate ? f.distance : kMaxDistance);
    const Reference ref = exact_distance(tris, q, upper);
    a.max_certificate = std::max(a.max_certificate, ref.certificate);
    const double own_d = o.found ? o.distance : kInf;
    if (std::isfinite(own_d)) a.own_vs_exact[k] = std::max(a.own_vs_exact[k], std::abs(own_d - ref.distance));
    if (o.found && (o.distance > 0.0) != (ref.distance > 0.0)) ++a.own_contact_wrong;
    if (o.found && (o.distance > 0.0) != f.separate) {
      ++a.contact_mismatches;
      if ((*reports)-- > 0)
        std::printf("  %s %s gap %.4g: own %.9g fcl %s %.9g exact %.9g\n", mesh.name.c_str(), k ? "sphere" : "box",
                    q.gap, o.distance, f.separate ? "separate" : "contact", f.distance, ref.distance);
    }
    if (o.found && o.distance > 0.0 && f.separate) {
      ++a.both_separate[k];
      if (ref.distance < 0.002) ++a.within_contact[k];
      const double diff = std::abs(o.distance - f.distance);
      a.own_vs_fcl[k] = std::max(a.own_vs_fcl[k], diff);
      a.fcl_vs_exact[k] = std::max(a.fcl_vs_exact[k], std::abs(f.distance - ref.distance));
      if (diff > kAgree) ++a.beyond[k];
      if (diff > kAgree && (*reports)-- > 0)
        std::printf("  %s %s gap %.4g: own %.9g fcl %.9g exact %.9g\n", mesh.name.c_str(), k ? "sphere" : "box", q.gap,
                    o.distance, f.distance, ref.distance);
    }
    // Collision decisions: the shape as drawn and shrunk by the simulator's tolerance.
    for (double shrink : {0.0, kPenetrationTolerance}) {
      HandShape s = q.shape;
      if (k == 1) s.radius -= shrink;
      else s.half_extents.array() -= shrink;
      ++a.decisions;
      const bool own_hit = shape_intersects_surface(own, s, q.mesh_from_shape);
      const bool fcl_hit = fcl.shape_intersects_surface(s, q.mesh_from_shape);
      if (own_hit != fcl_hit) {
        ++a.decision_mismatches;
        if ((*reports)-- > 0) {
          ShapeQuery sq = q;
          sq.shape = s;
          std::printf("  %s %s gap %.4g shrink %g: own %d fcl %d exact distance %.3g\n", mesh.name.c_str(),
                      k ? "sphere" : "box", q.gap, shrink, own_hit, fcl_hit,
                      exact_distance(tris, sq, kMaxDistance).distance);
        }
      }
    }
  }
  return a;
}

void expect_agreement(const Agreement& a) {
  for (int k = 0; k < 2; ++k) {
    const char* kind = k ? "sphere" : "box";
    EXPECT_GT(a.both_separate[k], 0) << kind;
    EXPECT_LE(a.own_vs_fcl[k], kAgree) << kind;
    EXPECT_LE(a.own_vs_exact[k], 1e-9) << kind;
  }
  EXPECT_LE(a.max_certificate, 1e-12);  // metres
  // FCL's box distance may call an overlapping box separate (its collide does not; printed above):
  // the own distance must agree with the exact one.
  EXPECT_EQ(a.own_contact_wrong, 0);
  EXPECT_EQ(a.decision_mismatches, 0);
  EXPECT_EQ(a.own_not_found, 0);
}

}  // namespace

// ---- the exact box–triangle distance ----

TEST(BoxTriangleDistance, MatchesHandComputedCases) {
  const Eigen::Vector3d h(0.01, 0.02, 0.03);
  Eigen::Vector3d on_tri, on_box;
  // A triangle parallel to the +x face, 5 mm beyond it, its vertices outside the face's span:
  // the face–face distance, attained inside both.
  double d = box_triangle_distance(h, Eigen::Vector3d(0.015, -1, -1), Eigen::Vector3d(0.015, 1, -1),
                                   Eigen::Vector3d(0.015, 0, 1), &on_tri, &on_box);
  EXPECT_NEAR(d, 0.005, 1e-15);
  EXPECT_NEAR(on_box.x(), 0.01, 1e-15);
  // A triangle edge crossing the box's (+x, +y) edge at 45°, 2 mm away along the diagonal.
  const double s = 0.002 / std::sqrt(2.0);
  const Eigen::Vector3d p(0.01 + s, 0.02 + s, 0.0);
  d = box_triangle_distance(h, p + Eigen::Vector3d(-0.1, 0.1, 0.1), p + Eigen::Vector3d(0.1, -0.1, -0.1),
                            p + Eigen::Vector3d(1, 1, 0), &on_tri, &on_box);
  EXPECT_NEAR(d, 0.002, 1e-15);
  // A triangle vertex nearest, beyond the (+,+,+) corner.
  d = box_triangle_distance(h, Eigen::Vector3d(0.011, 0.022, 0.032), Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 3, 2),
                            &on_tri, &on_box);
  EXPECT_NEAR(d, std::sqrt(1e-6 + 4e-6 + 4e-6), 1e-15);
}

TEST(BoxTriangleDistance, RandomPairsCarryASeparatingPlane) {
  // For disjoint convex sets, the closest pair (p, q) is exact iff the plane through q normal to
  // p − q separates them: min over the triangle of n·x − max over the box of n·x = |p − q|.
  const Eigen::Vector3d h(0.01, 0.014, 0.027);
  int tested = 0;
  double worst = 0.0;  // the largest gap, in units of its rounding allowance
  for (int i = 0; i < 20000; ++i) {
    Rng rng = Rng::stream(7, i);
    Eigen::Vector3d centre(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
    const double size = rng.uniform(0.001, 0.08);
    Eigen::Vector3d v[3];
    for (auto& x : v) x = centre + size * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    if (box_triangle_overlap(h, v[0], v[1], v[2])) continue;
    Eigen::Vector3d on_tri, on_box;
    const double d = box_triangle_distance(h, v[0], v[1], v[2], &on_tri, &on_box);
    ASSERT_GT(d, 0.0);
    EXPECT_NEAR((on_tri - on_box).norm(), d, 1e-15);
    EXPECT_TRUE((on_box.cwiseAbs().array() <= h.array() + 1e-15).all());
    const Eigen::Vector3d n = (on_tri - on_box) / d;
    const double lower = std::min({n.dot(v[0]), n.dot(v[1]), n.dot(v[2])}) - n.cwiseAbs().dot(h);
    // Rounding: p and q each carry ~eps · 0.3 m ≈ 7e-17 m, so n = (p − q) / d carries ~1e-16 / d,
    // and n·x with |x| <= 0.3 m about 3e-17 m / d (an allowance of 1e-17 m / d held with FMA
    // contraction, -march=native, and measured 1.39 of it without, in the sanitizer build).
    worst = std::max(worst, (d - lower) / (1e-15 + 4e-17 / d));
    ++tested;
  }
  EXPECT_GT(tested, 5000);
  EXPECT_LE(worst, 1.0) << "largest gap between the distance and its separating-plane bound";
}

// ---- the own queries against FCL ----

TEST(FclCollision, AgreesOnGeneratedMeshes) {
  const auto hand = allegro();
  const std::vector<TriangleMesh> meshes = generate_primitives(5, 3);
  Agreement total, independent;
  int reports = 10;
  for (size_t m = 0; m < meshes.size(); ++m) {
    const std::vector<ShapeQuery> queries = sample_shape_queries(meshes[m], hand->shapes(), 400, 11 + m);
    total.add(compare(meshes[m], queries, FclSolver::kLibccd, kFclTolerance, &reports));
    int quiet = 0;
    independent.add(compare(meshes[m], queries, FclSolver::kIndependent, kFclTolerance, &quiet));
  }
  total.print("generated primitives");
  expect_agreement(total);
  // FCL's own GJK instead of libccd's, for the record (docs/hand_and_simulator.md); not asserted.
  independent.print("generated primitives, FCL's independent GJK");
}

TEST(FclCollision, AgreesOnYcbScans) {
  const std::string dir = ycb_dir();
  if (!fs::is_directory(dir)) GTEST_SKIP() << "YCB meshes not found (set VOXGRASP_YCB_DIR); tried " << dir;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".ply") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) GTEST_SKIP() << "no .ply files in " << dir;
  const auto hand = allegro();
  // VOXGRASP_FCL_QUERIES queries in all: 10^4 in ctest (about 20 s), 10^5 for the documented
  // comparison (docs/hand_and_simulator.md).
  const char* queries_env = std::getenv("VOXGRASP_FCL_QUERIES");
  const int queries = queries_env ? std::max(1, std::atoi(queries_env)) : 10000;
  const int per_mesh = (queries + static_cast<int>(files.size()) - 1) / static_cast<int>(files.size());
  // VOXGRASP_FCL_TOLERANCE reruns the comparison with another GJK tolerance (FCL's default: 1e-6).
  const char* tolerance_env = std::getenv("VOXGRASP_FCL_TOLERANCE");
  const double tolerance = tolerance_env ? std::atof(tolerance_env) : kFclTolerance;
  Agreement total;
#pragma omp parallel for num_threads(2) schedule(dynamic, 1)
  for (int m = 0; m < static_cast<int>(files.size()); ++m) {
    const TriangleMesh mesh = load_mesh(files[m].string());
    int reports = 2;  // per mesh
    const Agreement a = compare(mesh, sample_shape_queries(mesh, hand->shapes(), per_mesh, 24 + m), FclSolver::kLibccd,
                                tolerance, &reports);
#pragma omp critical
    total.add(a);
  }
  char what[96];
  std::snprintf(what, sizeof(what), "YCB scans (%zu meshes), FCL tolerance %g m", files.size(), tolerance);
  total.print(what);
  EXPECT_GE(total.queries, queries);
  expect_agreement(total);
}
