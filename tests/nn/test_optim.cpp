// Optimizers (hand-computed steps, convergence on a quadratic) and learning-rate schedules.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/error.h"
#include "nn/optim.h"
#include "nn/schedule.h"

namespace voxgrasp {
namespace {

// One scalar parameter w = 1 with the given gradient sequence; returns w after each step.
template <typename Opt, typename Options>
std::vector<double> run(const Options& o, const std::vector<double>& grads) {
  ParameterD p("w", TensorD(Shape{1}, 1.0));
  Opt opt({&p}, o);
  std::vector<double> out;
  for (double g : grads) {
    opt.zero_grad();
    p.grad[0] = g;
    opt.step();
    out.push_back(p.value[0]);
  }
  return out;
}

TEST(Sgd, PlainMomentumNesterovAndWeightDecayMatchHandComputation) {
  SgdOptions plain;
  plain.lr = 0.1;
  auto w = run<Sgd<double>>(plain, {0.5, 0.5});
  EXPECT_DOUBLE_EQ(w[0], 0.95);
  EXPECT_DOUBLE_EQ(w[1], 0.9);
  SgdOptions mom = plain;
  mom.momentum = 0.9;
  w = run<Sgd<double>>(mom, {0.5, 0.5});
  EXPECT_NEAR(w[0], 0.95, 1e-15);   // v = 0.5
  EXPECT_NEAR(w[1], 0.855, 1e-15);  // v = 0.95
  SgdOptions nes = mom;
  nes.nesterov = true;
  w = run<Sgd<double>>(nes, {0.5, 0.5});
  EXPECT_NEAR(w[0], 1 - 0.1 * (0.5 + 0.9 * 0.5), 1e-15);
  EXPECT_NEAR(w[1], w[0] - 0.1 * (0.5 + 0.9 * 0.95), 1e-15);
  SgdOptions wd = plain;
  wd.weight_decay = 0.1;
  w = run<Sgd<double>>(wd, {0.5});
  EXPECT_NEAR(w[0], 1 - 0.1 * (0.5 + 0.1), 1e-15);
  SgdOptions bad = plain;
  bad.nesterov = true;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  ParameterD p("w", TensorD(Shape{1}, 1.0));
  EXPECT_THROW(Sgd<double>({&p}, bad), Error);
}

TEST(Adam, StepsMatchHandComputation) {
  AdamOptions o;
  o.lr = 0.01;
  const auto w = run<Adam<double>>(o, {0.5, -0.25});
  // Step 1: m̂ = g, v̂ = g², so w moves by lr (up to eps).
  EXPECT_NEAR(w[0], 1 - 0.01, 1e-9);
  const double m = 0.9 * 0.05 + 0.1 * -0.25, v = 0.999 * 0.00025 + 0.001 * 0.0625;
  const double mhat = m / (1 - 0.81), vhat = v / (1 - 0.999 * 0.999);
  EXPECT_NEAR(w[1], w[0] - 0.01 * mhat / (std::sqrt(vhat) + 1e-8), 1e-12);
  AdamOptions dec = o;
  dec.weight_decay = 0.5;
  dec.decoupled = true;
  const auto w2 = run<Adam<double>>(dec, {0.5});
  EXPECT_NEAR(w2[0], 1 - 0.01 * 0.5 - 0.01, 1e-9);
}

TEST(Optimizers, MinimiseAQuadratic) {
  const TensorD target(Shape{3}, {0.3, -1.2, 2.0});
  auto solve = [&](Optimizer<double>& opt, ParameterD& p, int steps) {
    for (int i = 0; i < steps; ++i) {
      opt.zero_grad();
      for (int j = 0; j < 3; ++j) p.grad[j] = 2 * (p.value[j] - target[j]);
      opt.step();
    }
    double err = 0;
    for (int j = 0; j < 3; ++j) err = std::max(err, std::abs(p.value[j] - target[j]));
    return err;
  };
  ParameterD a("a", TensorD::zeros(Shape{3})), b("b", TensorD::zeros(Shape{3})), c("c", TensorD::zeros(Shape{3}));
  SgdOptions so;
  so.lr = 0.05;
  so.momentum = 0.9;
  Sgd<double> sgd({&a}, so);
  so.nesterov = true;
  Sgd<double> nes({&b}, so);
  AdamOptions ao;
  ao.lr = 0.05;
  Adam<double> adam({&c}, ao);
  EXPECT_LT(solve(sgd, a, 300), 1e-4);
  EXPECT_LT(solve(nes, b, 300), 1e-4);
  EXPECT_LT(solve(adam, c, 2000), 1e-3);
  EXPECT_EQ(adam.steps(), 2000);
}

TEST(Optimizers, FromYaml) {
  ParameterD p("w", TensorD(Shape{1}, 1.0));
  auto sgd = make_optimizer<double>(
      YAML::Load("{type: sgd, lr: 0.1, momentum: 0.9, schedule: multistep, milestones: [2]}"), {&p});
  p.grad[0] = 0.5;
  sgd->step();
  sgd->step();
  EXPECT_NEAR(p.value[0], 0.855, 1e-15);  // same as the hand-computed momentum steps
  EXPECT_NE(dynamic_cast<Adam<double>*>(make_optimizer<double>(YAML::Load("{type: adam}"), {&p}).get()), nullptr);
  EXPECT_THROW(make_optimizer<double>(YAML::Load("{type: rmsprop}"), {&p}), Error);
  EXPECT_THROW(make_optimizer<double>(YAML::Load("{type: adam, momentum: 0.9}"), {&p}), Error);
}

TEST(Schedules, StepAndMultiStep) {
  StepLr step(1e-3, 30, 0.1);
  EXPECT_DOUBLE_EQ(step.lr(0), 1e-3);
  EXPECT_DOUBLE_EQ(step.lr(29), 1e-3);
  EXPECT_NEAR(step.lr(30), 1e-4, 1e-18);
  EXPECT_NEAR(step.lr(89), 1e-5, 1e-18);
  MultiStepLr ms(1e-3, {20, 80}, 0.1);
  EXPECT_DOUBLE_EQ(ms.lr(19), 1e-3);
  EXPECT_NEAR(ms.lr(20), 1e-4, 1e-18);
  EXPECT_NEAR(ms.lr(79), 1e-4, 1e-18);
  EXPECT_NEAR(ms.lr(80), 1e-5, 1e-18);
  EXPECT_NEAR(ms.lr(99), 1e-5, 1e-18);
  EXPECT_THROW(MultiStepLr(1e-3, {80, 20}), Error);
  EXPECT_THROW(StepLr(1e-3, 0), Error);
  auto y = lr_schedule_from_yaml(YAML::Load("{lr: 0.01, schedule: multistep, milestones: [2, 4]}"));
  EXPECT_NEAR(y->lr(3), 1e-3, 1e-15);
  auto c = lr_schedule_from_yaml(YAML::Load("{lr: 0.02}"));
  EXPECT_DOUBLE_EQ(c->lr(1000), 0.02);
  EXPECT_THROW(lr_schedule_from_yaml(YAML::Load("{schedule: cosine}")), Error);
}

}  // namespace
}  // namespace voxgrasp
