// Benchmark of data/perception: one noisy 512x424 depth image of a box on the table → table,
// clusters, object frame → 32³ partial grid (perceive_and_voxelize). Target ≤ 10 ms with 2 threads.
// BM_PerceiveStages splits the time (arg 0: perceive only, 1: perceive + voxelize).
//
//   OMP_NUM_THREADS=2 build/bin/voxgrasp_bench --benchmark_filter=Perceive --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/random.h"
#include "data/camera.h"
#include "data/perception.h"
#include "data/primitives.h"
#include "data/renderer.h"
#include "data/sensor_noise.h"

namespace {

using namespace voxgrasp;

// A 16 x 10 x 12 cm box at yaw 30° seen from 0.7 m at 45° elevation, Kinect-style noise.
struct Scene1 {
  Camera camera;
  DepthImage depth;
  Scene1() {
    const Eigen::Vector3d size(0.16, 0.10, 0.12);
    DepthRenderer renderer(make_box(size));
    const double e = 45 * M_PI / 180, a = 30 * M_PI / 180;
    const Eigen::Vector3d target(0, 0, 0.06);
    camera.world_from_camera = look_at(target + 0.7 * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)), target);
    camera.has_pose = true;
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    world_from_object.linear() = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    world_from_object.translation() = Eigen::Vector3d(0, 0, size.z() / 2);
    RenderOutput out = renderer.render_full(camera, world_from_object);
    Rng rng(1);
    apply_sensor_noise(out.depth, camera.intrinsics, SensorNoiseOptions{}, rng, &out.normals);
    depth = std::move(out.depth);
  }
};

const Scene1& scene() {
  static const Scene1 s;
  return s;
}

void BM_PerceiveAndVoxelize(benchmark::State& state) {
  const Scene1& s = scene();
  PerceptionOptions opts;
  PerceptionResult r;
  for (auto _ : state) {
    VoxelGrid g = perceive_and_voxelize(s.depth, s.camera, opts, &r);
    benchmark::DoNotOptimize(g.cells.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["object_points"] = static_cast<double>(r.object_points.size());
  state.counters["readings"] = r.valid_pixels;
}
BENCHMARK(BM_PerceiveAndVoxelize)->Unit(benchmark::kMillisecond);

void BM_PerceiveNoPose(benchmark::State& state) {
  const Scene1& s = scene();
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
