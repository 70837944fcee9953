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

// The thumb-to-finger span from the Allegro's kinematics over the YAML's preshape ranges (printed:
// the number docs/hand_and_simulator.md gives); a narrower preshape range gives a smaller span.
TEST(HeuristicPlanner, SpanComesFromTheHandsFingertips) {
  auto hand = HandModel::load(kHandYaml);
  const HeuristicPlannerOptions o = load_heuristic_planner_options(kHandYaml, *hand);
  HeuristicPlanner planner(hand, o);
  std::printf("thumb-to-finger span over the YAML's preshapes: %.4f m\n", planner.span());
  EXPECT_GT(planner.span(), 0.05);  // wider than the smallest hand-sized objects (5 cm)
  EXPECT_LT(planner.span(), 0.30);  // and less than the hand's length from thumb base to tips
  HeuristicPlannerOptions closed = o;
  for (int k = 0; k < hand->num_preshape(); ++k)
    if (hand->preshape()[k].name.rfind("thumb", 0) == 0) closed.joint_lower[k] = closed.joint_upper[k];
  EXPECT_NE(HeuristicPlanner(hand, closed).span(), planner.span()) << "the thumb's range changes the span";
}

// A box wider than the span on one horizontal axis: every grasp closes across the other (side
// grasps on the faces whose normal runs along the wide axis, overhead fingers along the narrow
// one). A box that fits both ways keeps both; one wider on both axes fits() no face.
TEST(HeuristicPlanner, ClosesOnlyAcrossExtentsWithinTheSpan) {
  auto hand = HandModel::load(kHandYaml);
  HeuristicPlannerOptions o = load_heuristic_planner_options(kHandYaml, *hand);
  o.position_noise = 0.0;
  o.orientation_noise = 0.0;
  o.prefer_narrow_probability = 0.0;  // uniform faces: half of them would close across the wide axis
  HeuristicPlanner planner(hand, o);
  const double span = planner.span();
  const Eigen::Vector3d long_box(0.06, span + 0.1, 0.1);  // y too wide
  ASSERT_TRUE(planner.fits(long_box));
  Rng rng(3);
  int side = 0, overhead = 0;
  for (int i = 0; i < 60; ++i) {
    const PlannedGrasp g = planner.sample(long_box, rng, i % 2);
    const GraspConfig c = planner.to_config(g);
    const Eigen::Vector3d f = c.object_from_palm.linear() * hand->palm().fingers;
    EXPECT_NEAR(std::abs(f.x()), 1.0, 1e-9) << "closes across x, the narrow axis (type " << int(g.type) << ")";
    (g.type == GraspType::kSide ? side : overhead)++;
  }
  EXPECT_GT(side, 0);
  EXPECT_GT(overhead, 0);
  // Too wide both ways: no face fits; sample() still gives the grasps of before the rule (the
  // same as a planner on a box that fits both ways, drawn from the same random numbers).
  const Eigen::Vector3d large_box(span + 0.05, span + 0.1, 0.1);
  EXPECT_FALSE(planner.fits(large_box));
  const Eigen::Vector3d within(span - 0.01, span - 0.005, 0.1);
  EXPECT_TRUE(planner.fits(within));
  for (int i = 0; i < 10; ++i) {
    Rng r1(100 + i), r2(100 + i);
    const Eigen::Matrix3d a = planner.to_config(planner.sample(large_box, r1, i % 2)).object_from_palm.linear();
    const Eigen::Matrix3d b = planner.to_config(planner.sample(within, r2, i % 2)).object_from_palm.linear();
    EXPECT_TRUE(a.isApprox(b, 1e-12)) << "the same face as a box that fits both ways";
  }
  // Fits both ways: grasps close across both horizontal axes, as before the rule.
  const Eigen::Vector3d small(0.05, 0.07, 0.1);
  int across_x = 0, across_y = 0;
  for (int i = 0; i < 40; ++i) {
    const GraspConfig c = planner.to_config(planner.sample(small, rng, i % 2));
    const Eigen::Vector3d f = c.object_from_palm.linear() * hand->palm().fingers;
    across_x += std::abs(f.x()) > 0.99;
    across_y += std::abs(f.y()) > 0.99;
  }
  EXPECT_GT(across_x, 5);
  EXPECT_GT(across_y, 5);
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
