// Physics judge: verdicts on constructed grasps (a firm pinch holds, empty space has no contact,
// no friction slips, a hand inside the object collides, a fast closing shoves a light cylinder),
// a mug's convex parts, determinism across threads, and bad input (options, an open or flat mesh,
// a hand without collision geometry).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "data/geometry/primitives.h"
#include "data/sim/physics_judge.h"
#include "data/sim/physics_object.h"
#include "tests/data/test_meshes.h"
#include "tests/expect_error.h"

namespace voxgrasp {
namespace {

const std::string kHandYaml = std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml";

class PhysicsJudgeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    hand = HandModel::load(kHandYaml);
    // The quasi-static simulator's test grasp: an overhead pinch across the box's 5 cm width.
    const test::BoxPinch pinch = test::make_box_pinch(*hand);
    box = pinch.box;
    world_from_mesh = pinch.world_from_mesh;
    world_from_palm = pinch.world_from_palm;
    q = pinch.joints;
    options.mass = 0.1;
  }
  PhysicsResult run(const PhysicsOptions& o, const TriangleMesh& mesh, const Eigen::Isometry3d& palm) const {
    PhysicsJudge judge(hand, o);
    auto scene = judge.prepare(make_physics_object(mesh));
    return judge.judge(*scene, world_from_mesh, palm, q);
  }
  std::shared_ptr<const HandModel> hand;
  TriangleMesh box;
  Eigen::Isometry3d world_from_mesh, world_from_palm;
  Eigen::VectorXd q;
  PhysicsOptions options;
};

TEST_F(PhysicsJudgeTest, FirmOpposedPinchOnABoxHolds) {
  PhysicsResult r = run(options, box, world_from_palm);
  EXPECT_EQ(r.outcome, PhysicsOutcome::kHeld) << r.str();
  EXPECT_GE(r.contacts, 2) << r.str();
  EXPECT_GT(r.lift, 0.15) << r.str();
  EXPECT_LT(r.drift, options.success_distance) << r.str();
}

TEST_F(PhysicsJudgeTest, WithoutFrictionTheBoxSlipsOut) {
  // Frictionless fingers squeeze the box out sideways while closing, or lose it in the lift.
  PhysicsOptions o = options;
  o.friction = 0.0;
  PhysicsResult r = run(o, box, world_from_palm);
  EXPECT_FALSE(r) << r.str();
  EXPECT_TRUE(r.outcome == PhysicsOutcome::kPushed || r.outcome == PhysicsOutcome::kDropped) << r.str();
  EXPECT_TRUE(r.push > o.push_distance || r.drift > o.success_distance) << r.str();
}

TEST_F(PhysicsJudgeTest, ClosingOnEmptySpaceHasNoContact) {
  Eigen::Isometry3d away = world_from_palm;
  away.translation().x() += 0.5;
  PhysicsResult r = run(options, box, away);
  EXPECT_EQ(r.outcome, PhysicsOutcome::kNoContact) << r.str();
  EXPECT_EQ(r.contacts, 0);
}

TEST_F(PhysicsJudgeTest, AHandTwoCentimetresInsideTheObjectCollides) {
  Eigen::Isometry3d inside = world_from_palm;
  inside.translation().z() -= 0.02 + 0.004;  // the palm surface 2 cm below the box's top face
  PhysicsResult r = run(options, box, inside);
  EXPECT_EQ(r.outcome, PhysicsOutcome::kCollision) << r.str();
  EXPECT_NE(r.detail.find("penetrates the object"), std::string::npos) << r.detail;
}

TEST_F(PhysicsJudgeTest, AFastClosingShovesALightCylinder) {
  // A 10 g cylinder 2.5 cm off the pinch's centre: closing at the default speed (fingers hold at
  // contact, then all squeeze) holds it (pushed 1.15 cm when measured); 40 times faster with every
  // target running to its limit, the fingers reach it first and shove it more than push_distance
  // (8.5 cm when measured) before the thumb arrives.
  TriangleMesh cylinder = make_cylinder(0.025, 0.12);
  world_from_mesh.translation() = Eigen::Vector3d(0, 0, 0.06);
  Eigen::Isometry3d palm = world_from_palm;
  palm.translation() = Eigen::Vector3d(0.025, 0, 0.12 + 0.0111 + 0.004);
  PhysicsOptions o = options;
  o.mass = 0.01;
  PhysicsResult slow = run(o, cylinder, palm);
  EXPECT_EQ(slow.outcome, PhysicsOutcome::kHeld) << slow.str();
  o.closing_speed = 40.0 * options.closing_speed;
  o.squeeze = -1.0;
  PhysicsResult fast = run(o, cylinder, palm);
  EXPECT_EQ(fast.outcome, PhysicsOutcome::kPushed) << fast.str();
  EXPECT_GT(fast.push, o.push_distance);
}

TEST_F(PhysicsJudgeTest, AMugIsDecomposedIntoConvexParts) {
  // A cup with a wall and a handle (watertight): more than one convex part, so the hand can
  // reach into it; mass properties from the solid, not from the parts' hulls.
  TriangleMesh mug = test::make_test_mug();
  const PhysicsObject body = make_physics_object(mug);
  EXPECT_GE(body.parts.size(), 2u) << body.decomposition;
  EXPECT_EQ(body.decomposition, "hacd");
  EXPECT_NEAR(body.volume, std::abs(mesh_volume(mug)), 1e-12);
  PhysicsJudge judge(hand, options);
  EXPECT_NE(judge.prepare(body), nullptr);
}

TEST_F(PhysicsJudgeTest, AnOpenMeshIsJudgedByItsHullWithAWarning) {
  TriangleMesh open = box;
  open.triangles.resize(open.triangles.size() - 2);  // a hole in the last face
  const PhysicsObject body = make_physics_object(open);
  EXPECT_EQ(body.decomposition, "hull_fallback");
  EXPECT_NE(body.warning.find("hull"), std::string::npos) << body.warning;
  EXPECT_NEAR(body.volume, 0.05 * 0.08 * 0.16, 1e-6);  // the hull of the box
}

TEST(PhysicsJudge, AHandWithoutCollisionGeometryIsRefused) {
  const std::string urdf = R"(<robot name="bare"><link name="palm_link"/><link name="f"/>
    <joint name="j" type="revolute"><parent link="palm_link"/><child link="f"/><axis xyz="0 1 0"/>
      <limit lower="0" upper="1" effort="0.7" velocity="1"/></joint></robot>)";
  const std::string yaml = R"(name: bare
palm: {link: palm_link, normal: [1, 0, 0], fingers: [0, 0, 1], thumb: [0, 1, 0], center: [0, 0, 0]}
preshape: [{name: j, joint: j, lower: 0, upper: 1}]
fingers: [{name: f, joints: [j], closing: {j: 1.0}}]
)";
  auto bare = HandModel::from_strings(urdf, yaml, "bare hand");
  test::expect_error([&] { PhysicsJudge judge(bare); }, "has no collision geometry");
}

TEST_F(PhysicsJudgeTest, SameInputSameBitsAtOneAndTwoThreads) {
  PhysicsJudge judge(hand, options);
  auto scene = judge.prepare(make_physics_object(box));
  std::vector<Eigen::Isometry3d> palms;
  for (int i = 0; i < 4; ++i) {
    Eigen::Isometry3d p = world_from_palm;
    p.translation().y() += 0.01 * i;
    palms.push_back(p);
  }
  std::vector<PhysicsResult> one(palms.size()), two(palms.size());
  for (size_t i = 0; i < palms.size(); ++i) one[i] = judge.judge(*scene, world_from_mesh, palms[i], q);
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < static_cast<int>(palms.size()); ++i) two[i] = judge.judge(*scene, world_from_mesh, palms[i], q);
  for (size_t i = 0; i < palms.size(); ++i) {
    EXPECT_EQ(one[i].outcome, two[i].outcome);
    EXPECT_EQ(one[i].final_joints, two[i].final_joints);
    EXPECT_EQ(one[i].drift, two[i].drift);
    EXPECT_EQ(one[i].lift, two[i].lift);
    EXPECT_EQ(one[i].steps, two[i].steps);
  }
}

TEST(PhysicsOptions, BadValuesAreRejected) {
  PhysicsOptions o;
  o.timestep = -0.001;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("timestep"), std::string::npos) << why;
  o = PhysicsOptions();
  o.contact_time_constant = 0.001;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("contact_time_constant"), std::string::npos) << why;
}

TEST(PhysicsObject, AFlatMeshHasNoVolume) {
  TriangleMesh flat;
  flat.name = "flat";
  flat.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0.1, 0.1, 0}};
  flat.triangles = {{0, 1, 2}, {1, 3, 2}};
  test::expect_error([&] { make_physics_object(flat); }, "no volume");
}

}  // namespace
}  // namespace voxgrasp
