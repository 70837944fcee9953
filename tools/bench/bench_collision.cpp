// The hand shapes' proximity queries, own (CollisionMesh) against FCL (FclCollisionMesh): one
// query per iteration, so the time is per query. The queries are those of the comparison test
// (sample_shape_queries: the Allegro hand's boxes or spheres, random orientations, gaps of
// −5..0, 0..2 and 2..20 mm from a random surface point, one third each) on the YCB scan
// 022_windex_bottle (16k triangles), or on a generated 16 × 10 × 12 cm box when the scan is absent.
//
// Distance args: 0 = own with the simulator's 2 mm cut-off (what the closing loop asks),
// 1 = own with a 5 cm cut-off (every query's distance, as FCL gives), 2 = FCL with GJK tolerance
// 1e-12 (the setting that agrees with the exact distance), 3 = FCL's default tolerance 1e-6.
// Collision args: 0 = own, 1 = FCL.
//
//   build/bin/voxgrasp_bench --benchmark_filter='BM_Collision'
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "data/geometry/primitives.h"
#include "data/hand/fcl_collision.h"
#include "data/hand/hand_collision.h"
#include "data/hand/hand_model.h"
#include "data/hand/shape_queries.h"
#include "data/render/mesh_file.h"
#include "tools/bench/bench_scenes.h"

namespace {

using namespace voxgrasp;

struct CollisionFixture {
  TriangleMesh mesh;
  std::unique_ptr<CollisionMesh> own;
  std::unique_ptr<FclCollisionMesh> fcl_exact, fcl_default;
  std::vector<ShapeQuery> boxes, spheres;

  CollisionFixture() {
    const std::string path = "/work/shared/meshes/ycb/022_windex_bottle.ply";
    mesh = std::filesystem::exists(path) ? load_mesh(path) : make_box(Eigen::Vector3d(0.16, 0.10, 0.12));
    own = std::make_unique<CollisionMesh>(mesh);
    fcl_exact = std::make_unique<FclCollisionMesh>(mesh, FclSolver::kLibccd, 1e-12);
    fcl_default = std::make_unique<FclCollisionMesh>(mesh, FclSolver::kLibccd, 1e-6);
    const auto hand = HandModel::load(bench::source_dir() + "/configs/hands/allegro.yaml");
    for (const ShapeQuery& q : sample_shape_queries(mesh, hand->shapes(), 6000, 24))
      (q.shape.kind == HandShape::Kind::kSphere ? spheres : boxes).push_back(q);
  }
};

CollisionFixture& fixture() {
  static CollisionFixture f;
  return f;
}

void run_distance(benchmark::State& state, const std::vector<ShapeQuery>& queries) {
  CollisionFixture& f = fixture();
  const int variant = static_cast<int>(state.range(0));
  size_t i = 0;
  for (auto _ : state) {
    const ShapeQuery& q = queries[i];
    i = i + 1 == queries.size() ? 0 : i + 1;
    if (variant <= 1) {
      SurfacePoint sp = shape_distance(*f.own, q.shape, q.mesh_from_shape, variant == 0 ? 0.002 : 0.05);
      benchmark::DoNotOptimize(sp);
    } else {
      FclDistance d = (variant == 2 ? f.fcl_exact : f.fcl_default)->shape_distance(q.shape, q.mesh_from_shape);
      benchmark::DoNotOptimize(d);
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(f.mesh.name.substr(f.mesh.name.find_last_of('/') + 1));
}

void run_collide(benchmark::State& state, const std::vector<ShapeQuery>& queries) {
  CollisionFixture& f = fixture();
  const bool use_fcl = state.range(0) != 0;
  size_t i = 0;
  for (auto _ : state) {
    const ShapeQuery& q = queries[i];
    i = i + 1 == queries.size() ? 0 : i + 1;
    bool hit = use_fcl ? f.fcl_exact->shape_intersects_surface(q.shape, q.mesh_from_shape)
                       : shape_intersects_surface(*f.own, q.shape, q.mesh_from_shape);
    benchmark::DoNotOptimize(hit);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(f.mesh.name.substr(f.mesh.name.find_last_of('/') + 1));
}

void BM_CollisionBoxDistance(benchmark::State& state) { run_distance(state, fixture().boxes); }
BENCHMARK(BM_CollisionBoxDistance)->ArgName("impl")->DenseRange(0, 3)->Unit(benchmark::kNanosecond);

void BM_CollisionSphereDistance(benchmark::State& state) { run_distance(state, fixture().spheres); }
BENCHMARK(BM_CollisionSphereDistance)->ArgName("impl")->DenseRange(0, 3)->Unit(benchmark::kNanosecond);

void BM_CollisionBoxCollide(benchmark::State& state) { run_collide(state, fixture().boxes); }
BENCHMARK(BM_CollisionBoxCollide)->ArgName("fcl")->DenseRange(0, 1)->Unit(benchmark::kNanosecond);

void BM_CollisionSphereCollide(benchmark::State& state) { run_collide(state, fixture().spheres); }
BENCHMARK(BM_CollisionSphereCollide)->ArgName("fcl")->DenseRange(0, 1)->Unit(benchmark::kNanosecond);

}  // namespace
