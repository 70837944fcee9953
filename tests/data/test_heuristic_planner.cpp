// Heuristic planner: frames and ranges of the sampled preshapes, and the label balance the grasp
// simulator gives them on built-in primitives.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "core/random.h"
#include "data/grasp_simulator.h"
#include "data/heuristic_planner.h"
#include "data/object_frame.h"
#include "data/primitives.h"
#include "data/scene.h"

namespace voxgrasp {
namespace {

const std::string kHandYaml = std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml";

TEST(HeuristicPlanner, SamplesFacePalmAtTheBoxWithinRanges) {
  auto hand = HandModel::load(kHandYaml);
  HeuristicPlannerOptions o = load_heuristic_planner_options(kHandYaml, *hand);
  o.position_noise = 0.0;
  o.orientation_noise = 0.0;
  HeuristicPlanner planner(hand, o);
  const Eigen::Vector3d size(0.06, 0.09, 0.12);
  Rng rng(5);
  for (int i = 0; i < 40; ++i) {
    PlannedGrasp g = planner.sample(size, rng, i % 2);
    ASSERT_EQ(g.theta.size(), 14);
    GraspConfig c = planner.to_config(g);
    const Eigen::Matrix3d R = c.object_from_palm.linear();
    const Eigen::Vector3d normal = R * hand->palm().normal;
    const Eigen::Vector3d centre = c.object_from_palm * hand->palm().center;
    if (g.type == GraspType::kOverhead) {
      EXPECT_NEAR(normal.z(), -1.0, 1e-9);  // facing down
      EXPECT_GT(centre.z(), size.z() / 2 - 0.011);
    } else {
      EXPECT_NEAR(normal.z(), 0.0, 1e-9);   // facing a vertical face, inwards
      EXPECT_LT(normal.dot(centre), 0.0);
      EXPECT_NEAR(std::abs((R * hand->palm().thumb).z()), 1.0, 1e-9);  // thumb up or down
    }
    for (int k = 0; k < 8; ++k) {
      EXPECT_GE(g.theta[6 + k], o.joint_lower[k]);
      EXPECT_LE(g.theta[6 + k], o.joint_upper[k]);
    }
  }
}

TEST(HeuristicPlanner, BadOptionsNameTheProblem) {
  auto hand = HandModel::load(kHandYaml);
  HeuristicPlannerOptions o;
  o.joint_lower = {0.0};
  o.joint_upper = {0.1};
  EXPECT_THROW(HeuristicPlanner(hand, o), Error);
  o = HeuristicPlannerOptions();
  o.overhead_probability = 2.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("overhead_probability"), std::string::npos);
}

struct Tally {
  int total = 0, held = 0;
  std::map<std::string, int> failures;
};

// 20 primitives (seed 7) resting in their most stable pose, 60 attempts each alternating side and
// overhead. The object frame is computed with the perception's own definition
// (compute_object_frame) from all mesh vertices at the true pose, not from a rendered partial
// view (the perception path is exercised elsewhere).
std::array<Tally, 2> label_primitives(const PrimitiveOptions& prim) {
  auto hand = HandModel::load(kHandYaml);
  HeuristicPlanner planner(hand, load_heuristic_planner_options(kHandYaml, *hand));
  GraspSimulator sim(hand, SimulatorOptions());
  std::array<Tally, 2> t;
  std::vector<TriangleMesh> meshes = generate_primitives(20, 7, prim);
  for (size_t m = 0; m < meshes.size(); ++m) {
    SimObject obj = make_sim_object(meshes[m]);
    Eigen::Isometry3d world_from_mesh = compute_resting_poses(meshes[m]).front().table_from_object;
    std::vector<Eigen::Vector3d> pts;
    for (const auto& v : meshes[m].vertices) pts.push_back(world_from_mesh * v);
    ObjectFrame frame = compute_object_frame(pts, TablePlane());
    for (int k = 0; k < 60; ++k) {
      Rng rng = Rng::stream(11, m * 1000 + k);
      PlannedGrasp g = planner.sample(frame.size, rng, k % 2);
      SimulationResult r = sim.simulate(obj, world_from_mesh, frame.camera_from_object, planner.to_config(g));
      Tally& tt = t[k % 2];
      ++tt.total;
      if (r) ++tt.held;
      else ++tt.failures[grasp_outcome_name(r.outcome)];
    }
  }
  return t;
}

std::string describe(const Tally& t) {
  std::string s = std::to_string(t.held) + "/" + std::to_string(t.total) + " held;";
  for (const auto& kv : t.failures) s += " " + kv.first + " " + std::to_string(kv.second);
  return s;
}

// Hand-sized primitives (extents 4–15 cm): the default built-in set (4–25 cm) is mostly wider than
// the Allegro hand spans in both horizontal directions; its rates are printed by the next test.
TEST(HeuristicPlanner, HandSizedPrimitivesGiveBalancedLabels) {
  PrimitiveOptions prim;
  prim.max_extent = 0.15;
  auto t = label_primitives(prim);
  for (int type = 0; type < 2; ++type) {
    const double rate = double(t[type].held) / t[type].total;
    std::printf("hand-sized primitives, %s: %s\n", type ? "overhead" : "side", describe(t[type]).c_str());
    SCOPED_TRACE(std::string(type ? "overhead: " : "side: ") + describe(t[type]));
    EXPECT_GE(rate, 0.15);
    EXPECT_LE(rate, 0.45);
    EXPECT_GT(t[type].failures.size(), 1u) << "failures of a single kind";
  }
}

// No failure reason above 70% of the failures (hand-sized primitives). Overhead is the close
// one (~69% `slipped` with these seeds).
TEST(HeuristicPlanner, NoFailureReasonAboveSeventyPercent) {
  PrimitiveOptions prim;
  prim.max_extent = 0.15;
  auto t = label_primitives(prim);
  for (int type = 0; type < 2; ++type) {
    int failures = t[type].total - t[type].held;
    for (const auto& kv : t[type].failures)
      EXPECT_LE(kv.second, 0.7 * failures) << (type ? "overhead " : "side ") << describe(t[type]);
  }
}

TEST(HeuristicPlanner, DefaultPrimitivesRatesAreRecorded) {
  auto t = label_primitives(PrimitiveOptions());
  for (int type = 0; type < 2; ++type) {
    std::printf("default primitives, %s: %s\n", type ? "overhead" : "side", describe(t[type]).c_str());
    EXPECT_GT(t[type].held, 0);               // some grasps hold
    EXPECT_LT(t[type].held, t[type].total);   // and not all
  }
}

}  // namespace
}  // namespace voxgrasp
