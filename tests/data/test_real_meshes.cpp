// Meshes as real users have them: several sub-meshes in one file, holes and non-manifold edges
// (scans), millimetre units; each through the job's object loading (load_scene_objects).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "data/datagen/hand_fit.h"
#include "data/datagen/scene_objects.h"
#include "data/geometry/mesh.h"
#include "data/geometry/mesh_repair.h"
#include "data/geometry/primitives.h"
#include "data/geometry/voxelize.h"
#include "data/render/scene.h"
#include "tests/expect_error.h"

using namespace voxgrasp;
namespace fs = std::filesystem;

namespace {

// The mesh without the triangles whose centroid satisfies `cut` (a missing patch of a scan).
TriangleMesh without(const TriangleMesh& m, const std::function<bool(const Eigen::Vector3d&)>& cut) {
  TriangleMesh out = m;
  out.triangles.clear();
  for (const auto& t : m.triangles)
    if (!cut((m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0)) out.triangles.push_back(t);
  return out;
}

int solid_cells(const TriangleMesh& m, const Eigen::Vector3d& size) {
  return voxelize_mesh_solid(m, Eigen::Isometry3d::Identity(), size).count();
}

class RealMeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("voxgrasp_real_meshes_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // The job's loading of one mesh file at `scale` (render, scene and simulator views included).
  std::vector<SceneObject> load(const std::string& path, double scale = 1.0) const {
    return load_scene_objects({path}, {scale}, RenderOptions{}, SceneSamplerOptions{}, /*with_sim=*/true, 0, 1, "test");
  }
  fs::path dir_;
};

const Eigen::Vector3d kBox(0.06, 0.08, 0.10);  // metres

}  // namespace

// Two `o` groups (two closed boxes side by side) are one object: the volumes add up, the bounds
// hold both, and its resting poses are those of the pair.
TEST_F(RealMeshFiles, SubMeshesOfOneFileAreOneObject) {
  const TriangleMesh a = make_box(Eigen::Vector3d(0.04, 0.04, 0.04), 2);
  const std::string path = (dir_ / "two_parts.obj").string();
  {
    std::ofstream f(path);
    for (int part = 0; part < 2; ++part) {
      f << "o part" << part << "\n";
      for (const auto& v : a.vertices) f << "v " << v.x() + 0.05 * part << ' ' << v.y() << ' ' << v.z() << "\n";
      const int base = part * a.num_vertices() + 1;
      for (const auto& t : a.triangles) f << "f " << t[0] + base << ' ' << t[1] + base << ' ' << t[2] + base << "\n";
    }
  }
  const std::vector<SceneObject> objects = load(path);
  ASSERT_EQ(objects.size(), 1u);
  const SceneObject& o = objects[0];
  EXPECT_EQ(o.mesh.num_triangles(), 2 * a.num_triangles());
  EXPECT_NEAR(mesh_volume(o.mesh), 2 * 0.04 * 0.04 * 0.04, 1e-9);
  EXPECT_NEAR(o.mesh.bounds().sizes().x(), 0.09, 1e-9) << "both parts in one object";
  EXPECT_EQ(o.repair.holes_closed, 0);
  EXPECT_NEAR(o.sim.volume, 2 * 0.04 * 0.04 * 0.04, 1e-9);
  ASSERT_FALSE(o.sampler->resting_poses().empty());
}

// A scan without its bottom: before closing, the volume misses the bottom's share and the centre
// of mass moves up; after closing, both are the box's again, and so are the solid grid and the
// resting poses.
TEST(MeshRepair, OpenBottomIsClosedToTheSolid) {
  const TriangleMesh box = make_box(kBox);
  const double zmin = box.bounds().min().z();
  TriangleMesh open = without(box, [&](const Eigen::Vector3d& c) { return c.z() < zmin + 1e-6; });
  ASSERT_FALSE(inspect_mesh(open).watertight);
  EXPECT_GT(mesh_center_of_mass(open).z(), 0.005) << "the open shell's centre of mass is off (measured 7.5 mm)";
  const HoleRepair r = close_holes(open);
  EXPECT_EQ(r.holes_closed, 1);
  EXPECT_EQ(r.open_edges_left, 0);
  const MeshReport rep = inspect_mesh(open);
  EXPECT_TRUE(rep.watertight);
  EXPECT_NEAR(rep.volume, kBox.prod(), 1e-9) << "outward winding kept";
  EXPECT_LT(rep.center_of_mass.norm(), 1e-6);
  EXPECT_EQ(solid_cells(open, kBox), solid_cells(box, kBox));
  const auto poses = compute_resting_poses(open), truth = compute_resting_poses(box);
  ASSERT_EQ(poses.size(), truth.size());
  for (size_t i = 0; i < poses.size(); ++i) EXPECT_NEAR(poses[i].probability, truth[i].probability, 1e-6);
  // A closed mesh is left as it was.
  TriangleMesh closed = box;
  EXPECT_EQ(close_holes(closed).holes_closed, 0);
  EXPECT_EQ(closed.num_triangles(), box.num_triangles());
  EXPECT_EQ(closed.num_vertices(), box.num_vertices());
}

// A patch missing around an edge of the box (the +x face and the strips of the ±y faces beside
// it): every column through it has an odd number of crossings on all three axes, so the solid
// grid loses cells there; closed, the loss is less than half (the fan cuts the corner).
TEST(MeshRepair, PatchAroundAnEdgeLosesLessOfTheSolidOnceClosed) {
  const TriangleMesh box = make_box(kBox);
  const int truth = solid_cells(box, kBox);
  TriangleMesh holed = without(box, [](const Eigen::Vector3d& c) { return c.x() > 0.018 && std::abs(c.z()) < 0.03; });
  const int before = solid_cells(holed, kBox);
  EXPECT_LT(before, truth * 0.95) << "measured 7306 of 8320 cells";
  const HoleRepair r = close_holes(holed);
  EXPECT_GE(r.holes_closed, 1);
  EXPECT_EQ(r.open_edges_left, 0);
  EXPECT_TRUE(inspect_mesh(holed).watertight) << inspect_mesh(holed).str();
  const int after = solid_cells(holed, kBox);
  EXPECT_LT(std::abs(after - truth), std::abs(before - truth) / 2) << before << " -> " << after << " of " << truth;
  EXPECT_EQ(compute_resting_poses(holed).size(), compute_resting_poses(box).size());
}

// A fin (one triangle inside the box on an edge of its surface: that edge is used by three
// triangles) is left as it is: the solid grid and the resting poses stay the box's.
TEST(MeshRepair, NonManifoldFinIsTolerated) {
  TriangleMesh m = make_box(kBox, 2);
  const int truth = solid_cells(m, kBox);
  const Eigen::Vector3i t0 = m.triangles[0];
  m.vertices.push_back(m.vertices[t0[0]] + 0.3 * (m.vertices[t0[2]] - m.vertices[t0[0]]));
  m.vertices.back() -= 0.01 * triangle_normal(m, 0);  // inside the box: the hull stays the box's
  m.triangles.emplace_back(t0[0], t0[1], m.num_vertices() - 1);
  const MeshReport rep = inspect_mesh(m);
  ASSERT_GT(rep.nonmanifold_edges, 0);
  const HoleRepair r = close_holes(m);
  EXPECT_EQ(r.holes_closed, 0);
  EXPECT_NEAR(solid_cells(m, kBox), truth, 0.01 * truth);
  EXPECT_EQ(compute_resting_poses(m).size(), 6u);
}

// The job's loading closes a scan's holes before the renderer, the resting poses and the simulator
// see it.
TEST_F(RealMeshFiles, ScanWithHoleIsClosedWhenLoaded) {
  const TriangleMesh box = make_box(kBox);
  const double zmin = box.bounds().min().z();
  const std::string path = (dir_ / "open_box.obj").string();
  save_obj(without(box, [&](const Eigen::Vector3d& c) { return c.z() < zmin + 1e-6; }), path);
  const std::vector<SceneObject> objects = load(path);
  const SceneObject& o = objects[0];
  EXPECT_EQ(o.repair.holes_closed, 1);
  EXPECT_TRUE(inspect_mesh(o.mesh).watertight);
  EXPECT_NEAR(o.sim.volume, kBox.prod(), 1e-9);
  EXPECT_EQ(o.sampler->resting_poses().size(), 6u);
}

// A file in millimetres read as metres is refused with the file and the fix named; with the
// scale of `units: mm` it loads at its size in metres.
TEST_F(RealMeshFiles, MillimetreFileIsRefusedNamingFileAndFix) {
  TriangleMesh mm = make_box(kBox * 1000.0);
  const std::string path = (dir_ / "box_mm.obj").string();
  save_obj(mm, path);
  const std::string msg = test::error_message_of([&] { load(path); });
  EXPECT_NE(msg.find("test: mesh '" + path + "' is 100 m across at scale 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("more than 2 m suggests a file in millimetres"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'units: mm' (or 'scale: 0.001')"), std::string::npos) << msg;
  const std::vector<SceneObject> objects = load(path, 0.001);
  EXPECT_NEAR(objects[0].mesh.bounds().sizes().maxCoeff(), 0.1, 1e-9);
  // 2 m exactly is still metres.
  save_obj(make_box(Eigen::Vector3d(2.0, 0.1, 0.1), 1), path);
  EXPECT_NO_THROW(load(path));
}

// The narrowest resting width: a box's smallest extent, a cylinder's diameter (its 48-gon's width,
// between 2r cos(π/48) and 2r), and for a flat plate standing on its edge the plate's thickness.
TEST(HandFit, NarrowestRestingWidth) {
  const TriangleMesh box = make_box(kBox);
  EXPECT_NEAR(narrowest_resting_width(box, compute_resting_poses(box)), 0.06, 1e-9);
  const TriangleMesh cyl = make_cylinder(0.035, 0.1, 48, 8);
  const double w = narrowest_resting_width(cyl, compute_resting_poses(cyl));
  EXPECT_GE(w, 0.07 * std::cos(3.14159265358979 / 48) - 1e-9);
  EXPECT_LE(w, 0.07 + 1e-9);
  const TriangleMesh plate = make_box(Eigen::Vector3d(0.5, 0.4, 0.02), 2);
  EXPECT_NEAR(narrowest_resting_width(plate, compute_resting_poses(plate)), 0.02, 1e-9);
}
