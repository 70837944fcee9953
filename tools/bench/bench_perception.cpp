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
#include "tools/bench/bench_scenes.h"
#include "data/sensor_noise.h"

namespace {

using namespace voxgrasp;

using bench::box_scene;
using bench::BoxScene;

void BM_PerceiveAndVoxelize(benchmark::State& state) {
  const BoxScene& s = box_scene();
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
