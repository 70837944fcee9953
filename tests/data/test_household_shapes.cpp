// Household primitive kinds (mug, cup, bottle, bowl, banana, plank, hammer, box_cylinder): closed
// outward meshes within the extent bounds, plausible solid voxels (hollow ones with an empty
// cavity), resting poses; the mesh builders; the kind lists and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "core/error.h"
#include "data/geometry/household_shapes.h"
#include "data/geometry/mesh_builders.h"
#include "data/geometry/primitives.h"
#include "data/geometry/voxelize.h"
#include "data/render/mesh_file.h"
#include "data/render/scene.h"

using namespace voxgrasp;

namespace {

std::vector<PrimitiveKind> household_kinds() {
  std::vector<PrimitiveKind> k;
  for (int i = kNumBasicPrimitiveKinds; i < kNumPrimitiveKinds; ++i) k.push_back(PrimitiveKind(i));
  return k;
}

bool is_hollow(PrimitiveKind k) {
  return k == PrimitiveKind::kMug || k == PrimitiveKind::kCup || k == PrimitiveKind::kBowl;
}

// Every directed edge used once, and its reverse once: closed and consistently wound.
int unpaired_directed_edges(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  int bad = 0;
  for (const auto& [e, n] : directed) {
    const auto rev = directed.find({e.second, e.first});
    bad += n != 1 || rev == directed.end() || rev->second != 1;
  }
  return bad;
}

// Empty cells of z-slice k with filled cells on both sides along x and along y (a cavity).
int enclosed_empty_cells(const VoxelGrid& g, int k) {
  int n = 0;
  for (int i = 0; i < VoxelGrid::kSize; ++i)
    for (int j = 0; j < VoxelGrid::kSize; ++j) {
      if (g.at(i, j, k)) continue;
      bool xm = false, xp = false, ym = false, yp = false;
      for (int a = 0; a < i; ++a) xm |= g.at(a, j, k) != 0;
      for (int a = i + 1; a < VoxelGrid::kSize; ++a) xp |= g.at(a, j, k) != 0;
      for (int a = 0; a < j; ++a) ym |= g.at(i, a, k) != 0;
      for (int a = j + 1; a < VoxelGrid::kSize; ++a) yp |= g.at(i, a, k) != 0;
      n += xm && xp && ym && yp;
    }
  return n;
}

PrimitiveOptions options(double lo, double hi) {
  PrimitiveOptions o;
  o.min_extent = lo;
  o.max_extent = hi;
  return o;
}

}  // namespace

TEST(HouseholdPrimitives, EveryKindIsClosedOutwardCentredAndWithinBounds) {
  for (const PrimitiveOptions& o : {options(0.04, 0.25), options(0.05, 0.14)}) {
    for (PrimitiveKind kind : household_kinds()) {
      for (int i = 0; i < 6; ++i) {
        Rng rng = Rng::stream(11, 100 * int(kind) + i);
        const TriangleMesh m = generate_primitive(kind, rng, o);
        const std::string what = std::string(primitive_kind_name(kind)) + " #" + std::to_string(i);
        const MeshReport r = inspect_mesh(m);
        EXPECT_TRUE(r.watertight) << what << ": " << r.str();
        EXPECT_EQ(r.nonmanifold_edges, 0) << what;
        EXPECT_EQ(r.removed_degenerate, 0) << what;
        EXPECT_EQ(unpaired_directed_edges(m), 0) << what << ": edges not shared once each way";
        EXPECT_GT(r.volume, 0) << what << ": outward winding gives a positive volume";
        const Eigen::Vector3d ext = r.bounds.sizes();
        EXPECT_GE(ext.maxCoeff(), o.min_extent - 1e-9) << what << ": " << r.str();
        EXPECT_LE(ext.maxCoeff(), o.max_extent + 1e-9) << what << ": " << r.str();
        EXPECT_GT(ext.minCoeff(), 0.005) << what << ": " << r.str();
        EXPECT_LT(r.bounds.center().norm(), 1e-9) << what << ": centred on its box";
        EXPECT_GT(r.triangles, 500) << what;
        EXPECT_LT(r.triangles, 20000) << what;
        if (kind != PrimitiveKind::kPlank) {
          EXPECT_LT(r.volume, 0.9 * ext.prod()) << what << ": only the plank fills its box";
        }
      }
    }
  }
}

TEST(HouseholdPrimitives, KindsKeepTheirOwnSizeRangeInsideTheBounds) {
  // Planks and bananas are 15-25 / 14-25 cm long where the bounds allow; a plank is 1-3 cm thick.
  for (int i = 0; i < 10; ++i) {
    Rng rng = Rng::stream(5, i);
    const Eigen::Vector3d plank = generate_primitive(PrimitiveKind::kPlank, rng).bounds().sizes();
    EXPECT_GE(plank.maxCoeff(), 0.15 - 1e-9);
    EXPECT_GE(plank.minCoeff(), 0.01 - 1e-9);
    EXPECT_LE(plank.minCoeff(), 0.03 + 1e-9);
    const Eigen::Vector3d banana = generate_primitive(PrimitiveKind::kBanana, rng).bounds().sizes();
    EXPECT_GE(banana.maxCoeff(), 0.14 - 1e-9);
  }
  // Bounds that miss a kind's range: the bounds win.
  Rng rng = Rng::stream(5, 99);
  const Eigen::Vector3d small = generate_primitive(PrimitiveKind::kPlank, rng, options(0.05, 0.1)).bounds().sizes();
  EXPECT_LE(small.maxCoeff(), 0.1 + 1e-9);
  EXPECT_GE(small.maxCoeff(), 0.05 - 1e-9);
}

TEST(HouseholdPrimitives, VoxelizeToPlausibleSolidsWithEmptyCavities) {
  for (PrimitiveKind kind : household_kinds()) {
    for (int i = 0; i < 4; ++i) {
      Rng rng = Rng::stream(23, 100 * int(kind) + i);
      const TriangleMesh m = generate_primitive(kind, rng);
      const std::string what = std::string(primitive_kind_name(kind)) + " #" + std::to_string(i);
      const Eigen::Vector3d size = m.bounds().sizes();
      const VoxelGrid g = voxelize_mesh_solid(m, Eigen::Isometry3d::Identity(), size);
      const double cell = VoxelMapping::from_size(size).voxel_size;
      const double filled = g.count() * cell * cell * cell, volume = mesh_volume(m);
      double area = 0;
      for (int t = 0; t < m.num_triangles(); ++t) {
        const auto& v = m.vertices;
        const auto& tri = m.triangles[t];
        area += 0.5 * (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]).norm();
      }
      // Cells decided wrongly lie near the surface: at most a half-cell shell of it. A plank or a
      // hammer's handle 1-3 cells thick is all shell; the others are within 35% of the volume.
      EXPECT_LT(std::abs(filled - volume), 0.5 * cell * area) << what << ": " << g.count() << " cells";
      if (kind != PrimitiveKind::kPlank && kind != PrimitiveKind::kHammer) {
        EXPECT_NEAR(filled / volume, 1.0, 0.35) << what << ": " << g.count() << " cells";
      }
      // A horizontal slice at 60% of the height: hollow kinds enclose empty cells, solid ones none.
      const int k = VoxelMapping::from_size(size).cell_of(Eigen::Vector3d(0, 0, 0.1 * size.z())).z();
      const int enclosed = enclosed_empty_cells(g, k);
      if (is_hollow(kind)) EXPECT_GT(enclosed, 8) << what << ": the cavity is filled";
      else EXPECT_EQ(enclosed, 0) << what << ": a solid kind has a cavity";
    }
  }
}

TEST(HouseholdPrimitives, RestingPosesIncludeStandingUpright) {
  for (PrimitiveKind kind : household_kinds()) {
    Rng rng = Rng::stream(31, int(kind));
    const TriangleMesh m = generate_primitive(kind, rng);
    const std::vector<RestingPose> poses = compute_resting_poses(m);
    ASSERT_FALSE(poses.empty()) << primitive_kind_name(kind);
    EXPECT_GT(poses.front().margin, 0) << primitive_kind_name(kind);
    double total = 0;
    bool upright = false;
    for (const RestingPose& p : poses) {
      total += p.probability;
      upright |= p.face_normal_object.dot(-Eigen::Vector3d::UnitZ()) > 0.999;
    }
    EXPECT_NEAR(total, 1.0, 1e-6) << primitive_kind_name(kind);
    // Shapes built standing on z = 0 can stand on their base (a banana and a plank lie anyway).
    if (kind != PrimitiveKind::kBanana && kind != PrimitiveKind::kPlank && kind != PrimitiveKind::kHammer) {
      EXPECT_TRUE(upright) << primitive_kind_name(kind) << " cannot stand on its base";
    }
  }
}

// A generated bowl (object 34 of `datagen grasps` with seed 11, hand-sized, every kind) whose rim
// and foot made the resting poses' incremental hull lose its horizon: its poses now come from
// quickhull, and it stands on its foot.
TEST(HouseholdPrimitives, BowlThatBrokeTheIncrementalHullHasRestingPoses) {
  PrimitiveOptions o;
  o.min_extent = 0.05;
  o.max_extent = 0.14;
  o.kinds = all_primitive_kinds();
  // As the job has it: written to OBJ and read back.
  const std::string folder = ::testing::TempDir() + "bowl_hull";
  const std::vector<std::string> files = write_primitive_set(folder, 35, 11, o);
  ASSERT_NE(files[34].find("bowl"), std::string::npos) << files[34];
  const std::vector<RestingPose> poses = compute_resting_poses(load_mesh(files[34]));
  ASSERT_FALSE(poses.empty());
  bool upright = false;
  for (const RestingPose& p : poses) upright = upright || p.face_normal_object.z() < -0.99;
  EXPECT_TRUE(upright);
}

TEST(HouseholdPrimitives, UnionsAreOneSurfaceWithTheJointFilled) {
  // The hammer's head and handle, and the box and its cylinder, are one loft: the voxels of the
  // joint are filled (overlapping closed parts would leave them empty under ray parity).
  HammerShape h;
  const TriangleMesh hammer = make_hammer(h);
  const double hv = h.handle.prod() + h.head.prod();
  EXPECT_NEAR(mesh_volume(hammer), hv, 1e-9 * hv);
  const Eigen::Vector3d hs = hammer.bounds().sizes();
  const VoxelMapping map = VoxelMapping::from_size(hs);
  Eigen::Isometry3d centre = Eigen::Isometry3d::Identity();
  centre.translation() = -hammer.bounds().center();
  const VoxelGrid g = voxelize_mesh_solid(hammer, centre, hs);
  const Eigen::Vector3i joint =
      map.cell_of(Eigen::Vector3d(0, 0, h.handle.z() + 0.5 * h.head.z()) - hammer.bounds().center());
  EXPECT_EQ(g.at(joint.x(), joint.y(), joint.z()), 1);
  BoxCylinderShape b;
  const TriangleMesh bc = make_box_cylinder(b, 64);
  const double cyl = M_PI * b.cylinder_radius * b.cylinder_radius * b.cylinder_height;
  EXPECT_NEAR(mesh_volume(bc), b.box.prod() + cyl, 0.01 * cyl);
  EXPECT_EQ(unpaired_directed_edges(bc), 0);
}

TEST(HouseholdPrimitives, MugHandleIsOneSurfaceWithTheBody) {
  const MugShape s;
  const TriangleMesh mug = make_mug(s);
  EXPECT_EQ(unpaired_directed_edges(mug), 0);
  const MeshReport r = inspect_mesh(mug);
  // Euler characteristic V - E + F = 2 - 2 genus: the handle makes a genus-1 surface.
  EXPECT_EQ(r.triangles % 2, 0);
  const int edges = 3 * r.triangles / 2;
  EXPECT_EQ(mug.num_vertices() - edges + r.triangles, 0) << "genus 1 (one handle)";
  const Eigen::Vector3d ext = r.bounds.sizes();
  EXPECT_GT(ext.x(), 2 * s.cup.bottom_radius + 0.5 * s.handle_reach) << "the handle sticks out along +x";
  EXPECT_NEAR(ext.y(), 2 * s.cup.bottom_radius, 1e-9);
  const CupShape c = s.cup;
  const double body = M_PI * (c.bottom_radius * c.bottom_radius * c.height -
                              std::pow(c.bottom_radius - c.wall, 2) * (c.height - c.bottom));
  EXPECT_GT(r.volume, body) << "body plus handle";
  EXPECT_LT(r.volume, 1.6 * body);
}

TEST(HouseholdPrimitives, BadShapesAreRefusedWithTheirValues) {
  CupShape cup;
  cup.wall = 0.05;  // thicker than the radius
  EXPECT_THROW(make_cup(cup), Error);
  BottleShape bottle;
  bottle.neck_radius = 0.05;  // wider than the body
  EXPECT_THROW(make_bottle(bottle), Error);
  HammerShape hammer;
  hammer.head.y() = 0.01;  // narrower than the handle
  try {
    make_hammer(hammer);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("head wider than the handle"), std::string::npos) << e.what();
  }
}

TEST(MeshBuilders, LoftOfSquaresIsAClosedOutwardBox) {
  const std::vector<double> a = add_rectangle_corners(uniform_angles(8), 0.1, 0.05);
  EXPECT_EQ(a.size(), 12u) << "8 directions and 4 corners";
  const Loop bottom = rectangle_loop(0.1, 0.05, 0, a), top = rectangle_loop(0.1, 0.05, 0.3, a);
  // Ends capped by fans to their centroids; either ring order gives the same outward box.
  for (const auto& rings : {std::vector<Loop>{bottom, top}, std::vector<Loop>{top, bottom}}) {
    const TriangleMesh m = make_loft(rings, "block");
    EXPECT_NEAR(mesh_volume(m), 0.2 * 0.1 * 0.3, 1e-12);
    EXPECT_EQ(unpaired_directed_edges(m), 0);
  }
  EXPECT_THROW(make_loft({bottom, Loop(bottom.begin(), bottom.end() - 1)}, "bad"), Error);
  // A revolved rectangle profile is a cylinder.
  const TriangleMesh cyl = make_revolved({{0, 0}, {0.05, 0}, {0.05, 0.1}, {0, 0.1}}, 256, "cyl");
  EXPECT_NEAR(mesh_volume(cyl), M_PI * 0.05 * 0.05 * 0.1, 1e-3 * M_PI * 0.05 * 0.05 * 0.1);
  // orient_outward turns an inward box and fixes one flipped triangle.
  TriangleMesh box = make_box(Eigen::Vector3d(0.1, 0.2, 0.3), 2);
  for (auto& t : box.triangles) std::swap(t[1], t[2]);
  std::swap(box.triangles[5][1], box.triangles[5][2]);
  orient_outward(box);
  EXPECT_NEAR(mesh_volume(box), 0.006, 1e-12);
  EXPECT_EQ(unpaired_directed_edges(box), 0);
}

TEST(PrimitiveKinds, DefaultSetIsTheFiveBasicKindsAndGivesTheSameObjects) {
  const std::vector<PrimitiveKind> d = default_primitive_kinds();
  ASSERT_EQ(d.size(), 5u);
  const char* names[] = {"box", "cylinder", "sphere", "ellipsoid", "superquadric"};
  for (int i = 0; i < 5; ++i) EXPECT_STREQ(primitive_kind_name(d[i]), names[i]);
  EXPECT_EQ(PrimitiveOptions{}.kinds, d);
  // generate_primitives with the default set: item i is kind i % 5 from Rng::stream(seed, i).
  const std::vector<TriangleMesh> set = generate_primitives(7, 42);
  for (int i = 0; i < 7; ++i) {
    Rng rng = Rng::stream(42, i);
    const TriangleMesh m = generate_primitive(PrimitiveKind(i % 5), rng);
    ASSERT_EQ(set[i].vertices.size(), m.vertices.size());
    EXPECT_EQ(set[i].vertices.back(), m.vertices.back());
  }
  EXPECT_EQ(set[6].name, "prim_006_cylinder");
}

TEST(PrimitiveKinds, ChosenKindsAreCycledInOrder) {
  PrimitiveOptions o;
  o.kinds = primitive_kinds_from_names({"mug", "box", "banana"}, "test");
  const std::vector<TriangleMesh> set = generate_primitives(4, 3, o);
  EXPECT_EQ(set[0].name, "prim_000_mug");
  EXPECT_EQ(set[1].name, "prim_001_box");
  EXPECT_EQ(set[2].name, "prim_002_banana");
  EXPECT_EQ(set[3].name, "prim_003_mug");
  // Item i draws from Rng::stream(seed, i) whatever the list.
  Rng rng = Rng::stream(3, 1);
  EXPECT_EQ(set[1].vertices.back(), generate_primitive(PrimitiveKind::kBox, rng).vertices.back());
  o.kinds.clear();
  EXPECT_THROW(generate_primitives(1, 3, o), Error);
}

TEST(PrimitiveKinds, NamesAllAndErrors) {
  const std::vector<PrimitiveKind> all = primitive_kinds_from_names({"all"}, "here");
  ASSERT_EQ(int(all.size()), kNumPrimitiveKinds);
  std::set<std::string> names;
  for (PrimitiveKind k : all) {
    names.insert(primitive_kind_name(k));
    EXPECT_EQ(primitive_kind_from_string(primitive_kind_name(k)), k);
  }
  EXPECT_EQ(int(names.size()), kNumPrimitiveKinds);
  for (const char* n : {"mug", "cup", "bottle", "bowl", "banana", "plank", "hammer", "box_cylinder"})
    EXPECT_EQ(names.count(n), 1u) << n;
  const auto message = [](const std::vector<std::string>& list) {
    try {
      primitive_kinds_from_names(list, "objects.sources[0]: kinds");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string unknown = message({"box", "teapot"});
  EXPECT_NE(unknown.find("objects.sources[0]: kinds: unknown primitive kind 'teapot'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("box, cylinder, sphere, ellipsoid, superquadric, mug, cup, bottle, bowl, banana, plank, "
                         "hammer or box_cylinder"),
            std::string::npos)
      << unknown;
  EXPECT_NE(message({"mug", "mug"}).find("kind 'mug' is named twice"), std::string::npos);
  EXPECT_NE(message({}).find("kinds is empty"), std::string::npos);
  EXPECT_NE(message({"all", "box"}).find("'all' stands alone"), std::string::npos);
}
