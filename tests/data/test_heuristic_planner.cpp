// Heuristic planner: frames and ranges of the sampled preshapes, and the label balance the grasp
// simulator gives them on built-in primitives.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "core/random.h"
#include "data/geometry/primitives.h"
#include "data/hand/heuristic_planner.h"
#include "data/perception/object_frame.h"
#include "data/render/scene.h"
#include "data/sim/grasp_simulator.h"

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
      EXPECT_NEAR(normal.z(), 0.0, 1e-9);  // facing a vertical face, inwards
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

// The label balance of the heuristic planner (15–45% held per grasp type) is tested through the
// grasp data command itself: tests/tools/test_grasp_label_balance.cpp.

}  // namespace
}  // namespace voxgrasp
