// Gradcheck.<Op>: every op in double with central differences on random inputs of odd sizes,
// every element of every input's gradient within atol 1e-6 + rtol 1e-5 (GradcheckOptions default).
#include <gtest/gtest.h>

#include "core/gradcheck.h"
#include "core/ops.h"
#include "gradcheck_expect.h"
#include "test_util.h"

namespace voxgrasp {
namespace {

using test::away_from_zero;
using test::uniform;
using Ins = std::vector<VarD>;

// ---- elementwise binary with broadcasting ----
template <typename F>
void check_binary(const char* name, F op, bool positive_b) {
  struct Case {
    Shape a, b;
  };
  const Case cases[] = {{{3, 5}, {3, 5}},        // same shape
                        {{5, 3}, {3}},           // per-feature
                        {{2, 3, 3, 1, 5}, {3}},  // per-channel
                        {{3, 5}, {3, 1}},        // keepdim column
                        {{3, 5}, {}},            // scalar
                        {{3}, {5, 3}}};          // broadcast on the left
  std::uint64_t seed = 10;
  for (const Case& c : cases) {
    auto a = uniform(c.a, seed++);
    auto b = positive_b ? uniform(c.b, seed++, 0.5, 2.0) : uniform(c.b, seed++);
    EXPECT_GRADCHECK(gradcheck(name, [&](TapeD&, const Ins& in) { return op(in[0], in[1]); }, {{"a", a}, {"b", b}}));
  }
}

TEST(Gradcheck, Add) {
  check_binary(
      "add", [](VarD a, VarD b) { return a + b; }, false);
}
TEST(Gradcheck, Sub) {
  check_binary(
      "sub", [](VarD a, VarD b) { return a - b; }, false);
}
TEST(Gradcheck, Mul) {
  check_binary(
      "mul", [](VarD a, VarD b) { return a * b; }, false);
}
TEST(Gradcheck, Div) {
  check_binary(
      "div", [](VarD a, VarD b) { return a / b; }, true);
}

// ---- scalar ops and unary functions ----
template <typename F>
void check_unary(const char* name, F op, const Tensor<double>& x) {
  EXPECT_GRADCHECK(gradcheck(name, [&](TapeD&, const Ins& in) { return op(in[0]); }, {{"x", x}}));
}

TEST(Gradcheck, AddScalar) {
  check_unary(
      "add_scalar", [](VarD x) { return x + 1.5; }, uniform({3, 7}, 1));
}
TEST(Gradcheck, MulScalar) {
  check_unary(
      "mul_scalar", [](VarD x) { return -2.5 * x; }, uniform({3, 7}, 2));
}
TEST(Gradcheck, PowScalar) {
  check_unary(
      "pow_scalar", [](VarD x) { return pow_scalar(x, 2.7); }, uniform({3, 7}, 3, 0.2, 2.0));
  check_unary(
      "pow_scalar", [](VarD x) { return pow_scalar(x, -0.5); }, uniform({5}, 4, 0.2, 2.0));
}
TEST(Gradcheck, Neg) {
  check_unary(
      "neg", [](VarD x) { return -x; }, uniform({5, 3}, 5));
}
TEST(Gradcheck, Square) {
  check_unary(
      "square", [](VarD x) { return square(x); }, uniform({5, 3}, 6));
}
TEST(Gradcheck, ScalarMinusVar) {
  check_unary(
      "rsub", [](VarD x) { return 1.0 - x; }, uniform({5}, 7));
}
TEST(Gradcheck, Relu) {
  check_unary(
      "relu", [](VarD x) { return relu(x); }, away_from_zero({5, 7}, 8));
}
TEST(Gradcheck, Elu) {
  check_unary(
      "elu", [](VarD x) { return elu(x); }, away_from_zero({5, 7}, 9));
  check_unary(
      "elu", [](VarD x) { return elu(x, 0.7); }, away_from_zero({5, 7}, 10));
}
TEST(Gradcheck, Sigmoid) {
  check_unary(
      "sigmoid", [](VarD x) { return sigmoid(x); }, uniform({5, 7}, 11, -6, 6));
}
TEST(Gradcheck, Tanh) {
  check_unary(
      "tanh", [](VarD x) { return tanh(x); }, uniform({5, 7}, 12, -3, 3));
}
TEST(Gradcheck, Softplus) {
  check_unary(
      "softplus", [](VarD x) { return softplus(x); }, uniform({5, 7}, 13, -8, 8));
}
TEST(Gradcheck, Exp) {
  check_unary(
      "exp", [](VarD x) { return exp(x); }, uniform({5, 7}, 14, -2, 2));
}
TEST(Gradcheck, Log) {
  check_unary(
      "log", [](VarD x) { return log(x); }, uniform({5, 7}, 15, 0.3, 3));
}

// ---- reductions ----
TEST(Gradcheck, Sum) {
  check_unary(
      "sum", [](VarD x) { return sum(x); }, uniform({3, 5, 7}, 16));
  check_unary(
      "sum_axis0", [](VarD x) { return sum(x, 0); }, uniform({3, 5, 7}, 17));
  check_unary(
      "sum_axis1", [](VarD x) { return sum(x, 1, true); }, uniform({3, 5, 7}, 18));
  check_unary(
      "sum_axis-1", [](VarD x) { return sum(x, -1); }, uniform({3, 5, 7}, 19));
}
TEST(Gradcheck, Mean) {
  check_unary(
      "mean", [](VarD x) { return mean(x); }, uniform({3, 5, 7}, 20));
  check_unary(
      "mean_axis1", [](VarD x) { return mean(x, 1); }, uniform({3, 5, 7}, 21));
  check_unary(
      "mean_axis2", [](VarD x) { return mean(x, 2, true); }, uniform({3, 5, 7}, 22));
}
TEST(Gradcheck, LogSumExp) {
  check_unary(
      "logsumexp_axis1", [](VarD x) { return logsumexp(x, 1); }, uniform({5, 3}, 23, -3, 3));
  check_unary(
      "logsumexp_axis0", [](VarD x) { return logsumexp(x, 0, true); }, uniform({5, 3, 3}, 24, -3, 3));
}

// ---- shape ops ----
TEST(Gradcheck, Reshape) {
  check_unary(
      "reshape",
      [](VarD x) {
        return reshape(x, Shape{5, -1}) * 1.5;
      },
      uniform({3, 5}, 25));
}
TEST(Gradcheck, Flatten) {
  check_unary(
      "flatten", [](VarD x) { return flatten(x); }, uniform({3, 2, 3, 1, 3}, 26));
}
TEST(Gradcheck, Concat) {
  EXPECT_GRADCHECK(gradcheck("concat_axis1",
                             [](TapeD&, const Ins& in) {
                               return concat<double>({in[0], in[1], in[0]});
                             },
                             {{"a", uniform({3, 5}, 27)}, {"b", uniform({3, 2}, 28)}}));
  EXPECT_GRADCHECK(gradcheck("concat_axis0",
                             [](TapeD&, const Ins& in) {
                               return concat<double>({in[0], in[1]}, 0);
                             },
                             {{"a", uniform({3, 5}, 29)}, {"b", uniform({1, 5}, 30)}}));
}
TEST(Gradcheck, SliceCols) {
  check_unary(
      "slice_cols", [](VarD x) { return slice_cols(x, 2, 3); }, uniform({3, 7}, 31));
  check_unary(
      "slice_axis2", [](VarD x) { return slice(x, 2, 1, 3); }, uniform({3, 2, 5}, 32));
}

// ---- matrix products ----
TEST(Gradcheck, Matmul) {
  EXPECT_GRADCHECK(gradcheck("matmul", [](TapeD&, const Ins& in) { return matmul(in[0], in[1]); },
                             {{"a", uniform({3, 5}, 33)}, {"b", uniform({5, 7}, 34)}}));
}
TEST(Gradcheck, Linear) {
  EXPECT_GRADCHECK(
      gradcheck("linear_bias", [](TapeD&, const Ins& in) { return linear(in[0], in[1], in[2]); },
                {{"x", uniform({5, 7}, 35)}, {"weight", uniform({3, 7}, 36)}, {"bias", uniform({3}, 37)}}));
  EXPECT_GRADCHECK(gradcheck("linear", [](TapeD&, const Ins& in) { return linear(in[0], in[1]); },
                             {{"x", uniform({5, 7}, 38)}, {"weight", uniform({3, 7}, 39)}}));
}

// ---- conv3d: every variant with and without bias ----
void check_conv(const char* name, const Shape& xs, const Shape& ws, const Conv3dOptions& opt, std::uint64_t seed) {
  auto x = uniform(xs, seed);
  auto w = uniform(ws, seed + 1);
  auto b = uniform(Shape{ws[0]}, seed + 2);
  EXPECT_GRADCHECK(
      gradcheck(name, [&](TapeD&, const Ins& in) { return conv3d(in[0], in[1], opt); }, {{"x", x}, {"weight", w}}));
  EXPECT_GRADCHECK(gradcheck(std::string(name) + "_bias",
                             [&](TapeD&, const Ins& in) { return conv3d(in[0], in[1], in[2], opt); },
                             {{"x", x}, {"weight", w}, {"bias", b}}));
}

TEST(Gradcheck, Conv3dK3S1Valid) {
  check_conv("conv3d_k3s1_valid", {2, 2, 5, 5, 7}, {3, 2, 3, 3, 3}, {1, PadMode::Valid, 0}, 40);
}
TEST(Gradcheck, Conv3dK3S2Same) {
  check_conv("conv3d_k3s2_same", {2, 2, 7, 5, 6}, {3, 2, 3, 3, 3}, {2, PadMode::Same, 0}, 43);
}
TEST(Gradcheck, Conv3dK3S1Same) {
  check_conv("conv3d_k3s1_same", {2, 2, 5, 5, 5}, {3, 2, 3, 3, 3}, {1, PadMode::Same, 0}, 46);
}
TEST(Gradcheck, Conv3dK4S2) {
  check_conv("conv3d_k4s2_valid", {2, 2, 7, 7, 9}, {3, 2, 4, 4, 4}, {2, PadMode::Valid, 0}, 49);
  check_conv("conv3d_k4s2_same", {1, 2, 7, 7, 6}, {2, 2, 4, 4, 4}, {2, PadMode::Same, 0}, 52);
}
TEST(Gradcheck, Conv3dExplicitPad) {
  check_conv("conv3d_k3s1_pad2", {2, 2, 5, 5, 5}, {3, 2, 3, 3, 3}, {1, PadMode::Explicit, 2}, 55);
  check_conv("conv3d_k3s2_pad1", {2, 1, 7, 5, 5}, {2, 1, 3, 3, 3}, {2, PadMode::Explicit, 1}, 58);
}

// Stride 1 with one output channel runs the direct kernels (core/conv_direct.h); one input
// channel (enc1 of the encoder) the GEMM path.
TEST(Gradcheck, Conv3dDirectOneChannel) {
  check_conv("conv3d_cin1_s1_valid", {2, 1, 6, 5, 7}, {3, 1, 3, 3, 3}, {1, PadMode::Valid, 0}, 61);
  check_conv("conv3d_direct_cout1_same", {2, 3, 5, 6, 5}, {1, 3, 3, 3, 3}, {1, PadMode::Same, 0}, 64);
  check_conv("conv3d_direct_cout1_pad2", {1, 2, 4, 5, 6}, {1, 2, 2, 3, 4}, {1, PadMode::Explicit, 2}, 67);
}

// ---- conv_transpose3d ----
void check_convt(const char* name, const Shape& xs, const Shape& ws, const ConvTranspose3dOptions& opt,
                 std::uint64_t seed) {
  auto x = uniform(xs, seed);
  auto w = uniform(ws, seed + 1);
  auto b = uniform(Shape{ws[1]}, seed + 2);
  EXPECT_GRADCHECK(gradcheck(name, [&](TapeD&, const Ins& in) { return conv_transpose3d(in[0], in[1], opt); },
                             {{"x", x}, {"weight", w}}));
  EXPECT_GRADCHECK(gradcheck(std::string(name) + "_bias",
                             [&](TapeD&, const Ins& in) { return conv_transpose3d(in[0], in[1], in[2], opt); },
                             {{"x", x}, {"weight", w}, {"bias", b}}));
}

TEST(Gradcheck, ConvTranspose3dK3S2) {
  check_convt("conv_transpose3d_k3s2", {2, 2, 3, 3, 3}, {2, 3, 3, 3, 3}, {2, 0}, 61);
}
TEST(Gradcheck, ConvTranspose3dK4S2) {
  check_convt("conv_transpose3d_k4s2", {2, 2, 3, 3, 3}, {2, 2, 4, 4, 4}, {2, 0}, 64);
}
TEST(Gradcheck, ConvTranspose3dK3S1) {
  check_convt("conv_transpose3d_k3s1", {2, 2, 3, 3, 5}, {2, 3, 3, 3, 3}, {1, 0}, 67);
}
TEST(Gradcheck, ConvTranspose3dK4S2Pad1) {
  check_convt("conv_transpose3d_k4s2_pad1", {1, 2, 3, 3, 3}, {2, 2, 4, 4, 4}, {2, 1}, 70);
}

// ---- normalisation ----
void check_batch_norm(const char* name, const Shape& xs, bool training, std::uint64_t seed) {
  const Index C = xs[1];
  auto x = uniform(xs, seed, -2, 2);
  auto gamma = uniform(Shape{C}, seed + 1, 0.5, 1.5);
  auto beta = uniform(Shape{C}, seed + 2);
  Tensor<double> rm = uniform(Shape{C}, seed + 3);
  Tensor<double> rv = uniform(Shape{C}, seed + 4, 0.5, 2.0);
  BatchNormOptions opt;
  opt.training = training;
  EXPECT_GRADCHECK(gradcheck(name,
                             [&](TapeD&, const Ins& in) { return batch_norm(in[0], in[1], in[2], &rm, &rv, opt); },
                             {{"x", x}, {"gamma", gamma}, {"beta", beta}}));
  EXPECT_GRADCHECK(gradcheck(std::string(name) + "_noaffine",
                             [&](TapeD&, const Ins& in) { return batch_norm(in[0], VarD(), VarD(), &rm, &rv, opt); },
                             {{"x", x}}));
}

TEST(Gradcheck, BatchNormFeaturesTrain) { check_batch_norm("batch_norm_features_train", {7, 3}, true, 80); }
TEST(Gradcheck, BatchNormFeaturesEval) { check_batch_norm("batch_norm_features_eval", {7, 3}, false, 85); }
TEST(Gradcheck, BatchNormChannelsTrain) { check_batch_norm("batch_norm_channels_train", {3, 3, 3, 1, 3}, true, 90); }
TEST(Gradcheck, BatchNormChannelsEval) { check_batch_norm("batch_norm_channels_eval", {3, 3, 3, 1, 3}, false, 95); }
TEST(Gradcheck, LayerNorm) {
  EXPECT_GRADCHECK(gradcheck(
      "layer_norm", [](TapeD&, const Ins& in) { return layer_norm(in[0], in[1], in[2]); },
      {{"x", uniform({5, 7}, 100, -2, 2)}, {"gamma", uniform({7}, 101, 0.5, 1.5)}, {"beta", uniform({7}, 102)}}));
  EXPECT_GRADCHECK(gradcheck("layer_norm_noaffine",
                             [](TapeD&, const Ins& in) { return layer_norm(in[0], VarD(), VarD()); },
                             {{"x", uniform({3, 2, 5}, 103, -2, 2)}}));
}

// ---- losses and densities ----
TEST(Gradcheck, SigmoidCrossEntropy) {
  auto x = uniform({5, 7}, 110, -4, 4);
  auto z = uniform({5, 7}, 111, 0, 1);
  for (Reduction r : {Reduction::Mean, Reduction::Sum, Reduction::None})
    for (double w : {1.0, 3.5}) {
      EXPECT_GRADCHECK(gradcheck("sigmoid_cross_entropy",
                                 [&](TapeD&, const Ins& in) { return sigmoid_cross_entropy(in[0], in[1], r, w); },
                                 {{"logits", x}, {"targets", z}}));
    }
}
TEST(Gradcheck, SquaredError) {
  for (Reduction r : {Reduction::Mean, Reduction::Sum, Reduction::None})
    EXPECT_GRADCHECK(gradcheck("squared_error", [&](TapeD&, const Ins& in) { return squared_error(in[0], in[1], r); },
                               {{"a", uniform({5, 3}, 112)}, {"b", uniform({5, 3}, 113)}}));
}
TEST(Gradcheck, GaussianDiagLogDensity) {
  EXPECT_GRADCHECK(gradcheck(
      "gaussian_diag_log_density", [](TapeD&, const Ins& in) { return gaussian_diag_log_density(in[0], in[1], in[2]); },
      {{"x", uniform({5, 3}, 114)}, {"mu", uniform({5, 3}, 115)}, {"log_scale", uniform({5, 3}, 116, -0.5, 0.5)}}));
  EXPECT_GRADCHECK(gradcheck(  // one θ against 5 rows of means, shared log-scales
      "gaussian_diag_log_density_bcast",
      [](TapeD&, const Ins& in) { return gaussian_diag_log_density(in[0], in[1], in[2]); },
      {{"x", uniform({1, 3}, 117)}, {"mu", uniform({5, 3}, 118)}, {"log_scale", uniform({3}, 119, -0.5, 0.5)}}));
}
TEST(Gradcheck, GaussianFullLogDensity) {
  const Index D = 3;
  Tensor<double> L = uniform({D, D}, 120, -0.5, 0.5);
  for (Index i = 0; i < D; ++i) {
    L.at({i, i}) = 0.8 + 0.3 * static_cast<double>(i);
    for (Index j = i + 1; j < D; ++j) L.at({i, j}) = 0.0;
  }
  GradcheckReport r = gradcheck("gaussian_full_log_density",
                                [](TapeD&, const Ins& in) { return gaussian_full_log_density(in[0], in[1], in[2]); },
                                {{"x", uniform({5, D}, 121)}, {"mu", uniform({D}, 122)}, {"L", L}});
  EXPECT_GRADCHECK(r);
  EXPECT_GRADCHECK(gradcheck("gaussian_full_log_density_rows",
                             [](TapeD&, const Ins& in) { return gaussian_full_log_density(in[0], in[1], in[2]); },
                             {{"x", uniform({D}, 123)}, {"mu", uniform({5, D}, 124)}, {"L", L}}));
}

// ---- fan-out: one value feeding several ops must receive every contribution ----
TEST(Gradcheck, FanOut) {
  EXPECT_GRADCHECK(gradcheck("fan_out",
                             [](TapeD&, const Ins& in) {
                               auto h = tanh(in[0]);  // h used four times below
                               return sum(h * h + exp(h) - h / in[1], 1) + mean(h);
                             },
                             {{"x", uniform({3, 5}, 140)}, {"y", uniform({3, 5}, 141, 0.5, 2.0)}}));
}

// ---- composition with parameters (the path nn/ and plan/ use) ----
TEST(Gradcheck, ParametersAndInputsThroughAnMlp) {
  Parameter<double> w1("fc1.weight", uniform({4, 3}, 130)), b1("fc1.bias", uniform({4}, 131));
  Parameter<double> w2("fc2.weight", uniform({2, 4}, 132)), b2("fc2.bias", uniform({2}, 133));
  auto f = [&](TapeD& tape, const Ins& in) {
    auto h = elu(linear(in[0], tape.param(w1), tape.param(b1)));
    auto logits = linear(h, tape.param(w2), tape.param(b2)) + slice_cols(h, 1, 2);  // h used twice
    return sigmoid_cross_entropy(logits, in[1], Reduction::Mean, 2.0);
  };
  EXPECT_GRADCHECK(
      gradcheck("mlp", f, {{"x", uniform({5, 3}, 134)}, {"y", uniform({5, 2}, 135, 0, 1)}}, {&w1, &b1, &w2, &b2}));
}

}  // namespace
}  // namespace voxgrasp
