// Layers and modules: names, forward values against hand computation, gradchecks, modes.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/gradcheck.h"
#include "core/ops_elementwise.h"
#include "core/ops_reduce.h"
#include "nn/layers.h"

namespace voxgrasp {
namespace {

TensorD random_tensor(const Shape& s, std::uint64_t seed, double lo = -1.0, double hi = 1.0) {
  Rng rng(seed);
  TensorD t(s);
  for (Index i = 0; i < t.size(); ++i) t[i] = rng.uniform(lo, hi);
  return t;
}

std::vector<ParameterD*> params_of(Module<double>& m) { return m.parameters(); }

TEST(Module, HierarchicalNamesAndBuffers) {
  Rng rng(1);
  Sequential<float> inner;
  auto outer = std::make_unique<Sequential<float>>();
  auto block = std::make_unique<Sequential<float>>();
  block->add("fc1", std::make_unique<Linear<float>>(3, 4, rng));
  block->add("fc1_norm", std::make_unique<BatchNorm<float>>(4));
  outer->add("head", std::move(block));
  Sequential<float> root;
  root.add("model", std::move(outer));
  std::vector<std::string> names;
  for (auto* p : root.parameters()) names.push_back(p->name);
  const std::vector<std::string> expected{"model.head.fc1.weight", "model.head.fc1.bias", "model.head.fc1_norm.gamma",
                                          "model.head.fc1_norm.beta"};
  EXPECT_EQ(names, expected);
  ASSERT_EQ(root.buffers().size(), 2u);
  EXPECT_EQ(root.buffers()[0]->name, "model.head.fc1_norm.running_mean");
  EXPECT_EQ(root.buffers()[1]->name, "model.head.fc1_norm.running_var");
  EXPECT_EQ(root.num_parameters(), 3 * 4 + 4 + 4 + 4);
  EXPECT_NE(root.find_parameter("model.head.fc1.bias"), nullptr);
  EXPECT_EQ(root.find_parameter("head.fc1.bias"), nullptr);
  EXPECT_THROW(root.add("model", std::make_unique<Flatten<float>>()), Error);
  // Layers added to a module after it was registered get the full prefix too.
  auto* late = root.add("late", std::make_unique<Sequential<float>>());
  late->add("fc", std::make_unique<Linear<float>>(2, 2, rng));
  EXPECT_NE(root.find_parameter("late.fc.weight"), nullptr);
  root.eval();
  EXPECT_FALSE(root.is_training());
  EXPECT_FALSE(root.children()[0].second->is_training());
}

TEST(Linear, ForwardMatchesHandComputation) {
  Rng rng(2);
  Linear<double> fc(2, 3, rng);
  fc.weight().value = TensorD(Shape{3, 2}, {1, 2, 3, 4, 5, 6});
  fc.bias()->value = TensorD(Shape{3}, {0.5, -1, 2});
  TapeD tape;
  auto y = fc.forward(tape.constant(TensorD(Shape{2, 2}, {1, -1, 2, 0.5})));
  const std::vector<double> expected{1 - 2 + 0.5, 3 - 4 - 1, 5 - 6 + 2, 2 + 1 + 0.5, 6 + 2 - 1, 10 + 3 + 2};
  ASSERT_EQ(y.shape(), Shape({2, 3}));
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(y.value()[i], expected[i]) << i;
  EXPECT_THROW(fc.forward(tape.constant(TensorD(Shape{2, 3}))), Error);
}

TEST(Init, HeAndXavierScales) {
  Rng rng(3);
  const TensorD he = he_normal<double>(Shape{200, 500}, 500, rng);
  const double var = he.vec().squaredNorm() / he.size();
  EXPECT_NEAR(var, 2.0 / 500, 0.1 * 2.0 / 500);
  const TensorD xa = xavier_uniform<double>(Shape{200, 500}, 500, 200, rng);
  const double a = std::sqrt(6.0 / 700);
  EXPECT_LE(xa.vec().cwiseAbs().maxCoeff(), a);
  EXPECT_NEAR(xa.vec().squaredNorm() / xa.size(), a * a / 3, 0.1 * a * a / 3);
}

TEST(BatchNorm, TrainUpdatesRunningStatsEvalUsesThem) {
  BatchNorm<double> bn(2, 0.5);
  TapeD tape;
  // Feature 0: {1, 3} mean 2, var 1; feature 1: {0, 4} mean 2, var 4.
  auto x = tape.constant(TensorD(Shape{2, 2}, {1, 0, 3, 4}));
  auto y = bn.forward(x);
  EXPECT_NEAR(y.value()[0], -1.0 / std::sqrt(1 + 1e-5), 1e-12);
  EXPECT_NEAR(y.value()[3], 2.0 / std::sqrt(4 + 1e-5), 1e-12);
  const Buffer<double>* rm = bn.buffers()[0];
  const Buffer<double>* rv = bn.buffers()[1];
  EXPECT_NEAR(rm->value[0], 1.0, 1e-12);            // 0.5·0 + 0.5·2
  EXPECT_NEAR(rv->value[1], 0.5 + 0.5 * 8, 1e-12);  // unbiased variance 8
  bn.eval();
  tape.clear();
  auto z = bn.forward(tape.constant(TensorD(Shape{1, 2}, {2, 1})));
  EXPECT_NEAR(z.value()[0], (2 - 1.0) / std::sqrt(rv->value[0] + 1e-5), 1e-12);
  EXPECT_NEAR(z.value()[1], (1 - 1.0) / std::sqrt(rv->value[1] + 1e-5), 1e-12);
}

TEST(Standardize, SubtractsMeanDividesByStdAndSavesBothAsBuffers) {
  Standardize<double> st(3);
  EXPECT_NE(st.find_buffer("mean"), nullptr);
  EXPECT_NE(st.find_buffer("std"), nullptr);
  // Identity until statistics are set.
  TapeD tape;
  const TensorD x(Shape{2, 3}, {1, -2, 0.5, 0, 4, 3});
  auto y0 = st.forward(tape.constant(x));
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(y0.value()[i], x[i]) << i;
  // The third feature is constant in the data: its std is stored as 1.
  st.set_statistics(TensorD(Shape{3}, {0.5, 1, 2}), TensorD(Shape{3}, {2, 0.01, 0}));
  EXPECT_DOUBLE_EQ(st.std()[2], 1.0);
  auto y = st.forward(tape.constant(x));
  const std::vector<double> expected{0.25, -300, -1.5, -0.25, 300, 1};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(y.value()[i], expected[i], 1e-9) << i;
  EXPECT_THROW(st.forward(tape.constant(TensorD(Shape{2, 4}))), Error);
  EXPECT_THROW(st.set_statistics(TensorD(Shape{2}), TensorD(Shape{2})), Error);
  EXPECT_THROW(st.set_statistics(TensorD(Shape{3}, {0, NAN, 0}), TensorD(Shape{3}, {1, 1, 1})), Error);
}

TEST(Gradcheck, StandardizeLayer) {
  Standardize<double> st(4);
  st.set_statistics(TensorD(Shape{4}, {0.1, -0.2, 3, 0}), TensorD(Shape{4}, {0.02, 1.5, 0.3, 2}));
  auto r = gradcheck("Standardize", [&](TapeD&, const std::vector<VarD>& in) { return square(st.forward(in[0])); },
                     {{"x", random_tensor(Shape{3, 4}, 6)}}, {});
  EXPECT_TRUE(r.ok) << r.str();
}

TEST(Gradcheck, LinearLayer) {
  Rng rng(4);
  Linear<double> fc(5, 3, rng);
  auto r = gradcheck(
      "Linear", [&](TapeD&, const std::vector<VarD>& in) { return fc.forward(in[0]); },
      {{"x", random_tensor(Shape{4, 5}, 1)}}, params_of(fc));
  EXPECT_TRUE(r.ok) << r.str();
}

TEST(Gradcheck, Conv3dAndTransposeLayers) {
  Rng rng(5);
  Conv3dOptions same;
  same.stride = 2;
  same.padding = PadMode::Same;
  Conv3d<double> conv(2, 3, 3, same, rng, true);
  ConvTranspose3dOptions up;
  up.stride = 2;
  ConvTranspose3d<double> deconv(3, 2, 4, up, rng, true);
  EXPECT_EQ(conv.output_size(5), 3);
  EXPECT_EQ(deconv.output_size(3), 8);
  Sequential<double> both;
  auto r = gradcheck(
      "Conv3d+ConvTranspose3d",
      [&](TapeD&, const std::vector<VarD>& in) { return deconv.forward(conv.forward(in[0])); },
      {{"x", random_tensor(Shape{2, 2, 5, 5, 5}, 2)}},
      [&] {
        auto p = conv.parameters();
        auto q = deconv.parameters();
        p.insert(p.end(), q.begin(), q.end());
        return p;
      }());
  EXPECT_TRUE(r.ok) << r.str();
}

TEST(Gradcheck, NormLayersBothModes) {
  BatchNorm<double> bn_feat(3);
  BatchNorm<double> bn_chan(2);
  LayerNorm<double> ln(Shape{3});
  for (bool training : {true, false}) {
    bn_feat.train(training);
    bn_chan.train(training);
    auto r1 = gradcheck(
        "BatchNorm features", [&](TapeD&, const std::vector<VarD>& in) { return bn_feat.forward(in[0]); },
        {{"x", random_tensor(Shape{5, 3}, 3)}}, params_of(bn_feat));
    EXPECT_TRUE(r1.ok) << (training ? "train " : "eval ") << r1.str();
    auto r2 = gradcheck(
        "BatchNorm channels", [&](TapeD&, const std::vector<VarD>& in) { return bn_chan.forward(in[0]); },
        {{"x", random_tensor(Shape{2, 2, 3, 2, 3}, 4)}}, params_of(bn_chan));
    EXPECT_TRUE(r2.ok) << (training ? "train " : "eval ") << r2.str();
  }
  auto r3 = gradcheck(
      "LayerNorm", [&](TapeD&, const std::vector<VarD>& in) { return ln.forward(in[0]); },
      {{"x", random_tensor(Shape{4, 3}, 5)}}, params_of(ln));
  EXPECT_TRUE(r3.ok) << r3.str();
}

TEST(Gradcheck, MlpBlocksWithEveryActivation) {
  for (ActivationKind act : {ActivationKind::Elu, ActivationKind::Relu, ActivationKind::Tanh, ActivationKind::Sigmoid,
                             ActivationKind::Softplus}) {
    Rng rng(6);
    Sequential<double> mlp;
    add_mlp_blocks<double>(mlp, "", 4, {5, 3}, NormKind::Layer, act, rng);
    auto r = gradcheck(
        activation_name(act), [&](TapeD&, const std::vector<VarD>& in) { return mlp.forward(in[0]); },
        {{"x", random_tensor(Shape{3, 4}, 7)}}, params_of(mlp));
    EXPECT_TRUE(r.ok) << r.str();
  }
}

TEST(Activation, NamesRoundTripAndUnknownThrows) {
  for (ActivationKind a : {ActivationKind::Elu, ActivationKind::Relu, ActivationKind::Sigmoid, ActivationKind::Tanh,
                           ActivationKind::Softplus, ActivationKind::Identity})
    EXPECT_EQ(parse_activation(activation_name(a)), a);
  EXPECT_THROW(parse_activation("gelu"), Error);
  EXPECT_EQ(parse_norm("layer"), NormKind::Layer);
  EXPECT_THROW(parse_norm("group"), Error);
}

}  // namespace
}  // namespace voxgrasp
