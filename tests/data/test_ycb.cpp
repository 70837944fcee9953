// Real YCB scans (skipped when absent): every mesh loads in metres, renders and voxelizes. The
// folder is $VOXGRASP_YCB_DIR, else shared/meshes/ycb beside or inside the source tree, else
// /work/shared/meshes/ycb.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/geometry/voxelize.h"
#include "data/render/mesh_file.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"

namespace fs = std::filesystem;
using namespace voxgrasp;

namespace {

std::string ycb_dir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("VOXGRASP_YCB_DIR")) candidates.emplace_back(env);
  candidates.push_back(fs::path(VOXGRASP_SOURCE_DIR) / "shared" / "meshes" / "ycb");
  candidates.push_back(fs::path(VOXGRASP_SOURCE_DIR).parent_path() / "shared" / "meshes" / "ycb");
  candidates.push_back("/work/shared/meshes/ycb");
  for (const auto& c : candidates)
    if (fs::is_directory(c)) return c.string();
  return candidates.back().string();
}

}  // namespace

TEST(Ycb, EveryMeshLoadsRendersAndVoxelizes) {
  const std::string kYcbDir = ycb_dir();
  if (!fs::is_directory(kYcbDir)) GTEST_SKIP() << "YCB meshes not found (set VOXGRASP_YCB_DIR); tried " << kYcbDir;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kYcbDir))
    if (e.path().extension() == ".ply") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) GTEST_SKIP() << "no .ply files in " << kYcbDir;
  int watertight = 0;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const TriangleMesh mesh = load_mesh(f.string());
    const MeshReport r = inspect_mesh(mesh);
    watertight += r.watertight;
    // Units: YCB scans are stored in metres (household objects 1 cm .. 50 cm).
    const Eigen::Vector3d ext = r.bounds.sizes();
    EXPECT_GT(ext.maxCoeff(), 0.02);
    EXPECT_LT(ext.maxCoeff(), 0.6);
    EXPECT_GT(r.volume, 0) << r.str();
    // Render one resting view.
    DepthRenderer renderer(mesh);
    SceneSampler sampler(mesh);
    Rng rng(1);
    const Scene scene = sampler.sample(rng);
    const RenderOutput out = renderer.render_full(scene.camera, scene.world_from_object);
    int object_px = 0;
    for (auto l : out.labels) object_px += l == std::uint8_t(PixelLabel::kObject);
    EXPECT_GT(object_px, 100);
    // Solid voxels in the mesh's own bounding-box frame.
    Eigen::Isometry3d centre = Eigen::Isometry3d::Identity();
    centre.translation() = -r.bounds.center();
    const VoxelGrid g = voxelize_mesh_solid(mesh, centre, ext);
    const double s = VoxelMapping::from_size(ext).voxel_size;
    const double vox_volume = g.count() * s * s * s;
    EXPECT_NEAR(vox_volume, r.volume, 0.25 * r.volume) << r.str();
    std::printf("  %-32s %6d tris  %s  extent %.3f x %.3f x %.3f m  vol %.1f cm3 (voxels %.1f)  %zu rest poses\n",
                f.filename().c_str(), r.triangles, r.watertight ? "closed" : "open  ", ext.x(), ext.y(), ext.z(),
                r.volume * 1e6, vox_volume * 1e6, sampler.resting_poses().size());
  }
  std::printf("  %d of %zu meshes watertight\n", watertight, files.size());
}
