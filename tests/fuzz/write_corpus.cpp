// Writes the generated seed corpora of the fuzz harnesses with the project's own writers: small
// files, a few KB each, under DIR/<name>/ (scripts/fuzz.sh: build-fuzz/seeds; never tracked):
//   build-fuzz/bin/fuzz_write_corpus build-fuzz/seeds
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Core>
#include <map>
#include <vector>

#include "core/tensor.h"
#include "data/geometry/primitives.h"
#include "data/io/grasp_dataset.h"
#include "data/io/reconstruction_dataset.h"
#include "data/perception/pcd_input.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
#include "nn/checkpoint.h"
#include "nn/gmm.h"

namespace fs = std::filesystem;
using namespace voxgrasp;

namespace {

void write_cameras(const fs::path& dir) {
  fs::create_directories(dir);
  Camera camera;
  camera.intrinsics = {64, 48, 60.0, 61.0, 31.5, 23.5};
  save_camera_yaml(camera, (dir / "no_pose.yaml").string());
  camera.world_from_camera = look_at({0.5, 0.0, 0.6}, {0.0, 0.0, 0.05});
  camera.has_pose = true;
  save_camera_yaml(camera, (dir / "pose.yaml").string());
}

void write_depths(const fs::path& dir) {
  fs::create_directories(dir);
  DepthImage image(8, 6);
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) image.at(u, v) = (u + v) % 5 == 0 ? 0.0f : 0.5f + 0.01f * (u + 8 * v);
  write_depth_png(image, (dir / "small.png").string());
  write_depth_tiff(image, (dir / "small.tiff").string());
}

// A 16 x 12 organized cloud as binary (write_organized_pcd) and as ascii PCD, every 7th point
// NaN (no reading).
void write_pcds(const fs::path& dir) {
  fs::create_directories(dir);
  DepthImage image(16, 12);
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) image.at(u, v) = (u + v) % 7 == 0 ? 0.0f : 0.6f + 0.005f * (u + v);
  const CameraIntrinsics K{16, 12, 20.0, 20.0, 7.5, 5.5};
  write_organized_pcd(image, K, (dir / "binary.pcd").string());
  std::ofstream f(dir / "ascii.pcd");
  f << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
       "COUNT 1 1 1\nWIDTH 16\nHEIGHT 12\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 192\nDATA ascii\n";
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const float z = image.at(u, v);
      if (z <= 0.0f) f << "nan nan nan\n";
      else f << (u - K.cx) * z / K.fx << " " << (v - K.cy) * z / K.fy << " " << z << "\n";
    }
}

// A box of 12 triangles written by save_obj, behind the byte that makes fuzz_mesh name it .obj.
void write_meshes(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path obj = dir / "box.obj.tmp";
  save_obj(make_box({0.1, 0.05, 0.2}, 1), obj.string());
  std::ifstream in(obj, std::ios::binary);
  std::ofstream out(dir / "box_obj", std::ios::binary);
  out << '\0' << in.rdbuf();
  in.close();
  fs::remove(obj);
}

// Three rows of a 4³-grid grasp set (the reader takes any grid size), and one 32³ set of one row.
void write_grasp_sets(const fs::path& dir) {
  fs::create_directories(dir);
  GraspSet set;
  set.grid = 4;
  set.rows = 3;
  set.voxels.assign(3 * 64, 0);
  for (size_t i = 0; i < set.voxels.size(); i += 3) set.voxels[i] = 1;
  set.size = {0.1f, 0.05f, 0.2f, 0.1f, 0.05f, 0.2f, 0.08f, 0.08f, 0.1f};
  for (int i = 0; i < 3 * kGraspConfigDim; ++i) set.config.push_back(0.01f * i);
  set.label = {1, 0, 0};
  set.type = {0, 1, 0};
  set.quality = {0.2f, 0.0f, 0.0f};
  set.object = {0, 0, 1};
  set.outcome = {0, 1, 3};
  set.scene = {0, 0, 3};
  GraspSetMeta meta;
  meta.object_names = {"box", "cylinder"};
  meta.seed = 7;
  meta.views_per_object = 3;
  meta.hand = "allegro_right";
  meta.config_yaml = "views: 3\n";
  write_grasp_set((dir / "grid4.h5").string(), set, meta);
  set.outcome.clear();
  write_grasp_set((dir / "no_outcome.h5").string(), set, meta);
}

void write_reconstruction_set(const fs::path& dir) {
  fs::create_directories(dir);
  ReconstructionMeta meta;
  meta.object_names = {"box"};
  meta.seed = 3;
  meta.views_per_object = 2;
  ReconstructionWriter writer = ReconstructionWriter::create((dir / "two_rows.h5").string(), meta);
  for (int view = 0; view < 2; ++view) {
    ReconstructionItem item;
    for (int i = 10; i < 20; ++i) item.full.at(i, 16, 16 + view) = 1;
    item.partial.at(12, 16, 16) = 1;
    item.size = {0.1f, 0.1f, 0.2f};
    item.view = view;
    writer.append(item);
  }
}

void write_checkpoints(const fs::path& dir) {
  fs::create_directories(dir);
  std::map<std::string, Tensor<float>> tensors{{"fc.weight", Tensor<float>({2, 3}, {1, 2, 3, 4, 5, 6})},
                                               {"fc.bias", Tensor<float>({2}, {0.5f, -0.5f})},
                                               {"norm.running_mean", Tensor<float>({2}, {0.0f, 1.0f})}};
  save_tensors((dir / "tensors.h5").string(), "classifier", "hidden: [2]\n", tensors, {"norm.running_mean"});
  Eigen::VectorXd weights(2);
  weights << 0.25, 0.75;
  Eigen::MatrixXd means(2, 2);
  means << 0, 1, 2, 3;
  save_gmm((dir / "gmm.h5").string(),
           Gmm(weights, means, {Eigen::MatrixXd::Identity(2, 2), 2 * Eigen::MatrixXd::Identity(2, 2)}),
           "components: 2\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SEEDS_DIR   (e.g. build-fuzz/seeds)\n", argv[0]);
    return 2;
  }
  try {
    const fs::path root = argv[1];
    write_cameras(root / "camera");
    write_depths(root / "depth");
    write_meshes(root / "mesh");
    write_pcds(root / "pcd");
    write_grasp_sets(root / "grasps");
    write_reconstruction_set(root / "reconstruction");
    write_checkpoints(root / "checkpoint");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
