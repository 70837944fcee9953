// Hand model: URDF + YAML loading, forward kinematics against chains written out by hand from the
// Allegro facts (DESIGN.md), grasp vector and grasp JSON, and the bad-input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "data/hand/grasp_config.h"
#include "data/hand/hand_model.h"
#include "tests/data/hand_files.h"
#include "tests/expect_error.h"

namespace voxgrasp {
namespace {

using test::kHandYaml;
using test::kUrdf;
using test::slurp;

// Explicit elementary transforms (independent of the model code).
Eigen::Matrix4d trans(double x, double y, double z) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t(0, 3) = x;
  t(1, 3) = y;
  t(2, 3) = z;
  return t;
}
Eigen::Matrix4d rot(int axis, double a) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  double c = std::cos(a), s = std::sin(a);
  int i = (axis + 1) % 3, j = (axis + 2) % 3;
  t(i, i) = c;
  t(i, j) = -s;
  t(j, i) = s;
  t(j, j) = c;
  return t;
}
Eigen::Vector3d origin(const Eigen::Matrix4d& t) { return t.block<3, 1>(0, 3); }

// Non-thumb finger tip: base (y offset, z offset, tilt about x), q0 about z, q1..q3 about y.
Eigen::Vector3d finger_tip(double y, double z, double tilt, const double q[4]) {
  Eigen::Matrix4d t = trans(0, y, z) * rot(0, tilt) * rot(2, q[0]) * trans(0, 0, 0.0164) * rot(1, q[1]) *
                      trans(0, 0, 0.054) * rot(1, q[2]) * trans(0, 0, 0.0384) * rot(1, q[3]) * trans(0, 0, 0.0267);
  return origin(t);
}
// Thumb tip: base origin and rpy (R = Rz(yaw) Ry(pitch) Rx(roll)), q12 about -x, q13 about z,
// q14, q15 about y.
Eigen::Vector3d thumb_tip(const double q[4]) {
  Eigen::Matrix4d t = trans(-0.0182, 0.019333, -0.045987) * rot(2, -1.570796) * rot(1, -1.65806) * rot(0, 0.0) *
                      rot(0, -q[0]) * trans(-0.027, 0.005, 0.0399) * rot(2, q[1]) * trans(0, 0, 0.0177) * rot(1, q[2]) *
                      trans(0, 0, 0.0514) * rot(1, q[3]) * trans(0, 0, 0.0423);
  return origin(t);
}

class HandModelTest : public ::testing::Test {
 protected:
  void SetUp() override { hand = HandModel::load(kHandYaml); }
  std::shared_ptr<const HandModel> hand;
};

TEST_F(HandModelTest, LoadsAllegroStructure) {
  EXPECT_EQ(hand->name(), "allegro_right");
  EXPECT_EQ(hand->num_joints(), 16);
  EXPECT_EQ(hand->num_preshape(), 8);
  EXPECT_EQ(hand->grasp_dims(), 14);
  EXPECT_EQ(hand->fingers().size(), 4u);
  for (int j = 0; j < 16; ++j) EXPECT_EQ(hand->joints()[j].name, "joint_" + std::to_string(j) + ".0");
  // 21 links: palm + 4 × (4 links + tip); 21 shapes (palm box, 16 link boxes, 4 tip spheres).
  EXPECT_EQ(hand->num_links(), 21);
  EXPECT_EQ(hand->shapes().size(), 21u);
  int spheres = 0;
  for (const auto& s : hand->shapes()) {
    if (s.kind == HandShape::Kind::kSphere) {
      ++spheres;
      EXPECT_DOUBLE_EQ(s.radius, 0.012);
    }
  }
  EXPECT_EQ(spheres, 4);
  // Limits from DESIGN.md.
  EXPECT_DOUBLE_EQ(hand->joints()[hand->joint_index("joint_1.0")].upper, 1.61);
  EXPECT_DOUBLE_EQ(hand->joints()[hand->joint_index("joint_12.0")].lower, 0.263);
  EXPECT_DOUBLE_EQ(hand->joints()[hand->joint_index("joint_15.0")].upper, 1.719);
  EXPECT_EQ(hand->preshape()[6].name, "thumb0");
  EXPECT_DOUBLE_EQ(hand->preshape()[7].upper, 1.263);
  // Palm box.
  const HandShape& palm = hand->shapes()[hand->links()[0].shapes[0]];
  EXPECT_NEAR(palm.half_extents.x(), 0.0204, 1e-12);
  EXPECT_NEAR(palm.link_from_shape.translation().z(), -0.0475, 1e-12);
}

void expect_tips(const HandModel& hand, const Eigen::VectorXd& q) {
  const Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> poses = hand.link_poses(palm, q);
  const double tilt = 0.0872665;
  double qi[4] = {q[0], q[1], q[2], q[3]}, qm[4] = {q[4], q[5], q[6], q[7]}, qr[4] = {q[8], q[9], q[10], q[11]},
         qt[4] = {q[12], q[13], q[14], q[15]};
  struct Case {
    const char* link;
    Eigen::Vector3d expected;
  } cases[] = {{"link_3.0_tip", finger_tip(0.0435, -0.001542, -tilt, qi)},
               {"link_7.0_tip", finger_tip(0.0, 0.0007, 0.0, qm)},
               {"link_11.0_tip", finger_tip(-0.0435, -0.001542, tilt, qr)},
               {"link_15.0_tip", thumb_tip(qt)}};
  for (const auto& c : cases) {
    Eigen::Vector3d got = poses[hand.link_index(c.link)].translation();
    EXPECT_LT((got - c.expected).norm(), 1e-9)
        << c.link << ": got " << got.transpose() << ", expected " << c.expected.transpose();
  }
}

TEST_F(HandModelTest, ForwardKinematicsZeroConfiguration) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(16);
  expect_tips(*hand, q);
  // Index tip written out by hand: base (0, 0.0435, -0.001542), tilted 5° outwards about x,
  // length 0.0164 + 0.054 + 0.0384 + 0.0267 = 0.1355 along the tilted z.
  std::vector<Eigen::Isometry3d> poses = hand->link_poses(Eigen::Isometry3d::Identity(), q);
  Eigen::Vector3d index_tip = poses[hand->link_index("link_3.0_tip")].translation();
  EXPECT_NEAR(index_tip.x(), 0.0, 1e-12);
  EXPECT_NEAR(index_tip.y(), 0.0435 + 0.1355 * std::sin(0.0872665), 1e-9);
  EXPECT_NEAR(index_tip.z(), -0.001542 + 0.1355 * std::cos(0.0872665), 1e-9);
  Eigen::Vector3d middle_tip = poses[hand->link_index("link_7.0_tip")].translation();
  EXPECT_NEAR((middle_tip - Eigen::Vector3d(0, 0, 0.0007 + 0.1355)).norm(), 0.0, 1e-9);
}

TEST_F(HandModelTest, ForwardKinematicsTwoOtherConfigurations) {
  Eigen::VectorXd q1(16), q2(16);
  q1 << 0.3, 0.5, 0.4, 0.2, -0.2, 0.7, 1.0, 0.3, 0.1, 1.2, 0.2, 0.9, 0.8, 0.4, 0.6, 0.5;
  q2 << -0.4, 1.5, 1.6, 1.5, 0.45, -0.1, -0.15, -0.2, -0.3, 0.0, 1.7, 1.6, 1.35, 1.1, -0.1, 1.7;
  expect_tips(*hand, q1);
  expect_tips(*hand, q2);
  // A palm pose is applied on the left of every link pose.
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  palm.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  palm.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  auto a = hand->link_poses(Eigen::Isometry3d::Identity(), q1);
  auto b = hand->link_poses(palm, q1);
  for (size_t l = 0; l < a.size(); ++l) EXPECT_LT(((palm * a[l]).matrix() - b[l].matrix()).norm(), 1e-12);
}

TEST_F(HandModelTest, GraspVectorRoundTrip) {
  Eigen::VectorXd theta(14);
  theta << 0.05, -0.02, 0.11, 0.3, -0.7, 2.5, 0.1, 0.2, -0.1, 0.3, 0.0, 0.5, 1.0, 0.4;
  GraspConfig g = grasp_from_vector(*hand, theta, GraspType::kOverhead);
  EXPECT_NEAR(g.joints[hand->joint_index("joint_12.0")], 1.0, 0);
  EXPECT_EQ(g.joints[hand->joint_index("joint_2.0")], 0.0);
  // Version 2: the angles are relative to the overhead canonical rotation.
  Eigen::Matrix3d R =
      hand->canonical_rotation(GraspType::kOverhead) *
      (Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_LT((g.object_from_palm.linear() - R).norm(), 1e-12);
  Eigen::VectorXd back = grasp_to_vector(*hand, g);
  EXPECT_LT((back - theta).norm(), 1e-12);
}

TEST_F(HandModelTest, GraspJsonRoundTrip) {
  Eigen::VectorXd theta(14);
  theta << 0.05, -0.02, 0.11, 0.3, -0.7, 2.5, 0.1, 0.2, -0.1, 0.3, 0.0, 0.5, 1.0, 0.4;
  GraspRecord r = make_grasp_record(*hand, grasp_from_vector(*hand, theta, GraspType::kOverhead));
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.translation() = Eigen::Vector3d(1, 2, 3);
  w.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  r.world_from_palm = w;
  r.success_probability = 0.875;
  r.iterations = 17;
  std::string json = grasp_record_to_json(*hand, r);
  EXPECT_NE(json.find("\"qw\""), std::string::npos);
  EXPECT_NE(json.find("\"joint_15.0\""), std::string::npos);
  GraspRecord back = grasp_record_from_json(json, *hand, "roundtrip");
  EXPECT_LT((back.config - theta).norm(), 1e-12);
  EXPECT_EQ(back.type, GraspType::kOverhead);
  ASSERT_TRUE(back.world_from_palm.has_value());
  EXPECT_LT((back.world_from_palm->matrix() - w.matrix()).norm(), 1e-12);
  EXPECT_FALSE(back.camera_from_palm.has_value());
  EXPECT_DOUBLE_EQ(*back.success_probability, 0.875);
  EXPECT_EQ(*back.iterations, 17);
  EXPECT_FALSE(back.prior_log_density.has_value());
}

// ---- bad input: one clear error each ----

TEST_F(HandModelTest, GraspJsonWith13ValuesFails) {
  std::string json = R"({"hand": "allegro_right", "type": 0,
      "config": [0, 0, 0.1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.5]})";
  std::string msg = test::error_message_of([&] { grasp_record_from_json(json, *hand, "F.json"); });
  EXPECT_EQ(msg, "grasp JSON F.json: config has 13 values, expected 14");
  std::string bad_joint = R"({"config": [0, 0, 0.1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.5, 0],
      "joints": {"joint_99.0": 0.1}})";
  msg = test::error_message_of([&] { grasp_record_from_json(bad_joint, *hand, "G.json"); });
  EXPECT_NE(msg.find("joint 'joint_99.0'"), std::string::npos) << msg;
  msg = test::error_message_of([&] { read_grasp_json("/nonexistent/plan.json", *hand); });
  EXPECT_NE(msg.find("/nonexistent/plan.json"), std::string::npos) << msg;
}

TEST(HandModelErrors, UrdfThatDoesNotParse) {
  std::string yaml = slurp(kHandYaml);
  std::string msg = test::error_message_of([&] { HandModel::from_strings("<robot name='x'><link", yaml, "bad.urdf"); });
  EXPECT_NE(msg.find("does not parse"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.urdf"), std::string::npos) << msg;
}

TEST(HandModelErrors, YamlNamingAJointTheUrdfLacks) {
  std::string yaml = slurp(kHandYaml);
  std::string::size_type at = yaml.find("joint: joint_13.0");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, std::string("joint: joint_13.0").size(), "joint: joint_42.0");
  std::string msg = test::error_message_of([&] { HandModel::from_strings(slurp(kUrdf), yaml, "hand.yaml"); });
  EXPECT_NE(msg.find("joint_42.0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("URDF lacks"), std::string::npos) << msg;
}

TEST(HandModelErrors, MissingFiles) {
  std::string msg = test::error_message_of([] { HandModel::load("/nonexistent/hand.yaml"); });
  EXPECT_NE(msg.find("/nonexistent/hand.yaml"), std::string::npos) << msg;
}

}  // namespace
}  // namespace voxgrasp
