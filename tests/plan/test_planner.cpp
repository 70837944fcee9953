// Multi-start planning on a small classifier trained in the test on synthetic data in which the
// success probability depends smoothly on θ (CI stand-in for a trained model): planning raises the
// probability from its initialisation, stays inside its bounds, and replaces colliding results.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/ops_reduce.h"
#include "data/hand/hand_model.h"
#include "data/hand/heuristic_planner.h"
#include "nn/gmm.h"
#include "nn/optim.h"
#include "plan/planner.h"

using namespace voxgrasp;

namespace {

std::shared_ptr<const HandModel> allegro() {
  return HandModel::load(std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml");
}

const Eigen::Vector3d kSize(0.08, 0.06, 0.16);

// Synthetic truth: log-odds 3.5 − ¼ Σ ((θ_i − c_i) / w_i)², c the mean heuristic side grasp and w
// the per-entry spread (so the log-odds of the heuristic samples spread around 0).
struct Truth {
  Eigen::VectorXd c, w;
  double logit(const Eigen::VectorXd& t) const { return 3.5 - 0.25 * ((t - c).array() / w.array()).square().sum(); }
};

struct Trained {
  std::shared_ptr<const HandModel> hand = allegro();
  GraspNetConfig cfg;
  std::unique_ptr<GraspSuccessNet<float>> net;
  TensorF features;
  Truth truth;
  Eigen::MatrixXd data;    // [N, 14] training θ
  Eigen::VectorXd labels;  // [N]

  Trained() {
    cfg = GraspNetConfig::small();
    cfg.norm = NormKind::None;
    cfg.config_widths = {24, 16};
    cfg.head_widths = {24, 12};
    net = std::make_unique<GraspSuccessNet<float>>(cfg);
    Rng rng(101);
    features = TensorF(Shape{1, cfg.encoder.latent});
    for (Index i = 0; i < features.size(); ++i) features[i] = static_cast<float>(rng.normal());
    HeuristicPlanner heur(hand);
    const int n = 4096;
    data.resize(n, 14);
    for (int i = 0; i < n; ++i) data.row(i) = heur.sample(kSize, rng, 0).theta.transpose();
    truth.c = data.colwise().mean().transpose();
    truth.w = (data.rowwise() - truth.c.transpose()).array().square().colwise().mean().sqrt().transpose();
    labels.resize(n);
    for (int i = 0; i < n; ++i) {
      const double p = 1.0 / (1.0 + std::exp(-truth.logit(data.row(i).transpose())));
      labels[i] = rng.bernoulli(p) ? 1.0 : 0.0;
    }
    train(rng);
    net->eval();
  }

  void train(Rng& rng) {
    AdamOptions ao;
    ao.lr = 3e-3;
    Adam<float> opt(net->trainable_parameters(), ao);
    const int n = static_cast<int>(data.rows()), b = 128;
    TapeF tape;
    // The object input after the features: [size, grasp type] (side grasps, type 0).
    const int w = cfg.condition_dim();
    TensorF feat(Shape{b, cfg.encoder.latent}), size(Shape{b, w}), theta(Shape{b, 14}), y(Shape{b, 1});
    for (int r = 0; r < b; ++r) {
      for (int j = 0; j < cfg.encoder.latent; ++j) feat[r * cfg.encoder.latent + j] = features[j];
      for (int j = 0; j < 3; ++j) size[r * w + j] = static_cast<float>(kSize[j]);
    }
    net->train();
    for (int step = 0; step < 2500; ++step) {
      for (int r = 0; r < b; ++r) {
        const int i = static_cast<int>(rng.integer(0, n - 1));
        for (int j = 0; j < 14; ++j) theta[r * 14 + j] = static_cast<float>(data(i, j));
        y[r] = static_cast<float>(labels[i]);
      }
      tape.clear();
      opt.zero_grad();
      Var<float> loss = net->loss(net->forward_features(tape.constant(feat), tape.constant(size), tape.constant(theta)),
                                  tape.constant(y));
      tape.backward(loss);
      opt.step();
    }
  }
};

Trained& trained() {
  static Trained t;
  return t;
}

}  // namespace

// The planner's tests run with both L-BFGS-B solvers (plan/lbfgsb.h, plan/lbfgsb_reference.h).
class PlanPlannerSolvers : public testing::TestWithParam<LbfgsbSolver> {};
INSTANTIATE_TEST_SUITE_P(Solvers, PlanPlannerSolvers, testing::Values(LbfgsbSolver::kOwn, LbfgsbSolver::kReference),
                         [](const testing::TestParamInfo<LbfgsbSolver>& i) { return std::string(to_string(i.param)); });

// The toy model learned something: its probability correlates with the truth on held-out θ.
TEST(PlanPlanner, ToyClassifierLearnsTheTruth) {
  Trained& t = trained();
  GmmPrior<float> dummy(Gmm(Eigen::VectorXd::Ones(1), t.truth.c.transpose(), {Eigen::MatrixXd::Identity(14, 14)}));
  PlanningObjective<float> obj(*t.net, dummy);
  TensorF sz(Shape{1, 3}, std::vector<float>{0.08f, 0.06f, 0.16f});
  obj.set_object(t.features, sz, GraspType::kSide);
  EXPECT_TRUE(obj.fused());
  Rng rng(5);
  HeuristicPlanner heur(t.hand);
  double good = 0, bad = 0;
  int ng = 0, nb = 0;
  for (int i = 0; i < 400; ++i) {
    Eigen::VectorXd th = heur.sample(kSize, rng, 0).theta;
    const double p = obj.success_probability(th);
    if (t.truth.logit(th) > 0.5) {
      good += p;
      ++ng;
    }
    if (t.truth.logit(th) < -1.5) {
      bad += p;
      ++nb;
    }
  }
  ASSERT_GT(ng, 10);
  ASSERT_GT(nb, 10);
  EXPECT_GT(good / ng, bad / nb + 0.2) << "mean p on good " << good / ng << ", on bad " << bad / nb;
}

// Planning raises p in at least 90% of the starts and keeps every start inside its bounds, with
// the uniform prior (starts from the heuristic planner, box ±0.05 m / ±0.05π).
TEST_P(PlanPlannerSolvers, UniformPriorRaisesProbabilityInsideBounds) {
  Trained& t = trained();
  UniformPrior<float> prior(t.hand);
  PlannerOptions opt;
  opt.lbfgsb.solver = GetParam();
  opt.check_collisions = false;
  opt.starts = 4;
  int raised = 0, total = 0;
  for (int run = 0; run < 10; ++run) {
    opt.seed = 1000 + run;
    PlanSummary s = plan_grasp(*t.hand, *t.net, prior, t.features, kSize, nullptr, opt);
    ASSERT_TRUE(s) << s.str();
    EXPECT_EQ(s.starts_run, 4);
    EXPECT_TRUE(s.bounds.contains(s.theta, 1e-12));
    for (const PlanStart& r : s.starts) {
      ++total;
      EXPECT_TRUE(r.inside_bounds);
      // The uniform prior's support: within ±0.05 m / ±0.05π of the (unclamped) start.
      Eigen::VectorXd lo, hi;
      prior.support(r.theta0, &lo, &hi);
      EXPECT_TRUE(((r.theta.array() >= lo.array() - 1e-9) && (r.theta.array() <= hi.array() + 1e-9)).all());
      EXPECT_GE(r.probability, r.initial_probability - 1e-6);  // constant prior: descent on −log p
      if (r.probability > r.initial_probability + 1e-4) ++raised;
    }
    EXPECT_GE(s.success_probability, s.initial_probability);
  }
  EXPECT_GE(raised, 0.9 * total) << raised << " of " << total << " starts raised p";
}

// The same (p raised in at least 90% of the starts, every start inside its bounds) with a GMM
// prior fitted to the grasps the truth deems good.
TEST_P(PlanPlannerSolvers, GmmPriorRaisesProbabilityInsideBounds) {
  Trained& t = trained();
  std::vector<int> rows;
  for (int i = 0; i < t.data.rows(); ++i)
    if (t.labels[i] > 0.5) rows.push_back(i);
  Eigen::MatrixXd good(rows.size(), 14);
  for (size_t i = 0; i < rows.size(); ++i) good.row(static_cast<Index>(i)) = t.data.row(rows[i]);
  GmmOptions go;
  go.restarts = 2;
  GmmPrior<float> prior(Gmm::fit(good, go));
  PlannerOptions opt;
  opt.lbfgsb.solver = GetParam();
  opt.check_collisions = false;
  int raised = 0, total = 0;
  for (int run = 0; run < 8; ++run) {
    opt.seed = 2000 + run;
    PlanSummary s = plan_grasp(*t.hand, *t.net, prior, t.features, kSize, nullptr, opt);
    ASSERT_TRUE(s) << s.str();
    for (const PlanStart& r : s.starts) {
      ++total;
      EXPECT_TRUE(r.inside_bounds);
      EXPECT_TRUE(s.bounds.contains(r.theta, 1e-12));
      EXPECT_LE(r.cost, r.initial_cost + 1e-9);
      if (r.probability > r.initial_probability + 1e-4) ++raised;
    }
  }
  EXPECT_GE(raised, 0.9 * total) << raised << " of " << total << " starts raised p";
}

TEST_P(PlanPlannerSolvers, DeterministicForASeedWhateverTheThreads) {
  Trained& t = trained();
  UniformPrior<float> prior(t.hand);
  PlannerOptions opt;
  opt.lbfgsb.solver = GetParam();
  opt.check_collisions = false;
  opt.seed = 77;
  opt.threads = 1;
  PlanSummary a = plan_grasp(*t.hand, *t.net, prior, t.features, kSize, nullptr, opt);
  opt.threads = 2;
  PlanSummary b = plan_grasp(*t.hand, *t.net, prior, t.features, kSize, nullptr, opt);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

namespace {
// A solid box of cells filling the central part of the grid.
VoxelGrid box_grid() {
  VoxelGrid g;
  for (int i = 8; i < 24; ++i)
    for (int j = 10; j < 22; ++j)
      for (int k = 3; k < 29; ++k) g.at(i, j, k) = 1;
  return g;
}
// A side grasp with the palm frame's axes along the object's (identity rotation, palm normal +x)
// and every preshape joint mid-range, the palm at the object's centre.
Eigen::VectorXd mid_preshape_at_identity(const HandModel& hand) {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(14);
  theta.segment<3>(3) = grasp_vector_angles(hand, Eigen::Matrix3d::Identity(), GraspType::kSide);
  for (int k = 0; k < 8; ++k) theta[6 + k] = 0.5 * (hand.preshape()[k].lower + hand.preshape()[k].upper);
  return theta;
}
}  // namespace

TEST(PlanPlanner, PerceivedSceneCollisions) {
  auto hand = allegro();
  TablePlane low;
  low.offset = 5.0;  // z = −5 m: out of the way
  PerceivedScene scene(box_grid(), kSize, low);
  EXPECT_GT(scene.triangles(), 0);
  HandWorkspace ws;
  Eigen::VectorXd theta = mid_preshape_at_identity(*hand);
  // Palm at the object's centre: collides with the object.
  HandCollision c = scene.collision(*hand, theta, GraspType::kSide, 0.002, &ws);
  EXPECT_TRUE(c);
  EXPECT_FALSE(c.with_table);
  // Far above the object: free.
  theta[2] = 0.6;
  EXPECT_FALSE(scene.collision(*hand, theta, GraspType::kSide, 0.002, &ws));
  // Far beside the object but below the table: collides with the table.
  theta[0] = 0.5;
  theta[2] = -0.3;
  PerceivedScene resting(box_grid(), kSize);  // table at z = −size.z / 2
  c = resting.collision(*hand, theta, GraspType::kSide, 0.002, &ws);
  EXPECT_TRUE(c);
  EXPECT_TRUE(c.with_table);
  // An empty grid keeps the table (voxel geometry); the box geometry is the box whatever the grid.
  PerceivedSceneOptions voxels;
  voxels.geometry = PerceivedGeometry::kVoxels;
  PerceivedScene empty(VoxelGrid{}, kSize, voxels);
  EXPECT_EQ(empty.triangles(), 0);
  EXPECT_TRUE(empty.collision(*hand, theta, GraspType::kSide, 0.002, &ws));
  EXPECT_EQ(PerceivedScene(VoxelGrid{}, kSize).triangles(), 12);
}

// box_margin grows the box's sides and top: a palm a few millimetres beside the plain box is free,
// and collides once the box has grown by a centimetre; a negative margin is refused.
TEST(PlanPlanner, BoxMarginGrowsTheSidesAndTop) {
  auto hand = allegro();
  TablePlane low;
  low.offset = 5.0;
  PerceivedScene plain(VoxelGrid{}, kSize, low);
  PerceivedSceneOptions grown_options;
  grown_options.box_margin = 0.01;
  PerceivedScene grown(VoxelGrid{}, kSize, low, grown_options);
  HandWorkspace ws;
  for (int axis : {0, 2}) {  // approach along +x (a side) and +z (the top)
    Eigen::VectorXd theta = mid_preshape_at_identity(*hand);
    double first_hit = -1.0;
    for (double d = 0.4; d > 0.0; d -= 0.001) {
      theta[axis] = d;
      if (plain.collision(*hand, theta, GraspType::kSide, 0.0, &ws)) {
        first_hit = d;
        break;
      }
    }
    ASSERT_GT(first_hit, 0.0) << "axis " << axis;
    theta[axis] = first_hit + 0.004;
    EXPECT_FALSE(plain.collision(*hand, theta, GraspType::kSide, 0.0, &ws)) << "axis " << axis;
    EXPECT_TRUE(grown.collision(*hand, theta, GraspType::kSide, 0.0, &ws)) << "axis " << axis;
    theta[axis] = first_hit + 0.02;
    EXPECT_FALSE(grown.collision(*hand, theta, GraspType::kSide, 0.0, &ws)) << "axis " << axis;
  }
  PerceivedSceneOptions bad;
  bad.box_margin = -0.001;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("box_margin"), std::string::npos) << why;
}

// The box stands for the side the camera did not see; the partial grid does not.
TEST(PlanPlanner, BoxGeometryCoversTheUnseenSide) {
  auto hand = allegro();
  VoxelGrid front;  // only the cells with i < 10 (object x below about -size.x/4) were seen
  for (int i = 3; i < 10; ++i)
    for (int j = 3; j < 29; ++j)
      for (int k = 3; k < 29; ++k) front.at(i, j, k) = 1;
  TablePlane low;
  low.offset = 5.0;
  PerceivedSceneOptions voxels;
  voxels.geometry = PerceivedGeometry::kVoxels;
  const PerceivedScene seen(front, kSize, low, voxels), box(front, kSize, low);
  Eigen::VectorXd theta = mid_preshape_at_identity(*hand);
  HandWorkspace ws;
  // Move the hand along +x from the centre: some position is inside the box but clear of the seen cells.
  bool voxel_free_box_hit = false;
  for (double x = 0.0; x <= 0.5 * kSize.x() && !voxel_free_box_hit; x += 0.005) {
    theta[0] = x;
    voxel_free_box_hit = !seen.collision(*hand, theta, GraspType::kSide, 0.0, &ws) &&
                         box.collision(*hand, theta, GraspType::kSide, 0.0, &ws);
  }
  EXPECT_TRUE(voxel_free_box_hit) << "no palm position inside the box but outside the seen cells";
}

// table_clearance keeps every shape that far above the table.
TEST(PlanPlanner, TableClearanceIsKept) {
  auto hand = allegro();
  Eigen::VectorXd theta = mid_preshape_at_identity(*hand);
  theta[0] = 0.5;  // far beside the object
  theta[2] = 0.3;
  HandWorkspace ws;
  PerceivedSceneOptions none;
  none.table_clearance = 0.0;
  const PerceivedScene without(box_grid(), kSize, none);
  // Lower the hand until it touches the table (z = -size.z/2) without the clearance.
  ASSERT_FALSE(without.collision(*hand, theta, GraspType::kSide, 0.0, &ws));
  while (!without.collision(*hand, theta, GraspType::kSide, 0.0, &ws) && theta[2] > -0.5) theta[2] -= 0.0005;
  theta[2] += 0.003;  // 2.5-3 mm above the table
  EXPECT_FALSE(without.collision(*hand, theta, GraspType::kSide, 0.0, &ws));
  PerceivedSceneOptions five;
  five.table_clearance = 0.005;
  const PerceivedScene with(box_grid(), kSize, five);
  HandCollision c = with.collision(*hand, theta, GraspType::kSide, 0.0, &ws);
  EXPECT_TRUE(c);
  EXPECT_TRUE(c.with_table);
  theta[2] += 0.005;
  EXPECT_FALSE(with.collision(*hand, theta, GraspType::kSide, 0.0, &ws));
  five.table_clearance = -0.001;
  EXPECT_THROW(PerceivedScene(box_grid(), kSize, five), Error);
}

// With the barrier every start that begins collision-free ends collision-free.
TEST_P(PlanPlannerSolvers, CollisionBarrierKeepsStartsFree) {
  Trained& t = trained();
  UniformPrior<float> prior(t.hand);
  PerceivedScene scene(box_grid(), kSize);
  PlannerOptions opt;
  opt.lbfgsb.solver = GetParam();
  opt.seed = 5;
  opt.starts = 6;
  PlanSummary s = plan_grasp(*t.hand, *t.net, prior, t.features, kSize, &scene, opt);
  HandWorkspace ws;
  int free_starts = 0;
  for (const PlanStart& r : s.starts) {
    if (scene.collision(*t.hand, r.theta0, GraspType::kSide, opt.collision_tolerance, &ws)) continue;
    ++free_starts;
    EXPECT_FALSE(scene.collision(*t.hand, r.theta, GraspType::kSide, opt.collision_tolerance, &ws))
        << "start " << r.index;
    EXPECT_FALSE(r.collision);
  }
  EXPECT_GT(free_starts, 0);
}

// A table 8 mm above the object's bottom: the heuristic's side grasps (the uniform prior's
// starts), which clear the real table by 5 mm, meet it. With start_lift the starts that meet only
// the table are raised off it, straight up and by whole millimetres; without, they collide (one
// draw each). A start that also meets the object stays where it was drawn.
TEST_P(PlanPlannerSolvers, StartsThatMeetOnlyTheTableAreLiftedOffIt) {
  Trained& t = trained();
  UniformPrior<float> prior(t.hand);
  TablePlane raised;
  raised.offset = 0.5 * kSize.z() - 0.008;  // z = −size.z / 2 + 8 mm
  PerceivedScene scene(box_grid(), kSize, raised);
  PlannerOptions opt;
  opt.lbfgsb.solver = GetParam();
  opt.seed = 11;
  opt.starts = 8;
  opt.start_draws = 1;
  opt.max_replacements = 0;
  opt.start_lift = 0.0;
  const PlanSummary unlifted = plan_grasp(*t.hand, *t.net, prior, t.features, kSize, &scene, opt);
  opt.start_lift = 0.02;
  const PlanSummary lifted = plan_grasp(*t.hand, *t.net, prior, t.features, kSize, &scene, opt);
  ASSERT_EQ(unlifted.starts.size(), lifted.starts.size());
  HandWorkspace ws;
  int raised_free = 0;
  for (size_t i = 0; i < lifted.starts.size(); ++i) {
    const Eigen::VectorXd& drawn = unlifted.starts[i].theta0;
    const Eigen::VectorXd& start = lifted.starts[i].theta0;
    EXPECT_EQ(start.tail<11>(), drawn.tail<11>()) << "start " << i;
    EXPECT_EQ(start.head<2>(), drawn.head<2>()) << "start " << i;
    const bool drawn_collides =
        static_cast<bool>(scene.collision(*t.hand, drawn, GraspType::kSide, opt.collision_tolerance, &ws));
    const bool start_collides =
        static_cast<bool>(scene.collision(*t.hand, start, GraspType::kSide, opt.collision_tolerance, &ws));
    if (start[2] == drawn[2]) {
      EXPECT_EQ(start_collides, drawn_collides) << "start " << i;
      continue;
    }
    ++raised_free;
    EXPECT_TRUE(drawn_collides) << "start " << i << " was free and was moved";
    EXPECT_FALSE(start_collides) << "start " << i;
    const double lift_mm = 1000.0 * (start[2] - drawn[2]);
    EXPECT_GE(lift_mm, 1.0 - 1e-6) << "start " << i;
    EXPECT_LE(lift_mm, 20.0 + 1e-6) << "start " << i;
    EXPECT_NEAR(lift_mm, std::round(lift_mm), 1e-6) << "start " << i;
    // Lifted free, the start runs with the barrier: its result is free too.
    EXPECT_FALSE(lifted.starts[i].collision) << "start " << i;
  }
  EXPECT_GT(raised_free, 0) << "no drawn start met only the raised table: the test does not test the lift";
  opt.start_lift = -0.001;
  EXPECT_THROW(plan_grasp(*t.hand, *t.net, prior, t.features, kSize, &scene, opt), Error);
}

// Every start collides (a table above everything): 5 replacements, status kCollision.
TEST_P(PlanPlannerSolvers, CollidingResultsAreReplacedAtMostFiveTimes) {
  Trained& t = trained();
  UniformPrior<float> prior(t.hand);
  TablePlane high;
  high.normal = Eigen::Vector3d::UnitZ();
  high.offset = -5.0;  // the plane z = 5 m: every link is below it
  PerceivedScene scene(box_grid(), kSize, high);
  PlannerOptions opt;
  opt.lbfgsb.solver = GetParam();
  opt.seed = 3;
  PlanSummary s = plan_grasp(*t.hand, *t.net, prior, t.features, kSize, &scene, opt);
  EXPECT_EQ(s.status, PlanStatus::kCollision) << s.str();
  EXPECT_FALSE(s);
  EXPECT_EQ(s.replacements, 5);
  EXPECT_EQ(s.starts_run, 9);
  // No start had a collision-free draw, so each was optimised without the barrier (the barrier
  // would make its cost +inf from the start): every start ran L-BFGS-B from a finite cost.
  for (const PlanStart& r : s.starts) {
    EXPECT_NE(r.status, LbfgsbStatus::kInvalidInput) << "start " << r.index;
    EXPECT_TRUE(std::isfinite(r.initial_cost)) << "start " << r.index;
    EXPECT_GT(r.evaluations, 0) << "start " << r.index;
    EXPECT_TRUE(r.collision) << "start " << r.index;
  }
  // A realistic scene: the chosen result is collision-free when the status says so.
  PerceivedScene real(box_grid(), kSize);
  PlanSummary r = plan_grasp(*t.hand, *t.net, prior, t.features, kSize, &real, opt);
  EXPECT_LE(r.replacements, 5);
  EXPECT_EQ(r.starts_run, 4 + r.replacements);
  if (r) {
    HandWorkspace ws;
    EXPECT_FALSE(real.collision(*t.hand, r.theta, GraspType::kSide, opt.collision_tolerance, &ws));
  }
}

TEST(PlanPlanner, RejectsBadOptions) {
  Trained& t = trained();
  UniformPrior<float> prior(t.hand);
  PlannerOptions opt;
  opt.starts = 0;
  EXPECT_THROW(plan_grasp(*t.hand, *t.net, prior, t.features, kSize, nullptr, opt), Error);
  opt.starts = 2;
  EXPECT_THROW(plan_grasp(*t.hand, *t.net, prior, t.features, kSize, nullptr, opt), Error);  // no scene
}

// ---- the depth-image pipeline ----

#include <filesystem>

#include "data/geometry/primitives.h"
#include "data/perception/perception.h"
#include "data/render/renderer.h"
#include "plan/objective.h"
#include "plan/plan_from_depth.h"
#include "plan/plan_picture.h"
#include "tests/plan/random_models.h"

namespace {

// A 12 x 8 x 14 cm box on the table seen from 0.7 m at 50° elevation (noise-free); with
// `visible` false the box is placed far outside the view (table only).
struct DepthScene {
  Camera camera;
  DepthImage depth;
  explicit DepthScene(bool visible = true) {
    const Eigen::Vector3d size(0.12, 0.08, 0.14);
    DepthRenderer renderer(make_box(size));
    const double e = 50 * M_PI / 180;
    const Eigen::Vector3d target(0, 0, 0.07);
    camera.world_from_camera = look_at(target + 0.7 * Eigen::Vector3d(std::cos(e), 0.0, std::sin(e)), target);
    camera.has_pose = true;
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    world_from_object.translation() = visible ? Eigen::Vector3d(0, 0, 0.07) : Eigen::Vector3d(50, 50, 0.07);
    depth = renderer.render_full(camera, world_from_object).depth;
  }
};

// The default perception (PCL's table fit, our clustering), as datagen uses it.
PlanFromDepthOptions default_options() { return PlanFromDepthOptions{}; }

// Small random-weight models for a 32³ grid, saved as the models folder layout.
std::string write_small_models(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("voxgrasp_plan_test_" + name);
  fs::remove_all(dir);
  test::write_random_plan_models(dir);
  return dir.string();
}

}  // namespace

class PlanFromDepthSolvers : public testing::TestWithParam<LbfgsbSolver> {};
INSTANTIATE_TEST_SUITE_P(Solvers, PlanFromDepthSolvers, testing::Values(LbfgsbSolver::kOwn, LbfgsbSolver::kReference),
                         [](const testing::TestParamInfo<LbfgsbSolver>& i) { return std::string(to_string(i.param)); });

TEST_P(PlanFromDepthSolvers, PlansFromARenderedImage) {
  auto hand = allegro();
  const DepthScene scene;
  const std::string dir = write_small_models(std::string("ok_") + to_string(GetParam()));
  PlanModels models = load_plan_models(dir, PriorKind::kMdn, hand);
  PlanFromDepthOptions opt = default_options();
  opt.planner.lbfgsb.solver = GetParam();
  DepthPlan plan = plan_from_depth(scene.depth, scene.camera, *hand, models, opt);
  ASSERT_NE(plan.summary.status, PlanStatus::kFailed) << plan.summary.str();
  EXPECT_NEAR(plan.perception.size.z(), 0.14, 0.02);
  EXPECT_GT(plan.voxels.count(), 50);
  EXPECT_TRUE(plan.summary.bounds.contains(plan.summary.theta, 1e-12));
  // The palm poses in the three frames agree.
  const Eigen::Isometry3d w =
      scene.camera.world_from_camera * plan.perception.camera_from_object * plan.object_from_palm;
  EXPECT_LT((w.matrix() - plan.world_from_palm.matrix()).norm(), 1e-9);
  EXPECT_EQ(plan.joints.size(), hand->num_joints());
  const std::string png = dir + "/plan.png";
  write_plan_png(png, scene.depth, scene.camera.intrinsics, *hand, plan.camera_from_palm, plan.joints,
                 plan.perception.object_points, "test");
  EXPECT_TRUE(std::filesystem::file_size(png) > 1000);
}

// classifier_2.h5, classifier_3.h5 in the models folder are an ensemble with classifier.h5 (read
// while the numbers run on); a member after a gap, or with another encoder, is refused by name.
TEST(PlanFromDepth, EnsembleMembersAreReadAndChecked) {
  namespace fs = std::filesystem;
  auto hand = allegro();
  const fs::path dir = write_small_models("ensemble");
  GraspNetConfig gc = GraspNetConfig::small();
  gc.encoder.grid = 32;
  for (int k : {2, 3}) {
    gc.seed = 100 + static_cast<std::uint64_t>(k);
    GraspSuccessNet<float> net(gc);
    const std::string path = (dir / ("classifier_" + std::to_string(k) + ".h5")).string();
    save_checkpoint(path, GraspSuccessNet<float>::kKind, net.config_yaml(), net);
  }
  PlanModels models = load_plan_models(dir.string(), PriorKind::kMdn, hand);
  ASSERT_EQ(models.ensemble.size(), 2u);
  EXPECT_EQ(models.others().size(), 2u);
  const DepthScene scene;
  DepthPlan plan = plan_from_depth(scene.depth, scene.camera, *hand, models, default_options());
  ASSERT_NE(plan.summary.status, PlanStatus::kFailed) << plan.summary.str();
  // The planner's reported p is the ensemble's: σ of the mean of the three members' logits.
  const EncodedObject obj =
      encode_object(*models.classifier, plan.voxels, plan.perception, default_options().planner.scene, "test");
  TensorF size(Shape{1, 3});
  for (int i = 0; i < 3; ++i) size[i] = static_cast<float>(plan.perception.size[i]);
  models.prior->set_object(obj.features, size, GraspType::kSide);
  PlanningObjective<float> single(*models.classifier, *models.prior);
  PlanningObjective<float> ensemble(*models.classifier, models.others(), *models.prior);
  for (auto* o : {&single, &ensemble}) o->set_object(obj.features, size, GraspType::kSide);
  EXPECT_NEAR(plan.summary.success_probability, ensemble.success_probability(plan.summary.theta), 1e-5);
  EXPECT_GT(std::abs(single.logit(plan.summary.theta) - ensemble.logit(plan.summary.theta)), 1e-4);
  // A member after a gap (no classifier_4.h5).
  GraspSuccessNet<float> fifth(gc);
  save_checkpoint((dir / "classifier_5.h5").string(), GraspSuccessNet<float>::kKind, fifth.config_yaml(), fifth);
  try {
    load_plan_models(dir.string(), PriorKind::kMdn, hand);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("classifier_5.h5 is an ensemble member after a gap"), std::string::npos)
        << e.what();
  }
  fs::remove(dir / "classifier_5.h5");
  // A member trained on another autoencoder.
  gc.encoder.seed = 9;
  GraspSuccessNet<float> foreign(gc);
  save_checkpoint((dir / "classifier_3.h5").string(), GraspSuccessNet<float>::kKind, foreign.config_yaml(), foreign);
  try {
    load_plan_models(dir.string(), PriorKind::kMdn, hand);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("classifier_3.h5 carries another encoder"), std::string::npos) << e.what();
  }
}

TEST(PlanFromDepth, BadInputGivesOneClearError) {
  auto hand = allegro();
  const std::string dir = write_small_models("bad");
  // Models missing from the folder.
  const std::string empty = dir + "/empty";
  std::filesystem::create_directories(empty);
  try {
    load_plan_models(empty, PriorKind::kMdn, hand);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("classifier.h5 is missing"), std::string::npos) << e.what();
  }
  try {
    load_plan_models(dir, PriorKind::kGmm, hand);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gmm.h5 is missing"), std::string::npos) << e.what();
  }
  PlanModels models = load_plan_models(dir, PriorKind::kMdn, hand);
  const PlanFromDepthOptions opt = default_options();
  // No object above the table.
  const DepthScene table_only(false);
  try {
    plan_from_depth(table_only.depth, table_only.camera, *hand, models, opt);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no object"), std::string::npos) << e.what();
  }
  // A camera that does not match the image.
  const DepthScene scene;
  Camera wrong = scene.camera;
  wrong.intrinsics.width = 640;
  wrong.intrinsics.height = 480;
  wrong.intrinsics.cx = 320;
  wrong.intrinsics.cy = 240;
  try {
    plan_from_depth(scene.depth, wrong, *hand, models, opt);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
}
