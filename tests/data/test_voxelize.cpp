// Voxelization: exact boxes, solid volumes, partial-in-full consistency, exports.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "data/geometry/primitives.h"
#include "data/geometry/voxelize.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
#include "data/render/mesh_file.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"

namespace fs = std::filesystem;
using namespace voxgrasp;

TEST(VoxelMapping, CentresTheBoxInTheCentral26Cells) {
  const VoxelMapping m = VoxelMapping::from_size(Eigen::Vector3d(0.26, 0.1, 0.05));
  EXPECT_DOUBLE_EQ(m.voxel_size, 0.01);
  EXPECT_EQ(m.cell_of(Eigen::Vector3d(-0.1299, 0, 0)).x(), 3);
  EXPECT_EQ(m.cell_of(Eigen::Vector3d(0.1299, 0, 0)).x(), 28);
  EXPECT_EQ(m.cell_of(Eigen::Vector3d(0.0001, 0.0001, -0.0001)), Eigen::Vector3i(16, 16, 15));
  EXPECT_TRUE(m.center_of(16, 16, 16).isApprox(Eigen::Vector3d::Constant(0.005)));
  EXPECT_THROW(VoxelMapping::from_size(Eigen::Vector3d(0.1, 0, 0.1)), Error);
}

TEST(Voxelize, BoxFillsExactlyTheExpectedCells) {
  const Eigen::Vector3d size(0.26, 0.12, 0.06);  // voxel 1 cm; faces between cell centres
  const TriangleMesh box = make_box(size, 3);
  const VoxelGrid g = voxelize_mesh_solid(box, Eigen::Isometry3d::Identity(), size);
  int wrong = 0;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j)
      for (int k = 0; k < 32; ++k) {
        const bool expected = i >= 3 && i <= 28 && j >= 10 && j <= 21 && k >= 13 && k <= 18;
        wrong += g.at(i, j, k) != expected;
      }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(g.count(), 26 * 12 * 6);
  // object_from_mesh shifts the solid: +1 voxel along y, -2 along z.
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(0, 0.01, -0.02);
  const VoxelGrid s = voxelize_mesh_solid(box, shift, size);
  EXPECT_EQ(s.count(), 26 * 12 * 6);
  EXPECT_EQ(s.at(3, 11, 11), 1);
  EXPECT_EQ(s.at(3, 10, 11), 0);
  EXPECT_EQ(s.at(3, 22, 16), 1);
  // Points on the surface mark boundary cells only.
  std::vector<Eigen::Vector3d> pts = {{0.0, 0.0, 0.0299}, {0.1295, 0.0, 0.0}, {0.5, 0.5, 0.5}};
  const VoxelGrid p = voxelize_points(pts, size);
  EXPECT_EQ(p.count(), 2) << "the point outside the grid is ignored";
  EXPECT_EQ(p.at(16, 16, 18), 1);
  EXPECT_EQ(p.at(28, 16, 16), 1);
}

TEST(Voxelize, SolidVolumesOfSphereAndCylinderWithin5Percent) {
  {
    const double r = 0.05;
    const TriangleMesh m = make_sphere(r, 96, 48);
    const Eigen::Vector3d size = Eigen::Vector3d::Constant(2 * r);
    const VoxelGrid g = voxelize_mesh_solid(m, Eigen::Isometry3d::Identity(), size);
    const double s = VoxelMapping::from_size(size).voxel_size;
    const double vol = g.count() * s * s * s, truth = 4.0 / 3.0 * M_PI * r * r * r;
    EXPECT_NEAR(vol, truth, 0.05 * truth);
    RecordProperty("sphere_volume_ratio", std::to_string(vol / truth));
  }
  {
    const double r = 0.03, h = 0.14;
    const TriangleMesh m = make_cylinder(r, h, 96, 4);
    const Eigen::Vector3d size(2 * r, 2 * r, h);
    // Rotated 90 deg about x: the cylinder's axis along object y.
    Eigen::Isometry3d rot = Eigen::Isometry3d::Identity();
    rot.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d size_rot(2 * r, h, 2 * r);
    for (const auto& [T, sz] :
         {std::make_pair(Eigen::Isometry3d(Eigen::Isometry3d::Identity()), size), std::make_pair(rot, size_rot)}) {
      const VoxelGrid g = voxelize_mesh_solid(m, T, sz);
      const double s = VoxelMapping::from_size(sz).voxel_size;
      const double vol = g.count() * s * s * s, truth = M_PI * r * r * h;
      EXPECT_NEAR(vol, truth, 0.05 * truth);
    }
  }
}

TEST(Voxelize, SmallHoleInMeshStillGivesSolid) {
  TriangleMesh m = make_sphere(0.05, 64, 32);
  const Eigen::Vector3d size = Eigen::Vector3d::Constant(0.1);
  const int full = voxelize_mesh_solid(m, Eigen::Isometry3d::Identity(), size).count();
  // Punch a hole: remove a few triangles near the equator.
  for (int i = 0; i < 6; ++i) m.triangles.erase(m.triangles.begin() + 64 * 15);
  ASSERT_FALSE(inspect_mesh(m).watertight);
  const int holed = voxelize_mesh_solid(m, Eigen::Isometry3d::Identity(), size).count();
  EXPECT_NEAR(holed, full, 0.01 * full);
}

TEST(Voxelize, PartialViewIsInsideDilatedFullGrid) {
  auto meshes = generate_primitives(5, 21);
  meshes.push_back(make_box(Eigen::Vector3d(0.2, 0.08, 0.05), 4));
  for (size_t mi = 0; mi < meshes.size(); ++mi) {
    const TriangleMesh& mesh = meshes[mi];
    DepthRenderer renderer(mesh);
    SceneSamplerOptions so;
    so.random_orientation = mi % 2 == 1;
    SceneSampler sampler(mesh, so);
    Rng rng(100 + mi);
    const Scene scene = sampler.sample(rng);
    const RenderOutput out = renderer.render_full(scene.camera, scene.world_from_object);
    std::vector<int> px;
    const auto pts_cam = backproject_depth(out.depth, scene.camera.intrinsics, &px);
    const Eigen::Isometry3d object_from_camera = scene.world_from_object.inverse() * scene.camera.world_from_camera;
    std::vector<Eigen::Vector3d> pts;
    for (size_t j = 0; j < pts_cam.size(); ++j)
      if (out.labels[px[j]] == std::uint8_t(PixelLabel::kObject)) pts.push_back(object_from_camera * pts_cam[j]);
    ASSERT_GT(pts.size(), 200u) << mesh.name;
    const Eigen::Vector3d size = mesh.bounds().sizes();
    const VoxelGrid partial = voxelize_points(pts, size);
    const VoxelGrid full = voxelize_mesh_solid(mesh, Eigen::Isometry3d::Identity(), size);
    const VoxelGrid dilated = dilate(full, 1);
    int outside = 0;
    for (int i = 0; i < VoxelGrid::kCells; ++i) outside += partial.cells[i] && !dilated.cells[i];
    EXPECT_EQ(outside, 0) << mesh.name;
    EXPECT_GT(partial.count(), 20) << mesh.name;
    EXPECT_LT(partial.count(), full.count() + 1) << mesh.name;
  }
}

TEST(VoxelExport, PlyAndPng) {
  const fs::path dir = fs::temp_directory_path() / ("voxgrasp_vox_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const TriangleMesh m = make_cylinder(0.03, 0.1, 32, 2);
  const Eigen::Vector3d size(0.06, 0.06, 0.1);
  const VoxelGrid g = voxelize_mesh_solid(m, Eigen::Isometry3d::Identity(), size);
  write_voxel_ply(g, (dir / "g.ply").string(), VoxelMapping::from_size(size).voxel_size);
  const TriangleMesh back = load_mesh((dir / "g.ply").string());
  EXPECT_EQ(back.num_triangles(), 12 * g.count());
  EXPECT_NEAR(mesh_volume(back), g.count() * std::pow(VoxelMapping::from_size(size).voxel_size, 3), 1e-9);
  write_voxel_png(g, (dir / "g.png").string());
  const cv::Mat img = cv::imread((dir / "g.png").string());
  ASSERT_FALSE(img.empty());
  EXPECT_GT(img.cols, 3 * 32 * 6);
  EXPECT_THROW(write_voxel_png(g, (dir / "no_such_dir" / "x.png").string()), Error);
  const VoxelGrid d = dilate(g, 1);
  EXPECT_GT(d.count(), g.count());
  fs::remove_all(dir);
}
