// Heuristic planner: frames and ranges of the sampled preshapes, and the label balance the grasp
// simulator gives them on built-in primitives.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>

#include "core/error.h"
#include "core/random.h"
#include "data/geometry/primitives.h"
#include "data/hand/hand_collision.h"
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

// The lowest hand shape's height above the table z = -size.z / 2 (object frame), and the thumb's
// and the other fingers' mean fingertip-sphere centres, for a sampled grasp.
struct PinchGeometry {
  double lowest = 1e9;
  Eigen::Vector3d thumb_tip, other_tips;
};
PinchGeometry pinch_geometry(const HandModel& hand, const HeuristicPlanner& planner, const PlannedGrasp& g,
                             const Eigen::Vector3d& size) {
  const GraspConfig c = planner.to_config(g);
  HandWorkspace ws;
  hand.forward_kinematics(c.object_from_palm, hand.clamp_to_limits(c.joints), &ws);
  TablePlane table;
  table.normal = Eigen::Vector3d::UnitZ();
  table.offset = size.z() / 2;
  PinchGeometry out;
  for (size_t s = 0; s < hand.shapes().size(); ++s)
    out.lowest = std::min(out.lowest, shape_table_height(hand.shapes()[s], ws.shape_poses[s], table));
  int thumb = -1;
  const std::vector<int> tips = fingertip_spheres(hand, &thumb);
  out.other_tips.setZero();
  for (size_t f = 0; f < tips.size(); ++f) {
    const Eigen::Vector3d at = ws.shape_poses[static_cast<size_t>(tips[f])].translation();
    if (static_cast<int>(f) == thumb) out.thumb_tip = at;
    else out.other_tips += at / static_cast<double>(tips.size() - 1);
  }
  return out;
}

// Overhead grasps of a box at most pinch.height tall are pinches: pinch joint ranges, the box
// centre midway (horizontally) between the thumb tip and the other tips, the lowest shape at the
// pinch clearance. Taller boxes and a planner without pinches get the overhead grasp from the top.
TEST(HeuristicPlanner, PinchesLowBoxesAtTheTable) {
  auto hand = HandModel::load(kHandYaml);
  HeuristicPlannerOptions o = load_heuristic_planner_options(kHandYaml, *hand);
  ASSERT_GT(o.pinch_height, 0.03) << "the hand YAML pinches low boxes";
  ASSERT_EQ(o.pinch_joint_lower.size(), 8u);
  o.position_noise = 0.0;
  o.orientation_noise = 0.0;
  const HeuristicPlanner planner(hand, o);
  const Eigen::Vector3d low(0.06, 0.04, 0.03), tall(0.06, 0.04, 0.1);
  ASSERT_TRUE(planner.pinches(low));
  ASSERT_FALSE(planner.pinches(tall));
  Rng rng(11);
  for (int i = 0; i < 20; ++i) {
    const PlannedGrasp g = planner.sample(low, rng, 1);
    for (int k = 0; k < 8; ++k) {
      EXPECT_GE(g.theta[6 + k], o.pinch_joint_lower[k]);
      EXPECT_LE(g.theta[6 + k], o.pinch_joint_upper[k]);
    }
    const PinchGeometry at = pinch_geometry(*hand, planner, g, low);
    EXPECT_NEAR(at.lowest, o.pinch_table_clearance, 1e-9);
    const Eigen::Vector3d mid = 0.5 * (at.thumb_tip + at.other_tips);
    EXPECT_NEAR(mid.x(), 0.0, 1e-9);
    EXPECT_NEAR(mid.y(), 0.0, 1e-9);
    // The thumb tip reaches below the box's top, the other tips (closing downwards onto the far
    // side) to within a fingertip diameter of it; thumb and fingers stand apart along the finger
    // direction (a horizontal axis of the box) by more than the box's extent along it.
    EXPECT_LT(at.thumb_tip.z(), low.z() / 2);
    EXPECT_LT(at.other_tips.z(), low.z() / 2 + 0.024);
    const Eigen::Vector3d f = planner.to_config(g).object_from_palm.linear() * hand->palm().fingers;
    const int axis = std::abs(f.x()) > 0.99 ? 0 : 1;
    ASSERT_NEAR(std::abs(f[axis]), 1.0, 1e-9);
    EXPECT_GT(std::abs(at.thumb_tip[axis] - at.other_tips[axis]), low[axis]);
  }
  HeuristicPlannerOptions no_pinch = o;
  no_pinch.pinch_height = 0.0;
  const HeuristicPlanner top_only(hand, no_pinch);
  for (int i = 0; i < 20; ++i) {
    for (const auto& [p, size] : {std::make_pair(&planner, tall), std::make_pair(&top_only, low)}) {
      const PlannedGrasp g = p->sample(size, rng, 1);
      for (int k = 0; k < 8; ++k) EXPECT_LE(g.theta[6 + k], o.joint_upper[k]) << "the ordinary ranges";
      EXPECT_GE(pinch_geometry(*hand, *p, g, size).lowest, o.table_clearance - 1e-9);
    }
  }
}

// On 3 cm tall boxes the pinches hold far more often than overhead grasps from the top face
// (measured with noise on: 43% against 13% on boxes and cylinders, docs/hand_and_simulator.md).
TEST(HeuristicPlanner, PinchesHoldLowBoxesMoreOftenThanGraspsFromTheTop) {
  auto hand = HandModel::load(kHandYaml);
  HeuristicPlannerOptions o = load_heuristic_planner_options(kHandYaml, *hand);
  HeuristicPlannerOptions no_pinch = o;
  no_pinch.pinch_height = 0.0;
  const HeuristicPlanner pinch(hand, o), top(hand, no_pinch);
  SimulatorOptions so;
  so.density = 150.0;
  so.penetration_tolerance = 0.005;
  so.push_distance = 0.03;
  const GraspSimulator sim(hand, so);
  int held[2] = {0, 0};
  const int boxes = 12, per_box = 8;
  Rng rng(21);
  for (int b = 0; b < boxes; ++b) {
    const Eigen::Vector3d size(rng.uniform(0.03, 0.08), rng.uniform(0.03, 0.08), 0.03);
    const SimObject object = make_sim_object(make_box(size));
    Eigen::Isometry3d world_from_box = Eigen::Isometry3d::Identity();
    world_from_box.translation().z() = size.z() / 2;
    for (int k = 0; k < per_box; ++k)
      for (int which = 0; which < 2; ++which) {
        const HeuristicPlanner& planner = which == 0 ? pinch : top;
        const PlannedGrasp g = planner.sample(size, rng, 1);
        held[which] +=
            sim.simulate(object, world_from_box, world_from_box, planner.to_config(g)).outcome == GraspOutcome::kHeld;
      }
  }
  const int n = boxes * per_box;
  std::printf("3 cm boxes, overhead: pinches hold %d of %d, grasps from the top %d\n", held[0], n, held[1]);
  EXPECT_GT(held[0], held[1] + n / 8);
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
  o = HeuristicPlannerOptions();
  o.pinch_probability = -0.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("pinch probability"), std::string::npos);
}

// The pinch section of a hand YAML: an unknown key or a joint the hand lacks is one error naming it.
TEST(HeuristicPlanner, PinchSectionErrorsNameTheKey) {
  auto hand = HandModel::load(kHandYaml);
  const std::string path = testing::TempDir() + "/pinch_hand.yaml";
  auto load_with = [&](const std::string& pinch) {
    std::ofstream(path) << "heuristic_planner:\n  pinch:\n" << pinch;
    return load_heuristic_planner_options(path, *hand);
  };
  const HeuristicPlannerOptions ok = load_with("    height: 0.04\n    joints: {index1: [1.3, 1.4]}\n");
  EXPECT_DOUBLE_EQ(ok.pinch_height, 0.04);
  ASSERT_EQ(ok.pinch_joint_lower.size(), 8u);
  EXPECT_DOUBLE_EQ(ok.pinch_joint_lower[1], 1.3);
  EXPECT_DOUBLE_EQ(ok.pinch_joint_lower[0], hand->preshape()[0].lower) << "unnamed joints keep the hand's range";
  for (const auto& [yaml, needle] : {std::make_pair("    hieght: 0.04\n", "heuristic_planner.pinch.hieght"),
                                     std::make_pair("    joints: {pinky1: [0, 1]}\n", "pinch.joints.pinky1"),
                                     std::make_pair("    probability: often\n", "pinch.probability"),
                                     std::make_pair("    [1, 2]: 3\n", "pinch: keys must be names"),
                                     std::make_pair("    table_clearance: .inf\n", "pinch table_clearance")}) {
    try {
      load_with(yaml);
      ADD_FAILURE() << "accepted " << yaml;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

// The label balance of the heuristic planner (15–45% held per grasp type) is tested through the
// grasp data command itself: tests/tools/test_grasp_label_balance.cpp.

}  // namespace
}  // namespace voxgrasp
