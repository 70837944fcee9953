// Benchmarks of the two judges: labelled grasp attempts per second. BM_SimulateGrasp: the
// quasi-static simulator, the data-collection loop's inner cost. BM_PhysicsJudge: the MuJoCo
// physics judge on the same attempts (settle, placement, closing, lift, shake; the compiled
// scenes are made once, outside the timing). Heuristic-planner preshapes (side and overhead, the hand YAML's tuning) on
// 8 built-in primitives resting on the table, simulated in parallel over OpenMP threads (the whole attempt: placement
// check, closing, contacts, lift test, Ferrari–Canny ε). Items = attempts.
//
//   OMP_NUM_THREADS=2 build/bin/voxgrasp_bench --benchmark_filter='SimulateGrasp|PhysicsJudge'
#include <benchmark/benchmark.h>

#include <omp.h>
#include "tools/bench/bench_scenes.h"

#include <cstdlib>
#include <string>
#include <vector>

#include "core/random.h"
#include "data/geometry/primitives.h"
#include "data/hand/heuristic_planner.h"
#include "data/perception/object_frame.h"
#include "data/render/scene.h"
#include "data/sim/grasp_simulator.h"
#include "data/sim/physics_judge.h"
#include "data/sim/physics_object.h"

namespace {

using namespace voxgrasp;

using bench::source_dir;

struct Attempt {
  int object;
  Eigen::Isometry3d world_from_palm;
  Eigen::VectorXd joints;
};

struct Fixture {
  std::shared_ptr<const HandModel> hand;
  std::vector<SimObject> objects;
  std::vector<PhysicsObject> bodies;  // the same objects for MuJoCo
  std::vector<Eigen::Isometry3d> poses;
  std::vector<Attempt> attempts;

  Fixture() {
    const std::string yaml = source_dir() + "/configs/hands/allegro.yaml";
    hand = HandModel::load(yaml);
    HeuristicPlanner planner(hand, load_heuristic_planner_options(yaml, *hand));
    std::vector<TriangleMesh> meshes = generate_primitives(8, 5);
    for (size_t m = 0; m < meshes.size(); ++m) {
      objects.push_back(make_sim_object(meshes[m]));
      bodies.push_back(make_physics_object(meshes[m]));
      Eigen::Isometry3d pose = compute_resting_poses(meshes[m]).front().table_from_object;
      poses.push_back(pose);
      std::vector<Eigen::Vector3d> pts;
      for (const auto& v : meshes[m].vertices) pts.push_back(pose * v);
      ObjectFrame frame = compute_object_frame(pts, TablePlane());
      for (int k = 0; k < 32; ++k) {
        Rng rng = Rng::stream(99, m * 100 + k);
        GraspConfig g = planner.to_config(planner.sample(frame.size, rng, k % 2));
        attempts.push_back({static_cast<int>(m), frame.camera_from_object * g.object_from_palm, g.joints});
      }
    }
  }
};

void BM_SimulateGrasp(benchmark::State& state) {
  static Fixture f;
  GraspSimulator sim(f.hand, SimulatorOptions());
  const int n = static_cast<int>(f.attempts.size());
  std::vector<int> held(n);
  for (auto _ : state) {
#pragma omp parallel for schedule(dynamic, 4)
    for (int i = 0; i < n; ++i) {
      const Attempt& a = f.attempts[i];
      held[i] = static_cast<bool>(sim.simulate(f.objects[a.object], f.poses[a.object], a.world_from_palm, a.joints));
    }
    benchmark::DoNotOptimize(held.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
  int h = 0;
  for (int v : held) h += v;
  state.counters["held_fraction"] = double(h) / n;
  state.counters["threads"] = omp_get_max_threads();
}
BENCHMARK(BM_SimulateGrasp)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PhysicsJudge(benchmark::State& state) {
  static Fixture f;
  PhysicsJudge judge(f.hand, PhysicsOptions());
  std::vector<std::shared_ptr<const PhysicsScene>> scenes;
  for (const PhysicsObject& b : f.bodies) scenes.push_back(judge.prepare(b));
  const int n = static_cast<int>(f.attempts.size());
  std::vector<int> held(n);
  std::vector<double> simulated(n);
  for (auto _ : state) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int i = 0; i < n; ++i) {
      const Attempt& a = f.attempts[i];
      const PhysicsResult r = judge.judge(*scenes[a.object], f.poses[a.object], a.world_from_palm, a.joints);
      held[i] = static_cast<bool>(r);
      simulated[i] = r.sim_time;
    }
    benchmark::DoNotOptimize(held.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
  int h = 0;
  double seconds = 0.0;
  for (int i = 0; i < n; ++i) {
    h += held[i];
    seconds += simulated[i];
  }
  state.counters["held_fraction"] = double(h) / n;
  state.counters["simulated_s_per_grasp"] = seconds / n;
  state.counters["threads"] = omp_get_max_threads();
}
BENCHMARK(BM_PhysicsJudge)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
