// Grasp simulator: collision queries against analytic answers, the bounded least squares against
// projected gradient, Ferrari–Canny sanity, and the simulator's verdicts on constructed grasps.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/error.h"
#include "core/random.h"
#include "data/geometry/primitives.h"
#include "data/hand/hand_collision.h"
#include "data/sim/grasp_picture.h"
#include "data/sim/grasp_quality.h"
#include "data/sim/grasp_simulator.h"
#include "tests/data/test_meshes.h"

namespace voxgrasp {
namespace {

const std::string kHandYaml = std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml";

// ---- collision queries ----

TEST(CollisionMesh, ClosestPointAndInsideOfABox) {
  TriangleMesh box = make_box(Eigen::Vector3d(0.1, 0.2, 0.3), 2);
  CollisionMesh cm(box);
  SurfacePoint sp = cm.closest_point(Eigen::Vector3d(0.2, 0.0, 0.0), 1.0);
  ASSERT_TRUE(sp.found);
  EXPECT_NEAR(sp.distance, 0.15, 1e-12);
  EXPECT_NEAR(sp.point.x(), 0.05, 1e-12);
  EXPECT_NEAR(sp.normal.x(), 1.0, 1e-12);
  // Beyond max distance: nothing.
  EXPECT_FALSE(cm.closest_point(Eigen::Vector3d(0.2, 0.0, 0.0), 0.1).found);
  // Corner region: distance to the corner.
  sp = cm.closest_point(Eigen::Vector3d(0.06, 0.11, 0.16), 1.0);
  EXPECT_NEAR(sp.distance, std::sqrt(3.0) * 0.01, 1e-12);
  EXPECT_TRUE(cm.contains(Eigen::Vector3d(0.01, 0.02, -0.1)));
  EXPECT_FALSE(cm.contains(Eigen::Vector3d(0.06, 0.0, 0.0)));
  EXPECT_FALSE(cm.contains(Eigen::Vector3d(0.0, 0.0, 0.2)));
}

TEST(CollisionMesh, BoxDistanceMatchesAnalytic) {
  TriangleMesh box = make_box(Eigen::Vector3d(0.1, 0.1, 0.1), 4);
  CollisionMesh cm(box);
  const Eigen::Vector3d half(0.01, 0.02, 0.03);
  // A box face-parallel 0.02 m beyond the +x face.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.05 + 0.02 + 0.01, 0.01, -0.02);
  SurfacePoint sp = cm.box_distance(T, half, 0.1);
  ASSERT_TRUE(sp.found);
  EXPECT_NEAR(sp.distance, 0.02, 1e-6);
  // Rotated 45° about z: its nearest edge is half-diagonal of the x-y section from the centre.
  T.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double reach = (half.x() + half.y()) / std::sqrt(2.0);
  T.translation() = Eigen::Vector3d(0.05 + 0.015 + reach, 0.0, 0.0);
  sp = cm.box_distance(T, half, 0.1);
  ASSERT_TRUE(sp.found);
  EXPECT_NEAR(sp.distance, 0.015, 1e-6);
  // Overlapping: distance 0 and the exact test agrees; moved clear: no overlap.
  T.translation() = Eigen::Vector3d(0.05 + reach - 0.001, 0.0, 0.0);
  EXPECT_TRUE(cm.box_intersects_surface(T, half));
  EXPECT_NEAR(cm.box_distance(T, half, 0.1).distance, 0.0, 1e-12);
  T.translation() = Eigen::Vector3d(0.05 + reach + 0.001, 0.0, 0.0);
  EXPECT_FALSE(cm.box_intersects_surface(T, half));
}

TEST(CollisionMesh, BoxTriangleOverlapSeparatingAxes) {
  const Eigen::Vector3d h(1, 1, 1);
  // Triangle cutting a corner region diagonally but outside: separated only by the normal axis.
  Eigen::Vector3d a(1.6, 1.6, -5), b(1.6, 1.6, 5), c(5, -2, 0);
  EXPECT_FALSE(box_triangle_overlap(h, a, b, c)) << "the corner (1,1,z) lies on the far side";
  EXPECT_TRUE(
      box_triangle_overlap(h, Eigen::Vector3d(0.5, 0.5, -5), Eigen::Vector3d(0.5, 0.5, 5), Eigen::Vector3d(5, -2, 0)));
  // Triangle fully inside.
  EXPECT_TRUE(
      box_triangle_overlap(h, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.1, 0), Eigen::Vector3d(0, 0, 0.1)));
}

// ---- bounded least squares ----

TEST(BoundedLeastSquares, MatchesProjectedGradient) {
  Rng rng(3);
  for (int trial = 0; trial < 12; ++trial) {
    const int m = 6, n = 8 * (1 + trial % 6);
    Eigen::MatrixXd A(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = rng.normal();
    Eigen::VectorXd c(m);
    for (int i = 0; i < m; ++i) c[i] = rng.normal() * (trial % 3 == 0 ? 30 : 3);
    const double ub = 1.0;
    double res = -1;
    Eigen::VectorXd x = bounded_least_squares(A, c, ub, &res);
    EXPECT_GE(x.minCoeff(), 0.0);
    EXPECT_LE(x.maxCoeff(), ub);
    EXPECT_NEAR(res, (A * x - c).norm(), 1e-12);
    // Accelerated projected gradient (FISTA), many iterations: the reference optimum.
    const double L = (A.transpose() * A).eigenvalues().real().maxCoeff();
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n), prev = y, xk = y;
    double t = 1;
    for (int it = 0; it < 20000; ++it) {
      xk = (y - A.transpose() * (A * y - c) / L).cwiseMax(0.0).cwiseMin(ub);
      double tn = (1 + std::sqrt(1 + 4 * t * t)) / 2;
      y = xk + ((t - 1) / tn) * (xk - prev);
      prev = xk;
      t = tn;
    }
    const double ref = (A * xk - c).norm();
    EXPECT_LE(res, ref + 1e-6) << "trial " << trial << " n " << n;
    EXPECT_GE(res, ref - 1e-6) << "trial " << trial << " n " << n;
  }
}

// ---- Ferrari–Canny ----

TEST(GraspQuality, FerrariCannyOpposedVersusSingleContact) {
  std::vector<GraspContact> one(1), four(4);
  one[0].position = Eigen::Vector3d(0.05, 0, 0);
  one[0].normal = Eigen::Vector3d::UnitX();
  EXPECT_EQ(ferrari_canny_epsilon(one, Eigen::Vector3d::Zero(), 0.5, 8, 0.05), 0.0);
  // Two pairs of opposed contacts on a 10 cm cube, offset in y and z: force closure with friction.
  four[0].position = Eigen::Vector3d(0.05, 0.02, 0.02);
  four[0].normal = Eigen::Vector3d::UnitX();
  four[1].position = Eigen::Vector3d(-0.05, 0.02, -0.02);
  four[1].normal = -Eigen::Vector3d::UnitX();
  four[2].position = Eigen::Vector3d(0.05, -0.02, -0.02);
  four[2].normal = Eigen::Vector3d::UnitX();
  four[3].position = Eigen::Vector3d(-0.05, -0.02, 0.02);
  four[3].normal = -Eigen::Vector3d::UnitX();
  double eps = ferrari_canny_epsilon(four, Eigen::Vector3d::Zero(), 0.5, 8, 0.05);
  EXPECT_GT(eps, 0.01);
  double eps_low = ferrari_canny_epsilon(four, Eigen::Vector3d::Zero(), 0.1, 8, 0.05);
  EXPECT_LT(eps_low, eps);
  EXPECT_EQ(ferrari_canny_epsilon(four, Eigen::Vector3d::Zero(), 0.0, 8, 0.05), 0.0);
}

// ---- simulator verdicts on constructed cases ----

class SimulatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    hand = HandModel::load(kHandYaml);
    const test::BoxPinch pinch = test::make_box_pinch(*hand);  // overhead pinch across the 5 cm width
    box = pinch.box;
    object = make_sim_object(box);
    world_from_mesh = pinch.world_from_mesh;
    world_from_palm = pinch.world_from_palm;
    q = pinch.joints;
    options.mass = 0.2;
  }
  SimulationResult run(double mu) const {
    SimulatorOptions o = options;
    o.friction = mu;
    return GraspSimulator(hand, o).simulate(object, world_from_mesh, world_from_palm, q);
  }
  std::shared_ptr<const HandModel> hand;
  TriangleMesh box;
  SimObject object;
  Eigen::Isometry3d world_from_mesh, world_from_palm;
  Eigen::VectorXd q;
  SimulatorOptions options;
};

TEST_F(SimulatorTest, OpposedGraspHoldsWithFrictionAndSlipsWithout) {
  SimulationResult held = run(0.5);
  EXPECT_EQ(held.outcome, GraspOutcome::kHeld) << held.str();
  EXPECT_TRUE(static_cast<bool>(held));
  EXPECT_GT(held.epsilon, 0.0);
  EXPECT_LT(held.worst_residual, options.residual_tolerance);
  // Opposed: a thumb contact on the -x face and finger contacts on the +x face.
  bool thumb = false, finger = false;
  for (const auto& c : held.contacts) {
    const std::string& link = hand->links()[c.link].name;
    if (link.rfind("link_15", 0) == 0 && c.normal.x() < -0.5) thumb = true;
    if ((link.rfind("link_3", 0) == 0 || link.rfind("link_7", 0) == 0) && c.normal.x() > 0.5) finger = true;
    EXPECT_LE(c.distance, options.contact_distance + 1e-12);
  }
  EXPECT_TRUE(thumb) << held.str();
  EXPECT_TRUE(finger) << held.str();
  // Closing moved the fingers and kept them within limits.
  EXPECT_GT(held.final_joints[hand->joint_index("joint_2.0")], 0.3);
  EXPECT_TRUE((held.final_joints.array() <= hand->upper_limits().array() + 1e-12).all());

  SimulationResult slipped = run(0.05);
  EXPECT_EQ(slipped.outcome, GraspOutcome::kSlipped) << slipped.str();
  EXPECT_FALSE(slipped.contacts.empty());
  EXPECT_GT(slipped.worst_residual, options.residual_tolerance);
}

TEST_F(SimulatorTest, AnUnopposedFingerShovesTheObject) {
  // The opposed pinch: the box is barely moved (the thumb and the fingers meet it from both sides).
  SimulationResult pinch = run(0.5);
  EXPECT_EQ(pinch.outcome, GraspOutcome::kHeld) << pinch.str();
  EXPECT_LT(pinch.push, options.push_distance) << pinch.str();
  // The thumb swung away: the fingers curl down the box's +x side alone and shove it towards -x.
  Eigen::VectorXd alone = q;
  for (const char* j : {"joint_12.0", "joint_13.0"})
    alone[hand->joint_index(j)] = hand->lower_limits()[hand->joint_index(j)];
  SimulationResult shoved = GraspSimulator(hand, options).simulate(object, world_from_mesh, world_from_palm, alone);
  EXPECT_EQ(shoved.outcome, GraspOutcome::kPushed) << shoved.str();
  EXPECT_GT(shoved.push, options.push_distance);
  EXPECT_NE(shoved.detail.find("shoved the object"), std::string::npos) << shoved.detail;
  // Without pushing every touching link stops, and the same grasp goes on to the lift test.
  SimulatorOptions no_push = options;
  no_push.push_distance = 0.0;
  SimulationResult stopped = GraspSimulator(hand, no_push).simulate(object, world_from_mesh, world_from_palm, alone);
  EXPECT_NE(stopped.outcome, GraspOutcome::kPushed) << stopped.str();
  EXPECT_EQ(stopped.push, 0.0);
}

// Squeeze slip: a fingertip pressing on the upper half of a round object, its squeeze outside the
// friction cone and sliding up, slides off; on a vertical face, inside the cone or sliding down it
// stays. The opposed box pinch (contacts on the vertical faces) keeps every contact and holds.
TEST_F(SimulatorTest, SqueezeSlipDropsContactsThatSlideUpAndOff) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d on_top = Eigen::Vector3d(std::cos(0.7), 0.0, std::sin(0.7));  // 40° above the equator
  const Eigen::Vector3d inward = -Eigen::Vector3d::UnitX();
  EXPECT_TRUE(slides_up_under_squeeze(on_top, inward, up, 0.6)) << "pressed sideways: slides up over the top";
  EXPECT_FALSE(slides_up_under_squeeze(on_top, -on_top, up, 0.6)) << "pressed along the normal";
  EXPECT_FALSE(slides_up_under_squeeze(on_top, inward, up, 1.0)) << "40° is inside a cone of μ = 1 (45°)";
  const Eigen::Vector3d down_and_in = Eigen::Vector3d(-0.2, 0.0, -1.0);
  EXPECT_FALSE(slides_up_under_squeeze(on_top, down_and_in, up, 0.6)) << "slides down towards the equator";
  EXPECT_FALSE(slides_up_under_squeeze(Eigen::Vector3d::UnitX(), Eigen::Vector3d(-1.0, 0.0, 0.8), up, 0.6))
      << "a vertical face: the slide up it stays on the face";
  EXPECT_FALSE(slides_up_under_squeeze(on_top, Eigen::Vector3d::Zero(), up, 0.6)) << "no motion";

  SimulatorOptions slip = options;
  slip.squeeze_slip = true;
  const SimulationResult plain = run(0.5);
  const SimulationResult with = GraspSimulator(hand, slip).simulate(object, world_from_mesh, world_from_palm, q);
  EXPECT_EQ(with.outcome, GraspOutcome::kHeld) << with.str();
  EXPECT_EQ(with.contacts.size(), plain.contacts.size());
}

// An overhead pinch of a sphere of radius `r` resting on the table (world z = 0): the palm normal
// down, fingers along +x, the palm `x` along x from the centre and `h` above the top, the thumb's
// joints 12 and 13 at `j12`, `j13`, the rest straight. μ 0.6, 100 g.
SimulationResult pinch_sphere(double r, double x, double h, double j12, double j13, bool squeeze_slip) {
  const auto hand = HandModel::load(kHandYaml);
  const SimObject sphere = make_sim_object(make_sphere(r));
  Eigen::Isometry3d world_from_mesh = Eigen::Isometry3d::Identity();
  world_from_mesh.translation() = Eigen::Vector3d(0, 0, r);
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 0, -1);  // palm normal down
  R.col(1) = Eigen::Vector3d(0, 1, 0);   // thumb side
  R.col(2) = Eigen::Vector3d(1, 0, 0);   // fingers along +x
  Eigen::Isometry3d world_from_palm = Eigen::Isometry3d::Identity();
  world_from_palm.linear() = R;
  world_from_palm.translation() = Eigen::Vector3d(x, 0, 2 * r + 0.0111 + h);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand->num_joints());
  q[hand->joint_index("joint_12.0")] = j12;
  q[hand->joint_index("joint_13.0")] = j13;
  SimulatorOptions o;
  o.mass = 0.1;
  o.friction = 0.6;
  o.squeeze_slip = squeeze_slip;
  return GraspSimulator(hand, o).simulate(sphere, world_from_mesh, world_from_palm, q);
}

// A 7 cm sphere: the rigid quasi-static fingers hold it, but two of its five contacts lie on the
// upper half where the squeeze slides the fingertips up and off; without them the weight cannot be
// balanced. (Both cases found by a seeded search over palm poses and thumb joints.)
TEST(SimulatorSqueezeSlip, APinchedSphereSlipsWhenItsUpperContactsSlideOff) {
  const SimulationResult held = pinch_sphere(0.035, 0.0143, 0.0271, 0.774, -0.134, false);
  const SimulationResult slipped = pinch_sphere(0.035, 0.0143, 0.0271, 0.774, -0.134, true);
  ASSERT_EQ(held.outcome, GraspOutcome::kHeld) << held.str();
  EXPECT_EQ(slipped.outcome, GraspOutcome::kSlipped) << slipped.str();
  ASSERT_LT(slipped.contacts.size(), held.contacts.size());
  // Every contact that went faces up (mesh frame z up: the sphere's centre is the mesh origin).
  for (const GraspContact& c : held.contacts) {
    const bool kept = std::any_of(slipped.contacts.begin(), slipped.contacts.end(),
                                  [&](const GraspContact& k) { return (k.position - c.position).norm() < 1e-12; });
    if (!kept) EXPECT_GT(c.normal.z(), kSqueezeSlipMinNormalUp) << c.position.transpose();
  }
}

// A 5 cm sphere touched by one fingertip on its upper half: that contact slides off, and a grasp
// left with no contact is "slipped" (not "no contact": the hand did touch the object).
TEST(SimulatorSqueezeSlip, AGraspWhoseEveryContactSlidesOffSlips) {
  const SimulationResult rigid = pinch_sphere(0.025, -0.0252, 0.0032, 0.391, 0.212, false);
  ASSERT_EQ(rigid.contacts.size(), 1u) << rigid.str();
  EXPECT_GT(rigid.contacts[0].normal.z(), kSqueezeSlipMinNormalUp);
  const SimulationResult slid = pinch_sphere(0.025, -0.0252, 0.0032, 0.391, 0.212, true);
  EXPECT_EQ(slid.outcome, GraspOutcome::kSlipped) << slid.str();
  EXPECT_TRUE(slid.contacts.empty());
  EXPECT_NE(slid.detail.find("slides every contact up and off"), std::string::npos) << slid.detail;
}

TEST_F(SimulatorTest, CeresLiftSolverAgreesOnTheClearCases) {
  SimulatorOptions o = options;
  o.lift_solver = LiftSolver::kCeres;
  o.friction = 0.05;
  SimulationResult r = GraspSimulator(hand, o).simulate(object, world_from_mesh, world_from_palm, q);
  EXPECT_EQ(r.outcome, GraspOutcome::kSlipped) << r.str();
}

TEST_F(SimulatorTest, ClosingOnEmptySpaceHasNoContact) {
  Eigen::Isometry3d far = world_from_mesh;
  far.translation().x() += 0.6;
  SimulationResult r = GraspSimulator(hand, options).simulate(object, far, world_from_palm, q);
  EXPECT_EQ(r.outcome, GraspOutcome::kNoContact) << r.str();
  EXPECT_TRUE(r.contacts.empty());
  // The fingers closed all the way to their limits.
  EXPECT_NEAR(r.final_joints[hand->joint_index("joint_3.0")], hand->upper_limits()[hand->joint_index("joint_3.0")],
              1e-9);
}

TEST_F(SimulatorTest, PreshapeInsideTheObjectOrBelowTheTableCollides) {
  GraspSimulator sim(hand, options);
  Eigen::Isometry3d inside = world_from_palm;
  inside.translation() = Eigen::Vector3d(0.0, 0.0, 0.15);  // palm in the box, thumb above the table
  SimulationResult r = sim.simulate(object, world_from_mesh, inside, q);
  EXPECT_EQ(r.outcome, GraspOutcome::kCollision) << r.str();
  EXPECT_NE(r.detail.find("penetrates the object"), std::string::npos) << r.str();

  Eigen::Isometry3d below = world_from_palm;
  below.translation() = Eigen::Vector3d(0.5, 0.0, 0.02);  // away from the box, fingers down into the table
  r = sim.simulate(object, world_from_mesh, below, q);
  EXPECT_EQ(r.outcome, GraspOutcome::kCollision) << r.str();
  EXPECT_NE(r.detail.find("below the table"), std::string::npos) << r.detail;
}

TEST_F(SimulatorTest, SameInputSameOutputAcrossThreads) {
  GraspSimulator sim(hand, options);
  SimulationResult a = sim.simulate(object, world_from_mesh, world_from_palm, q);
  std::vector<SimulationResult> rs(8);
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < 8; ++i) rs[i] = sim.simulate(object, world_from_mesh, world_from_palm, q);
  for (const auto& b : rs) {
    EXPECT_EQ(a.outcome, b.outcome);
    EXPECT_EQ(a.final_joints, b.final_joints);
    ASSERT_EQ(a.contacts.size(), b.contacts.size());
    for (size_t c = 0; c < a.contacts.size(); ++c) EXPECT_EQ(a.contacts[c].position, b.contacts[c].position);
    EXPECT_EQ(a.epsilon, b.epsilon);
    EXPECT_EQ(a.worst_residual, b.worst_residual);
  }
}

TEST_F(SimulatorTest, WritesAPicture) {
  SimulationResult r = run(0.5);
  std::string path = std::string(::testing::TempDir()) + "/vg_grasp_picture.png";
  GraspPictureOptions po;
  po.title = r.str();
  write_grasp_png(path, *hand, box, world_from_mesh, world_from_palm, r.preshape_joints, r.final_joints, r.contacts,
                  po);
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in.good());
  char sig[8] = {0};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::remove(path.c_str());
}

TEST(SimulatorOptions, InvalidOptionsAreRejected) {
  SimulatorOptions o;
  o.friction = -0.1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("friction"), std::string::npos) << why;
  o = SimulatorOptions();
  o.mass = 0.0;
  o.density = 0.0;
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace voxgrasp
