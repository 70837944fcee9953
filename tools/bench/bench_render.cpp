// Benchmarks of the geometry path: noise-free depth renders (512x424, one object on the table),
// sensor noise, solid voxelization. Scenes cycle through 16 sampled poses so the object's screen
// size varies as in data generation. Items = depth images (or grids).
//
//   OMP_NUM_THREADS=2 build/bin/voxgrasp_bench --benchmark_filter='Render|Noise|Voxelize'
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "core/random.h"
#include "data/geometry/mesh.h"
#include "data/geometry/primitives.h"
#include "data/geometry/voxelize.h"
#include "data/render/mesh_file.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/render/sensor_noise.h"

namespace {

using namespace voxgrasp;

// A YCB-sized superquadric (~10 x 8 x 14 cm, 48 x 24 tessellation: 2256 triangles).
TriangleMesh bench_mesh() { return make_superquadric(Eigen::Vector3d(0.05, 0.04, 0.07), 0.6, 0.8, 48, 24); }

std::vector<Scene> bench_scenes(const TriangleMesh& mesh) {
  SceneSampler sampler(mesh);
  Rng rng(2024);
  std::vector<Scene> scenes;
  for (int i = 0; i < 16; ++i) scenes.push_back(sampler.sample(rng));
  return scenes;
}

void run_render(benchmark::State& state, const TriangleMesh& mesh, bool full, bool packets = true) {
  RenderOptions options;
  options.ray_packets = packets;
  const DepthRenderer renderer(mesh, options);
  const std::vector<Scene> scenes = bench_scenes(mesh);
  size_t i = 0;
  for (auto _ : state) {
    const Scene& s = scenes[i++ % scenes.size()];
    if (full) {
      RenderOutput out = renderer.render_full(s.camera, s.world_from_object);
      benchmark::DoNotOptimize(out.depth.depth.data());
    } else {
      DepthImage d = renderer.render(s.camera, s.world_from_object);
      benchmark::DoNotOptimize(d.depth.data());
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = mesh.num_triangles();
}

// Arg 1: 8-ray packets (rtcIntersect8), arg 0: single rays (rtcIntersect1).
void BM_RenderDepth(benchmark::State& state) { run_render(state, bench_mesh(), false, state.range(0) != 0); }
BENCHMARK(BM_RenderDepth)->ArgName("packets")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderDepthFull(benchmark::State& state) { run_render(state, bench_mesh(), true); }
BENCHMARK(BM_RenderDepthFull)->Unit(benchmark::kMillisecond)->UseRealTime();

// A real scan (16k triangles) when the shared YCB folder is there.
void BM_RenderDepthYcb(benchmark::State& state) {
  const std::string path = "/work/shared/meshes/ycb/022_windex_bottle.ply";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("YCB mesh not found");
    return;
  }
  run_render(state, load_mesh(path), false);
}
BENCHMARK(BM_RenderDepthYcb)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SensorNoise(benchmark::State& state) {
  const TriangleMesh mesh = bench_mesh();
  const DepthRenderer renderer(mesh);
  const Scene s = bench_scenes(mesh)[0];
  const RenderOutput clean = renderer.render_full(s.camera, s.world_from_object);
  SensorNoiseOptions o;
  Rng rng(1);
  for (auto _ : state) {
    DepthImage d = clean.depth;
    apply_sensor_noise(d, s.camera.intrinsics, o, rng, &clean.normals);
    benchmark::DoNotOptimize(d.depth.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SensorNoise)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VoxelizeMeshSolid(benchmark::State& state) {
  const TriangleMesh mesh = bench_mesh();
  const Eigen::Vector3d size = mesh.bounds().sizes();
  for (auto _ : state) {
    VoxelGrid g = voxelize_mesh_solid(mesh, Eigen::Isometry3d::Identity(), size);
    benchmark::DoNotOptimize(g.cells.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VoxelizeMeshSolid)->Unit(benchmark::kMillisecond);

}  // namespace
