// The MAP planning objective: gradient checks (double) for every prior, the cached object branch
// against the full network, the priors' densities and samples, the bounds.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/gradcheck.h"
#include "core/ops_elementwise.h"
#include "data/hand/hand_model.h"
#include "nn/gmm.h"
#include "nn/grasp_condition.h"
#include "plan/bounds.h"
#include "plan/objective.h"
#include "plan/priors.h"

using namespace voxgrasp;

namespace {

std::shared_ptr<const HandModel> allegro() {
  return HandModel::load(std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml");
}

template <typename T>
Tensor<T> random_tensor(const Shape& s, Rng& rng, double scale = 1.0) {
  Tensor<T> t(s);
  for (Index i = 0; i < t.size(); ++i) t[i] = static_cast<T>(rng.normal(0.0, scale));
  return t;
}

// A 2-component, 14-D GMM with random full covariances around a side-like and an overhead-like mean.
Gmm random_gmm(Rng& rng) {
  const int d = 14;
  Eigen::MatrixXd means(2, d);
  std::vector<Eigen::MatrixXd> covs;
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < d; ++i) means(k, i) = rng.normal(0.0, 0.2);
    means(k, 2) = k == 0 ? -0.02 : 0.12;
    Eigen::MatrixXd a(d, d);
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) a(i, j) = rng.normal(0.0, 0.1);
    covs.push_back(a * a.transpose() + 0.05 * Eigen::MatrixXd::Identity(d, d));
  }
  Eigen::VectorXd w(2);
  w << 0.4, 0.6;
  return Gmm(w, means, covs);
}

struct SmallModels {
  GraspSuccessNet<double> net{GraspNetConfig::small()};
  Mdn<double> mdn{MdnConfig::small()};
  TensorD features, size;
  SmallModels() {
    Rng rng(11);
    net.eval();
    net.set_requires_grad(false);
    features = random_tensor<double>(Shape{1, GraspNetConfig::small().encoder.latent}, rng);
    size = TensorD(Shape{1, 3}, std::vector<double>{0.08, 0.06, 0.15});
  }
};

GradcheckReport check_objective(PlanningObjective<double>& obj, const Eigen::VectorXd& theta) {
  TensorD th(Shape{1, 14});
  for (int i = 0; i < 14; ++i) th[i] = theta[i];
  GradcheckOptions opt;
  opt.atol = 1e-6;
  opt.rtol = 1e-5;
  return gradcheck(
      "plan objective", [&](TapeD&, const std::vector<VarD>& in) { return obj.cost(in[0]); }, {{"theta", th}}, {}, opt);
}

Eigen::VectorXd random_theta(Rng& rng) {
  Eigen::VectorXd t(14);
  for (int i = 0; i < 14; ++i) t[i] = rng.normal(0.0, i < 3 ? 0.05 : 0.5);
  return t;
}

}  // namespace

TEST(PlanObjective, GradcheckWithMdnPrior) {
  SmallModels m;
  MdnPrior<double> prior(m.mdn);
  prior.set_object(m.features, m.size, GraspType::kSide);
  PlanningObjective<double> obj(m.net, prior);
  obj.set_object(m.features, m.size, GraspType::kSide);
  Rng rng(3);
  for (int t = 0; t < 3; ++t) {
    GradcheckReport r = check_objective(obj, random_theta(rng));
    EXPECT_TRUE(r.ok) << r.str();
    EXPECT_EQ(r.checked, 14);
  }
}

TEST(PlanObjective, GradcheckWithGmmPrior) {
  SmallModels m;
  Rng rng(5);
  GmmPrior<double> prior(random_gmm(rng));
  PlanningObjective<double> obj(m.net, prior);
  for (int t = 0; t < 3; ++t) {
    const GraspType type = t % 2 ? GraspType::kOverhead : GraspType::kSide;
    prior.set_object(m.features, m.size, type);
    obj.set_object(m.features, m.size, type);
    Eigen::VectorXd theta = prior.sample(rng);
    GradcheckReport r = check_objective(obj, theta);
    EXPECT_TRUE(r.ok) << r.str();
  }
}

TEST(PlanObjective, GradcheckWithUniformPrior) {
  SmallModels m;
  UniformPrior<double> prior(allegro());
  prior.set_object(m.features, m.size, GraspType::kSide);
  PlanningObjective<double> obj(m.net, prior);
  obj.set_object(m.features, m.size, GraspType::kSide);
  Rng rng(7);
  for (int t = 0; t < 3; ++t) {
    GradcheckReport r = check_objective(obj, prior.sample(rng));
    EXPECT_TRUE(r.ok) << r.str();
  }
}

// The cached object branch gives the same logit as the full network, and the cost is
// softplus(−logit) − λ log p with the prior's plain-double density.
TEST(PlanObjective, MatchesFullNetworkAndPriorDensity) {
  SmallModels m;
  MdnPrior<double> prior(m.mdn);
  prior.set_object(m.features, m.size, GraspType::kSide);
  ObjectiveOptions opt;
  opt.prior_weight = 0.5;
  PlanningObjective<double> obj(m.net, prior, opt);
  obj.set_object(m.features, m.size, GraspType::kSide);
  Rng rng(9);
  TapeD tape;
  for (int t = 0; t < 4; ++t) {
    Eigen::VectorXd theta = random_theta(rng);
    TensorD th(Shape{1, 14});
    for (int i = 0; i < 14; ++i) th[i] = theta[i];
    TensorD logits;
    const TensorD condition = grasp_condition<double>(Eigen::Vector3d(m.size[0], m.size[1], m.size[2]), 0,
                                                      m.net.config().size_dim, m.net.config().grasp_vector_version);
    m.net.logit_gradient(tape, m.features, condition, th, &logits);
    EXPECT_NEAR(obj.logit(theta), logits[0], 1e-12);
    const double l = logits[0];
    const double expected = std::log1p(std::exp(-l)) - 0.5 * prior.log_density(theta);
    Eigen::VectorXd g;
    EXPECT_NEAR(obj.evaluate(theta, &g), expected, 1e-9);
    EXPECT_NEAR(obj.evaluate(theta, nullptr), expected, 1e-9);
    EXPECT_EQ(g.size(), 14);
    EXPECT_NEAR(obj.success_probability(theta), 1.0 / (1.0 + std::exp(-l)), 1e-12);
  }
  EXPECT_EQ(obj.evaluations(), 8);
}

// The optimiser's path (the replayed fused double graph) equals the gradient-checked tape of the
// network's own layers, for every prior, with batch norm and input statistics that are not the
// identity; and an evaluation does not depend on the evaluations before it (bit for bit).
TEST(PlanObjective, ReplayedGraphEqualsTape) {
  SmallModels m;
  Rng rng(21);
  ASSERT_NE(m.net.find_buffer("config.input.std"), nullptr);
  for (auto* b : m.net.buffers()) {
    const bool positive =
        b->name.find("running_var") != std::string::npos || b->name.find("input.std") != std::string::npos;
    for (Index i = 0; i < b->value.size(); ++i) b->value[i] = positive ? rng.uniform(0.02, 2.0) : rng.normal(0.0, 0.3);
  }
  for (auto* p : m.net.parameters()) {
    if (p->name.find("gamma") != std::string::npos || p->name.find("beta") != std::string::npos)
      for (Index i = 0; i < p->value.size(); ++i) p->value[i] += rng.normal(0.0, 0.2);
  }
  MdnPrior<double> mdn(m.mdn);
  GmmPrior<double> gmm(random_gmm(rng));
  UniformPrior<double> uni(allegro());
  for (GraspPrior<double>* prior : std::vector<GraspPrior<double>*>{&mdn, &gmm, &uni}) {
    prior->set_object(m.features, m.size, GraspType::kSide);
    PlanningObjective<double> obj(m.net, *prior);
    obj.set_object(m.features, m.size, GraspType::kSide);
    ASSERT_TRUE(obj.fused()) << prior_kind_name(prior->kind());
    for (int t = 0; t < 5; ++t) {
      Eigen::VectorXd theta = t % 2 ? random_theta(rng) : prior->sample(rng);
      Eigen::VectorXd g_tape, g_fused;
      const double c_tape = obj.evaluate_on_tape(theta, &g_tape);
      const double c_fused = obj.evaluate(theta, &g_fused);
      EXPECT_NEAR(c_fused, c_tape, 1e-9 * (1 + std::abs(c_tape))) << prior_kind_name(prior->kind());
      EXPECT_LT((g_fused - g_tape).lpNorm<Eigen::Infinity>(), 1e-8 * (1 + g_tape.lpNorm<Eigen::Infinity>()))
          << prior_kind_name(prior->kind()) << "\n"
          << g_fused.transpose() << "\n"
          << g_tape.transpose();
      EXPECT_NEAR(obj.evaluate(theta, nullptr), c_tape, 1e-9 * (1 + std::abs(c_tape)));
      // A second objective that evaluates only this θ gives the same bits.
      PlanningObjective<double> other(m.net, *prior);
      other.set_object(m.features, m.size, GraspType::kSide);
      Eigen::VectorXd g_other;
      EXPECT_EQ(other.evaluate(theta, &g_other), c_fused);
      EXPECT_EQ(g_other, g_fused);
    }
  }
}

// A layer-norm classifier cannot be fused: evaluate() replays the network's own layers, which
// gives the bits of a fresh recording.
TEST(PlanObjective, LayerNormFallsBackToTape) {
  GraspNetConfig cfg = GraspNetConfig::small();
  cfg.norm = NormKind::Layer;
  GraspSuccessNet<double> net(cfg);
  Rng rng(23);
  GmmPrior<double> prior(random_gmm(rng));
  PlanningObjective<double> obj(net, prior);
  TensorD f = random_tensor<double>(Shape{1, cfg.encoder.latent}, rng);
  obj.set_object(f, TensorD(Shape{1, 3}, std::vector<double>{0.1, 0.1, 0.1}), GraspType::kSide);
  EXPECT_FALSE(obj.fused());
  Eigen::VectorXd theta = random_theta(rng), g1, g2;
  EXPECT_DOUBLE_EQ(obj.evaluate(theta, &g1), obj.evaluate_on_tape(theta, &g2));
  EXPECT_EQ(g1, g2);
}

TEST(PlanObjective, FloatObjectiveAgreesWithDouble) {
  SmallModels m;
  GraspSuccessNet<float> netf(GraspNetConfig::small());
  netf.copy_state_from(m.net);
  Mdn<float> mdnf(MdnConfig::small());
  mdnf.copy_state_from(m.mdn);
  MdnPrior<double> pd(m.mdn);
  MdnPrior<float> pf(mdnf);
  pd.set_object(m.features, m.size, GraspType::kSide);
  pf.set_object(m.features.cast<float>(), m.size.cast<float>(), GraspType::kSide);
  PlanningObjective<double> od(m.net, pd);
  PlanningObjective<float> of(netf, pf);
  od.set_object(m.features, m.size, GraspType::kSide);
  of.set_object(m.features.cast<float>(), m.size.cast<float>(), GraspType::kSide);
  Rng rng(13);
  Eigen::VectorXd theta = random_theta(rng), gd, gf;
  const double cd = od.evaluate(theta, &gd), cf = of.evaluate(theta, &gf);
  EXPECT_NEAR(cd, cf, 1e-4 * (1.0 + std::abs(cd)));
  EXPECT_LT((gd - gf).lpNorm<Eigen::Infinity>(), 1e-3 * (1.0 + gd.lpNorm<Eigen::Infinity>()));
}

// An ensemble's logit is the mean of its members' logits; its replayed graph equals its tape and
// its tape's gradient checks; a member that takes other inputs is refused.
TEST(PlanObjective, EnsembleLogitIsTheMembersMean) {
  SmallModels m;
  GraspNetConfig cfg = GraspNetConfig::small();
  cfg.seed = 77;  // other weights, the same encoder
  GraspSuccessNet<double> other(cfg);
  other.eval();
  other.set_requires_grad(false);
  MdnPrior<double> prior(m.mdn);
  prior.set_object(m.features, m.size, GraspType::kOverhead);
  PlanningObjective<double> first(m.net, prior), second(other, prior), both(m.net, {&other}, prior);
  for (auto* o : {&first, &second, &both}) o->set_object(m.features, m.size, GraspType::kOverhead);
  ASSERT_TRUE(both.fused());
  Rng rng(31);
  double spread = 0.0;
  for (int t = 0; t < 5; ++t) {
    const Eigen::VectorXd theta = random_theta(rng);
    const double a = first.logit(theta), b = second.logit(theta);
    spread = std::max(spread, std::abs(a - b));
    EXPECT_NEAR(both.logit(theta), 0.5 * (a + b), 1e-12);
    const double expected = std::log1p(std::exp(-0.5 * (a + b))) - 0.5 * prior.log_density(theta);
    Eigen::VectorXd g_fused, g_tape;
    EXPECT_NEAR(both.evaluate(theta, &g_fused), expected, 1e-9);
    EXPECT_NEAR(both.evaluate_on_tape(theta, &g_tape), expected, 1e-9);
    EXPECT_LT((g_fused - g_tape).lpNorm<Eigen::Infinity>(), 1e-8 * (1 + g_tape.lpNorm<Eigen::Infinity>()));
    const GradcheckReport r = check_objective(both, theta);
    EXPECT_TRUE(r.ok) << r.str();
  }
  EXPECT_GT(spread, 1e-3);  // the members differ, so the mean is not either one's logit
  GraspNetConfig wide = GraspNetConfig::small();
  wide.theta_dim = 15;
  GraspSuccessNet<double> mismatched(wide);
  EXPECT_THROW(PlanningObjective<double>(m.net, {&mismatched}, prior), Error);
  EXPECT_THROW(PlanningObjective<double>(m.net, {nullptr}, prior), Error);
}

TEST(PlanObjective, RejectsBadInput) {
  SmallModels m;
  MdnPrior<double> prior(m.mdn);
  PlanningObjective<double> obj(m.net, prior);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(14), g;
  EXPECT_THROW(obj.evaluate(theta, &g), Error);  // no object yet
  EXPECT_THROW(obj.set_object(TensorD(Shape{1, 3}), m.size, GraspType::kSide), Error);
  EXPECT_THROW(prior.log_density(theta), Error);                              // prior's object not set
  EXPECT_THROW(obj.set_object(m.features, m.size, GraspType::kSide), Error);  // its probe needs the prior
  prior.set_object(m.features, m.size, GraspType::kSide);
  obj.set_object(m.features, m.size, GraspType::kSide);
  EXPECT_THROW(obj.evaluate(Eigen::VectorXd::Zero(13), &g), Error);
  EXPECT_THROW(prior_kind_from_string("flat"), Error);
  EXPECT_EQ(prior_kind_from_string("gmm"), PriorKind::kGmm);
}

TEST(PlanPriors, GmmSamplesFollowTheRequestedComponent) {
  Rng rng(17);
  GmmPrior<double> prior(random_gmm(rng));
  double side = 0.0, over = 0.0;
  for (int i = 0; i < 200; ++i) {
    prior.set_object(TensorD(Shape{1, 6}), TensorD(Shape{1, 3}, std::vector<double>{0.1, 0.1, 0.1}), GraspType::kSide);
    side += prior.sample(rng)[2];
    prior.set_object(TensorD(Shape{1, 6}), TensorD(Shape{1, 3}, std::vector<double>{0.1, 0.1, 0.1}),
                     GraspType::kOverhead);
    over += prior.sample(rng)[2];
  }
  EXPECT_NEAR(side / 200, -0.02, 0.05);
  EXPECT_NEAR(over / 200, 0.12, 0.05);
}

TEST(PlanPriors, UniformSupportAndConstantDensity) {
  auto hand = allegro();
  UniformPrior<double> prior(hand);
  prior.set_object(TensorD(Shape{1, 6}), TensorD(Shape{1, 3}, std::vector<double>{0.1, 0.05, 0.2}),
                   GraspType::kOverhead);
  Rng rng(19);
  Eigen::VectorXd t0 = prior.sample(rng), lo, hi;
  prior.support(t0, &lo, &hi);
  EXPECT_NEAR(hi[0] - lo[0], 0.1, 1e-12);
  EXPECT_NEAR(hi[4] - lo[4], 0.1 * M_PI, 1e-12);
  EXPECT_NEAR(hi[10] - lo[10], 0.1 * M_PI, 1e-12);
  const double c = -3 * std::log(0.1) - 11 * std::log(0.1 * M_PI);
  EXPECT_NEAR(prior.log_density(t0), c, 1e-9);
  EXPECT_NEAR(prior.log_density(Eigen::VectorXd(t0 + Eigen::VectorXd::Constant(14, 0.01))), c, 1e-9);
  // Overhead heuristic starts sit above the object's top face.
  EXPECT_GT(t0[2], 0.1);
}

TEST(PlanBounds, FromHandAndSize) {
  auto hand = allegro();
  Eigen::Vector3d size(0.1, 0.06, 0.2);
  BoundsOptions opt;
  opt.position_margin = 0.1;
  GraspBounds b = planning_bounds(*hand, size, opt);
  ASSERT_EQ(b.dims(), 14);
  EXPECT_NEAR(b.lower[0], -0.15, 1e-12);
  EXPECT_NEAR(b.upper[2], 0.2, 1e-12);
  EXPECT_NEAR(b.lower[2], -0.1, 1e-12);  // the table top: the palm stays above it
  opt.palm_above_table = false;
  EXPECT_NEAR(planning_bounds(*hand, size, opt).lower[2], -0.2, 1e-12);
  opt.palm_above_table = true;
  EXPECT_NEAR(b.lower[3], -M_PI, 1e-12);
  EXPECT_NEAR(b.upper[5], M_PI, 1e-12);
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(b.lower[6 + k], hand->preshape()[k].lower);
    EXPECT_EQ(b.upper[6 + k], hand->preshape()[k].upper);
  }
  Eigen::VectorXd far = Eigen::VectorXd::Constant(14, 10.0);
  EXPECT_FALSE(b.contains(far));
  EXPECT_TRUE(b.contains(b.clamp(far)));
  GraspBounds around = box_around(Eigen::VectorXd::Zero(14), 0.05, 0.1);
  GraspBounds both = intersect(b, around);
  EXPECT_NEAR(both.upper[0], 0.05, 1e-12);
  EXPECT_TRUE((both.lower.array() <= both.upper.array()).all());
  EXPECT_THROW(planning_bounds(*hand, Eigen::Vector3d(0.1, 0.0, 0.1)), Error);
}
