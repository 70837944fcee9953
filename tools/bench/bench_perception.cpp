// Benchmark of data/perception: one noisy 512x424 depth image of a box on the table → table,
// clusters, object frame → 32³ partial grid (perceive_and_voxelize). Target ≤ 10 ms with 2
// threads.
//   BM_PerceiveAndVoxelize           the default options (what datagen and planning run);
//   BM_PerceiveMethods/plane/cluster every implementation: plane 0 = our RANSAC, 1 = PCL's
//                                    SACSegmentation; cluster 0 = our hash grid, 1 = PCL's
//                                    EuclideanClusterExtraction + StatisticalOutlierRemoval;
//   BM_PerceiveNoPose                the default options without a camera pose (plain plane model);
//   BM_PerceiveRealCapture           a real Kinect-class capture (640x480, tests/data/real_depth:
//                                    laptop and box on a floor) through plan's scene perception:
//                                    filters, supporting plane, objects and verdicts, the default
//                                    choice (the box), its points and frame, its 32³ grid
//                                    (data/perception/scene_perception.h). Target <= 20 ms, 2 threads;
//   BM_ClusterStep/method/step       steps 5 and 6 alone on the scene's downsampled points above
//                                    the table: method 0 = grid, 1 = PCL; step 0 = Euclidean
//                                    clusters, 1 = statistical outlier removal.
//
//   OMP_NUM_THREADS=2 build/bin/voxgrasp_bench --benchmark_filter='Perceive|ClusterStep'
//       --benchmark_min_time=1 --benchmark_repetitions=5   (one line)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/random.h"
#include "data/geometry/primitives.h"
#include "data/geometry/voxelize.h"
#include "data/perception/pcl_backend.h"
#include "data/perception/perception.h"
#include "data/perception/point_clusters.h"
#include "data/perception/scene_perception.h"
#include "data/render/camera.h"
#include "data/render/renderer.h"
#include "data/render/sensor_noise.h"
#include "tools/bench/bench_scenes.h"

namespace {

using namespace voxgrasp;

using bench::box_scene;
using bench::BoxScene;

void run_perceive_and_voxelize(benchmark::State& state, const PerceptionOptions& opts) {
  const BoxScene& s = box_scene();
  PerceptionResult r;
  for (auto _ : state) {
    VoxelGrid g = perceive_and_voxelize(s.depth, s.camera, opts, &r);
    benchmark::DoNotOptimize(g.cells.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["object_points"] = static_cast<double>(r.object_points.size());
  state.counters["readings"] = r.valid_pixels;
  state.counters["downsampled"] = r.downsampled;
  state.counters["cluster_points"] = r.cluster_points;
}

void BM_PerceiveAndVoxelize(benchmark::State& state) { run_perceive_and_voxelize(state, PerceptionOptions{}); }
BENCHMARK(BM_PerceiveAndVoxelize)->Unit(benchmark::kMillisecond);

void BM_PerceiveMethods(benchmark::State& state) {
  PerceptionOptions opts;
  opts.plane_method = state.range(0) ? PlaneMethod::kPcl : PlaneMethod::kRansac;
  opts.cluster_method = state.range(1) ? ClusterMethod::kPcl : ClusterMethod::kGrid;
  state.SetLabel(std::string("plane ") + plane_method_name(opts.plane_method) + ", cluster " +
                 cluster_method_name(opts.cluster_method));
  run_perceive_and_voxelize(state, opts);
}
BENCHMARK(BM_PerceiveMethods)
    ->ArgNames({"plane", "cluster"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

// The scene's points above the perceived table, downsampled at the default 4 mm leaf (leaf
// centroids, as perception does before clustering).
const std::vector<Eigen::Vector3d>& downsampled_above_table() {
  static const std::vector<Eigen::Vector3d> cloud = [] {
    const BoxScene& s = box_scene();
    const PerceptionOptions o;
    const PerceptionResult r = perceive(s.depth, s.camera, o);
    const auto& K = s.camera.intrinsics;
    std::unordered_map<std::uint64_t, int> index;
    std::vector<Eigen::Vector3d> sum;
    std::vector<int> count;
    const auto key = [&](double c) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(c / o.voxel_leaf)) + (1 << 20)) & 0x1FFFFF;
    };
    for (int v = 0; v < s.depth.height; ++v)
      for (int u = 0; u < s.depth.width; ++u) {
        const double z = s.depth.at(u, v);
        if (z < o.min_depth || z > o.max_depth) continue;
        const Eigen::Vector3d p((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z);
        const double h = r.table.height(p);
        if (h <= o.above_table_margin || h > o.max_object_height) continue;
        const auto [it, inserted] =
            index.emplace((key(p.x()) << 42) | (key(p.y()) << 21) | key(p.z()), static_cast<int>(sum.size()));
        if (inserted) sum.push_back(Eigen::Vector3d::Zero()), count.push_back(0);
        sum[static_cast<size_t>(it->second)] += p;
        ++count[static_cast<size_t>(it->second)];
      }
    for (size_t i = 0; i < sum.size(); ++i) sum[i] /= count[i];
    return sum;
  }();
  return cloud;
}

void BM_ClusterStep(benchmark::State& state) {
  const std::vector<Eigen::Vector3d>& cloud = downsampled_above_table();
  const PerceptionOptions o;
  const bool pcl = state.range(0) != 0, sor = state.range(1) != 0;
  const double cell = 0.9 * o.voxel_leaf * std::sqrt(o.outlier_mean_k / M_PI);  // as perception.cpp
  state.SetLabel(std::string(pcl ? "pcl " : "grid ") + (sor ? "outlier removal" : "clusters"));
  for (auto _ : state) {
    if (sor) {
      auto kept = pcl ? pcl_backend::statistical_inliers(cloud, o.outlier_mean_k, o.outlier_stddev)
                      : statistical_inliers(cloud, o.outlier_mean_k, o.outlier_stddev, cell);
      benchmark::DoNotOptimize(kept.data());
    } else {
      auto c = pcl ? pcl_backend::euclidean_clusters(cloud, o.cluster_tolerance, o.min_cluster_size, o.max_cluster_size)
                   : euclidean_clusters(cloud, o.cluster_tolerance, o.min_cluster_size, o.max_cluster_size);
      benchmark::DoNotOptimize(c.data());
    }
  }
  state.counters["points"] = static_cast<double>(cloud.size());
}
BENCHMARK(BM_ClusterStep)
    ->ArgNames({"method", "step"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

void BM_PerceiveRealCapture(benchmark::State& state) {
  const std::string dir = bench::source_dir() + "/tests/data/real_depth/";
  const Camera cam = load_camera_yaml(dir + "laptop_box_floor_camera.yaml");
  const DepthImage depth = read_depth(dir + "laptop_box_floor_depth.png");
  const SceneOptions opts;
  int objects = 0, points = 0;
  for (auto _ : state) {
    const ScenePerception scene = perceive_scene(depth, cam, opts);
    const PerceptionResult r = object_perception(scene, choose_object(scene, ObjectQuery{}), opts);
    VoxelGrid g = voxelize_points(object_points_in_object_frame(r), r.size);
    benchmark::DoNotOptimize(g.cells.data());
    objects = static_cast<int>(scene.objects.size());
    points = static_cast<int>(r.object_points.size());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["objects"] = objects;
  state.counters["object_points"] = points;
}
BENCHMARK(BM_PerceiveRealCapture)->Unit(benchmark::kMillisecond);

void BM_PerceiveNoPose(benchmark::State& state) {
  const BoxScene& s = box_scene();
  Camera cam = s.camera;
  cam.has_pose = false;  // plain SACMODEL_PLANE, as for a user's image without a camera pose
  for (auto _ : state) {
    PerceptionResult r = perceive(s.depth, cam);
    benchmark::DoNotOptimize(r.size.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PerceiveNoPose)->Unit(benchmark::kMillisecond);

}  // namespace
