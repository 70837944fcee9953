// Planning benchmarks: one evaluation of the MAP objective with its gradient (random weights,
// features cached), and the whole depth-image-to-plan pipeline with 4 starts. The classifier has
// either the paper's widths (nn/model_config.h defaults) or those of the shipped small config
// (configs/train/small/classifier.yaml), on the full-size encoder's 100-D latent.
#include <benchmark/benchmark.h>

#include "tools/bench/bench_scenes.h"

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "data/geometry/primitives.h"
#include "data/hand/hand_model.h"
#include "data/perception/perception.h"
#include "data/render/camera.h"
#include "data/render/renderer.h"
#include "data/render/sensor_noise.h"
#include "nn/gmm.h"
#include "nn/model_config.h"
#include "plan/objective.h"
#include "plan/plan_from_depth.h"
#include "plan/priors.h"

using namespace voxgrasp;

namespace {

using bench::source_dir;

// Arg 0: the paper's classifier widths; 1: those of configs/train/small/classifier.yaml.
GraspNetConfig bench_classifier_config(int widths) {
  GraspNetConfig c;
  if (widths == 1) {
    const YAML::Node cfg = YAML::LoadFile(source_dir() + "/configs/train/small/classifier.yaml");
    c = grasp_net_config_from_yaml(cfg["network"]);
    c.encoder = EncoderConfig{};
  }
  return c;
}

const char* widths_label(int widths) { return widths == 1 ? "small-config widths" : "paper widths"; }

Gmm bench_gmm() {
  Rng rng(1);
  const int d = 14;
  Eigen::MatrixXd means = Eigen::MatrixXd::Zero(2, d);
  means(0, 0) = -0.12;
  means(1, 2) = 0.15;
  std::vector<Eigen::MatrixXd> covs(2, 0.01 * Eigen::MatrixXd::Identity(d, d));
  return Gmm(Eigen::Vector2d(0.5, 0.5), means, covs);
}

// state.range(0): 0 = uniform, 1 = gmm, 2 = mdn; state.range(1): classifier widths (see above).
void BM_PlanObjectiveGrad(benchmark::State& state) {
  const int widths = static_cast<int>(state.range(1));
  GraspSuccessNet<float> net{bench_classifier_config(widths)};
  Mdn<float> mdn{MdnConfig{}};
  auto hand = HandModel::load(source_dir() + "/configs/hands/allegro.yaml");
  std::unique_ptr<GraspPrior<float>> prior;
  const int kind = static_cast<int>(state.range(0));
  if (kind == 0) prior = std::make_unique<UniformPrior<float>>(hand);
  if (kind == 1) prior = std::make_unique<GmmPrior<float>>(bench_gmm());
  if (kind == 2) prior = std::make_unique<MdnPrior<float>>(mdn);
  Rng rng(2);
  TensorF features(Shape{1, 100});
  for (Index i = 0; i < features.size(); ++i) features[i] = static_cast<float>(rng.normal());
  TensorF size(Shape{1, 3}, std::vector<float>{0.08f, 0.06f, 0.15f});
  prior->set_object(features, size, GraspType::kSide);
  PlanningObjective<float> obj(net, *prior);
  obj.set_object(features, size, GraspType::kSide);
  Eigen::VectorXd theta = prior->sample(rng), g(14);
  for (auto _ : state) {
    theta[0] += 1e-9;
    benchmark::DoNotOptimize(obj.evaluate(theta, &g));
    benchmark::DoNotOptimize(g.data());
  }
  state.SetLabel(std::string(prior_kind_name(prior->kind())) + ", " + widths_label(widths));
}
BENCHMARK(BM_PlanObjectiveGrad)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

// Depth image → perception → voxels → full-size encoder (random weights) → 4-start planning with
// the MDN prior and collision checks against the perceived geometry. Args: prior 0 mdn, 1 uniform;
// classifier widths (see above); L-BFGS-B solver 0 own, 1 reference (plan/lbfgsb_reference.h).
void BM_PlanFromDepth(benchmark::State& state) {
  const int widths = static_cast<int>(state.range(1));
  const bench::BoxScene& scene = bench::box_scene();
  auto hand = HandModel::load(source_dir() + "/configs/hands/allegro.yaml");
  PlanModels models;
  models.classifier = std::make_unique<GraspSuccessNet<float>>(bench_classifier_config(widths));
  models.classifier->eval();
  models.classifier->set_requires_grad(false);
  if (state.range(0) == 0) {
    models.mdn = std::make_unique<Mdn<float>>(MdnConfig{});
    models.prior = std::make_unique<MdnPrior<float>>(*models.mdn, hand->palm().normal);
  } else {
    models.prior = std::make_unique<UniformPrior<float>>(hand);
  }
  PlanFromDepthOptions opt;
  opt.planner.starts = 4;
  opt.planner.lbfgsb.solver = state.range(2) == 0 ? LbfgsbSolver::kOwn : LbfgsbSolver::kReference;
  DepthPlan plan;
  double perception = 0, encoder = 0, planning = 0, evals = 0;
  for (auto _ : state) {
    plan = plan_from_depth(scene.depth, scene.camera, *hand, models, opt);
    perception += plan.perception_seconds;
    encoder += plan.encoder_seconds;
    planning += plan.summary.seconds;
    evals += plan.summary.evaluations;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["perception_ms"] = 1e3 * perception / n;
  state.counters["encoder_ms"] = 1e3 * encoder / n;
  state.counters["planning_ms"] = 1e3 * planning / n;
  state.counters["evaluations"] = evals / n;
  state.counters["starts_run"] = plan.summary.starts_run;
  state.SetLabel(std::string(prior_kind_name(models.prior->kind())) + ", " + widths_label(widths) + ", " +
                 to_string(opt.planner.lbfgsb.solver));
}
BENCHMARK(BM_PlanFromDepth)->ArgsProduct({{0, 1}, {0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
