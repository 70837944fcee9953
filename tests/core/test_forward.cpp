// Forward values against hand-computed cases and direct naive loops: conv3d, conv_transpose3d,
// batch norm, layer norm, losses and densities.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/ops.h"
#include "test_util.h"

namespace voxgrasp {
namespace {

// Direct 7-loop convolution with explicit leading pads (zeros outside).
Tensor<double> naive_conv3d(const Tensor<double>& x, const Tensor<double>& w, const Tensor<double>* b, Index stride,
                            const ConvDim& dd, const ConvDim& dh, const ConvDim& dw) {
  const Index Do = dd.out, Ho = dh.out, Wo = dw.out;
  const Index B = x.dim(0), Ci = x.dim(1), D = x.dim(2), H = x.dim(3), W = x.dim(4);
  const Index Co = w.dim(0), k0 = w.dim(2), k1 = w.dim(3), k2 = w.dim(4);
  Tensor<double> y(Shape{B, Co, Do, Ho, Wo});
  for (Index n = 0; n < B; ++n)
    for (Index o = 0; o < Co; ++o)
      for (Index d = 0; d < Do; ++d)
        for (Index h = 0; h < Ho; ++h)
          for (Index q = 0; q < Wo; ++q) {
            double s = b ? (*b)[o] : 0.0;
            for (Index c = 0; c < Ci; ++c)
              for (Index a = 0; a < k0; ++a)
                for (Index e = 0; e < k1; ++e)
                  for (Index f = 0; f < k2; ++f) {
                    const Index id = d * stride - dd.pad_before + a, ih = h * stride - dh.pad_before + e,
                                iw = q * stride - dw.pad_before + f;
                    if (id < 0 || ih < 0 || iw < 0 || id >= D || ih >= H || iw >= W) continue;
                    s += x.at({n, c, id, ih, iw}) * w.at({o, c, a, e, f});
                  }
            y.at({n, o, d, h, q}) = s;
          }
  return y;
}

// Direct scatter form of the transposed convolution.
Tensor<double> naive_conv_transpose3d(const Tensor<double>& x, const Tensor<double>& w, const Tensor<double>* b,
                                      Index stride, Index pad) {
  const Index B = x.dim(0), Ci = x.dim(1), D = x.dim(2), H = x.dim(3), W = x.dim(4);
  const Index Co = w.dim(1), k = w.dim(2);
  const Index Do = (D - 1) * stride + k - 2 * pad, Ho = (H - 1) * stride + k - 2 * pad,
              Wo = (W - 1) * stride + k - 2 * pad;
  Tensor<double> y(Shape{B, Co, Do, Ho, Wo});
  for (Index n = 0; n < B; ++n)
    for (Index o = 0; o < Co; ++o)
      for (Index d = 0; d < Do; ++d)
        for (Index h = 0; h < Ho; ++h)
          for (Index q = 0; q < Wo; ++q) y.at({n, o, d, h, q}) = b ? (*b)[o] : 0.0;
  for (Index n = 0; n < B; ++n)
    for (Index c = 0; c < Ci; ++c)
      for (Index d = 0; d < D; ++d)
        for (Index h = 0; h < H; ++h)
          for (Index q = 0; q < W; ++q)
            for (Index o = 0; o < Co; ++o)
              for (Index a = 0; a < k; ++a)
                for (Index e = 0; e < k; ++e)
                  for (Index f = 0; f < k; ++f) {
                    const Index od = d * stride + a - pad, oh = h * stride + e - pad, ow = q * stride + f - pad;
                    if (od < 0 || oh < 0 || ow < 0 || od >= Do || oh >= Ho || ow >= Wo) continue;
                    y.at({n, o, od, oh, ow}) += x.at({n, c, d, h, q}) * w.at({c, o, a, e, f});
                  }
  return y;
}

void expect_near_all(const Tensor<double>& a, const Tensor<double>& b, double tol) {
  ASSERT_EQ(a.shape(), b.shape());
  for (Index i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], tol) << "element " << i;
}

TEST(Conv3dForward, HandComputed) {
  // 1 channel 3x3x3 input holding 0..26, 2x2x2 kernel of ones, valid, stride 1:
  // output[d,h,w] = sum of the 2x2x2 block = 8·x[d,h,w] + 8·(9 + 3 + 1)/2 = 8·x + 52.
  Tape<double> tape;
  Tensor<double> xv(Shape{1, 1, 3, 3, 3});
  for (Index i = 0; i < 27; ++i) xv[i] = static_cast<double>(i);
  auto y = conv3d(tape.constant(xv), tape.constant(Tensor<double>(Shape{1, 1, 2, 2, 2}, 1.0)));
  ASSERT_EQ(y.shape(), (Shape{1, 1, 2, 2, 2}));
  EXPECT_DOUBLE_EQ(y.value().at({0, 0, 0, 0, 0}), 52.0);  // 0+1+3+4+9+10+12+13
  EXPECT_DOUBLE_EQ(y.value().at({0, 0, 1, 1, 1}), 8 * 13 + 52.0);
  // Same padding, stride 2 on a 3³ volume of ones with a 3³ kernel of ones: out 2³, TF pads 1 on
  // each side (total 2): corner (0,0,0) sees 2x2x2 ones = 8; (1,1,1) sees x[1..2]³ = 8 too.
  auto ones = tape.constant(Tensor<double>(Shape{1, 1, 3, 3, 3}, 1.0));
  auto k3 = tape.constant(Tensor<double>(Shape{1, 1, 3, 3, 3}, 1.0));
  auto z = conv3d(ones, k3, {2, PadMode::Same, 0});
  ASSERT_EQ(z.shape(), (Shape{1, 1, 2, 2, 2}));
  for (Index i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(z.value()[i], 8.0);
  // 4³ ones, k3 s2 same: out 2³, total pad 1 (0 before, 1 after): (0,0,0) sees 3³ = 27,
  // (1,1,1) sees x[2..3]³ = 8.
  auto z4 = conv3d(tape.constant(Tensor<double>(Shape{1, 1, 4, 4, 4}, 1.0)), k3, {2, PadMode::Same, 0});
  EXPECT_DOUBLE_EQ(z4.value().at({0, 0, 0, 0, 0}), 27.0);
  EXPECT_DOUBLE_EQ(z4.value().at({0, 0, 1, 1, 1}), 8.0);
  EXPECT_DOUBLE_EQ(z4.value().at({0, 0, 0, 1, 1}), 12.0);
}

struct ConvCase {
  Shape x, w;
  Conv3dOptions opt;
};

TEST(Conv3dForward, MatchesNaiveLoops) {
  const ConvCase cases[] = {
      {{3, 2, 7, 6, 5}, {4, 2, 3, 3, 3}, {1, PadMode::Valid, 0}},
      {{3, 2, 9, 8, 7}, {4, 2, 3, 3, 3}, {2, PadMode::Same, 0}},
      {{2, 3, 9, 9, 8}, {2, 3, 4, 4, 4}, {2, PadMode::Valid, 0}},
      {{2, 1, 5, 6, 7}, {3, 1, 3, 3, 3}, {1, PadMode::Explicit, 1}},
      {{1, 2, 6, 6, 6}, {2, 2, 3, 3, 3}, {1, PadMode::Same, 0}},
      {{2, 2, 13, 13, 13}, {3, 2, 3, 3, 3}, {2, PadMode::Same, 0}},
      // stride 1 with one output channel: the direct kernels (core/conv_direct.h); one input
      // channel: the GEMM path
      {{2, 1, 8, 7, 9}, {3, 1, 3, 3, 3}, {1, PadMode::Valid, 0}},
      {{2, 3, 6, 7, 5}, {1, 3, 3, 3, 3}, {1, PadMode::Same, 0}},
      {{1, 2, 5, 6, 7}, {1, 2, 2, 3, 4}, {1, PadMode::Explicit, 2}},
  };
  std::uint64_t seed = 1;
  for (const ConvCase& c : cases) {
    auto x = test::uniform(c.x, seed++);
    auto w = test::uniform(c.w, seed++);
    auto b = test::uniform(Shape{c.w[0]}, seed++);
    Tape<double> tape;
    auto y = conv3d(tape.constant(x), tape.constant(w), tape.constant(b), c.opt);
    const ConvDim dd = conv_output_dim(c.x[2], c.w[2], c.opt), dh = conv_output_dim(c.x[3], c.w[3], c.opt),
                  dw = conv_output_dim(c.x[4], c.w[4], c.opt);
    auto ref = naive_conv3d(x, w, &b, c.opt.stride, dd, dh, dw);
    expect_near_all(y.value(), ref, 1e-12);
    // float path agrees too
    Tape<float> tf;
    auto yf = conv3d(tf.constant(x.cast<float>()), tf.constant(w.cast<float>()), tf.constant(b.cast<float>()), c.opt);
    expect_near_all(yf.value().cast<double>(), ref, 1e-4);
  }
}

TEST(Conv3dForward, BatchOfOneMatchesBatchedResult) {
  // A batch of one runs in parallel over slabs: it must equal the same sample inside a batch.
  auto x = test::uniform({3, 4, 30, 15, 16}, 30);  // 2 slabs of 9 + 6 output depth slices
  auto w = test::uniform({4, 4, 3, 3, 3}, 31);
  Tape<float> tape;
  auto yb = conv3d(tape.constant(x.cast<float>()), tape.constant(w.cast<float>()), {2, PadMode::Same, 0});
  Tensor<float> x1(Shape{1, 4, 30, 15, 16});
  std::copy(x.data() + 2 * x1.size(), x.data() + 3 * x1.size(), x1.data());  // cast while copying
  auto y1 = conv3d(tape.constant(x1), tape.constant(w.cast<float>()), {2, PadMode::Same, 0});
  for (Index i = 0; i < y1.size(); ++i) ASSERT_EQ(y1.value()[i], yb.value()[2 * y1.size() + i]);
}

TEST(ConvTranspose3dForward, HandComputed) {
  // A 2³ input with a single 1 at (0,0,0) and a 3³ kernel holding 0..26, stride 2: the output
  // (5³) holds the kernel at [0..2]³ and 0 elsewhere.
  Tape<double> tape;
  Tensor<double> xv(Shape{1, 1, 2, 2, 2});
  xv[0] = 1.0;
  Tensor<double> wv(Shape{1, 1, 3, 3, 3});
  for (Index i = 0; i < 27; ++i) wv[i] = static_cast<double>(i);
  auto y = conv_transpose3d(tape.constant(xv), tape.constant(wv), {2, 0});
  ASSERT_EQ(y.shape(), (Shape{1, 1, 5, 5, 5}));
  EXPECT_DOUBLE_EQ(y.value().at({0, 0, 2, 2, 2}), 26.0);
  EXPECT_DOUBLE_EQ(y.value().at({0, 0, 1, 0, 2}), 11.0);
  EXPECT_DOUBLE_EQ(y.value().at({0, 0, 3, 0, 0}), 0.0);
  // All-ones 2³ input: overlapping positions add: (2,2,2) is hit by all 8 inputs with kernel
  // index (2,2,2) for input (0,0,0) and (0,0,0)... for input (1,1,1): sum = Σ over 8 corners.
  Tensor<double> ones(Shape{1, 1, 2, 2, 2}, 1.0);
  auto y1 = conv_transpose3d(tape.constant(ones), tape.constant(wv), {2, 0});
  // At (2,2,2) each of the 8 inputs (i,j,k) contributes kernel element (2−2i, 2−2j, 2−2k).
  double e2 = 0;
  for (Index i = 0; i < 2; ++i)
    for (Index j = 0; j < 2; ++j)
      for (Index k = 0; k < 2; ++k) e2 += wv.at({0, 0, 2 - 2 * i, 2 - 2 * j, 2 - 2 * k});
  EXPECT_DOUBLE_EQ(y1.value().at({0, 0, 2, 2, 2}), e2);
}

TEST(ConvTranspose3dForward, MatchesNaiveLoops) {
  struct Case {
    Shape x, w;
    int stride, pad;
  };
  const Case cases[] = {{{2, 3, 3, 4, 3}, {3, 2, 3, 3, 3}, 2, 0},
                        {{2, 2, 3, 3, 3}, {2, 3, 4, 4, 4}, 2, 0},
                        {{1, 2, 4, 3, 3}, {2, 2, 3, 3, 3}, 1, 0},
                        {{2, 2, 3, 3, 3}, {2, 2, 4, 4, 4}, 2, 1}};
  std::uint64_t seed = 50;
  for (const Case& c : cases) {
    auto x = test::uniform(c.x, seed++);
    auto w = test::uniform(c.w, seed++);
    auto b = test::uniform(Shape{c.w[1]}, seed++);
    Tape<double> tape;
    auto y = conv_transpose3d(tape.constant(x), tape.constant(w), tape.constant(b), {c.stride, c.pad});
    expect_near_all(y.value(), naive_conv_transpose3d(x, w, &b, c.stride, c.pad), 1e-12);
  }
}

TEST(ConvTranspose3dForward, IsTheAdjointOfConv3d) {
  // <conv(x), y> == <x, convT(y)> with the same weights (k4 s2: 32³-style geometry, small).
  auto x = test::uniform({1, 2, 8, 8, 8}, 70);
  auto w = test::uniform({3, 2, 4, 4, 4}, 71);  // conv: 2 -> 3 channels; convT: 3 -> 2
  Tape<double> tape;
  auto cx = conv3d(tape.constant(x), tape.constant(w), {2, PadMode::Valid, 0});  // 3³
  auto yv = test::uniform(cx.shape(), 72);
  auto ty = conv_transpose3d(tape.constant(yv), tape.constant(w), {2, 0});
  ASSERT_EQ(ty.shape(), x.shape());
  double lhs = 0, rhs = 0;
  for (Index i = 0; i < yv.size(); ++i) lhs += cx.value()[i] * yv[i];
  for (Index i = 0; i < x.size(); ++i) rhs += x[i] * ty.value()[i];
  EXPECT_NEAR(lhs, rhs, 1e-10);
}

TEST(FirstLayer, NoGradientForDataInput) {
  Parameter<double> w("conv1.weight", test::uniform({2, 1, 3, 3, 3}, 80));
  Tape<double> tape;
  auto x = tape.constant(test::uniform({2, 1, 5, 5, 5}, 81));
  auto y = conv3d(x, tape.param(w));
  tape.backward(sum(y));
  EXPECT_FALSE(tape.has_grad(x));
  EXPECT_EQ(tape.node(x).grad.size(), 0);
  // d sum / d w[o,0,a,b,c] = sum over batch and outputs of the matching input voxel
  double ref = 0;
  for (Index n = 0; n < 2; ++n)
    for (Index d = 0; d < 3; ++d)
      for (Index h = 0; h < 3; ++h)
        for (Index q = 0; q < 3; ++q) ref += x.value().at({n, 0, d + 1, h + 2, q});
  EXPECT_NEAR(w.grad.at({1, 0, 1, 2, 0}), ref, 1e-12);
}

TEST(BatchNormForward, HandComputedFeaturesTrainAndRunningUpdate) {
  // Feature 0: {1, 2, 3, 4}: mean 2.5, biased var 1.25; feature 1: {2, 2, 2, 2}: var 0.
  Tape<double> tape;
  Tensor<double> xv(Shape{4, 2}, {1, 2, 2, 2, 3, 2, 4, 2});
  Tensor<double> rm(Shape{2}, 0.0), rv(Shape{2}, 1.0);
  BatchNormOptions opt;
  opt.eps = 1e-5;
  opt.momentum = 0.1;
  auto gamma = tape.constant(Tensor<double>(Shape{2}, {2.0, 1.0}));
  auto beta = tape.constant(Tensor<double>(Shape{2}, {0.5, -1.0}));
  auto y = batch_norm(tape.constant(xv), gamma, beta, &rm, &rv, opt);
  const double is = 1.0 / std::sqrt(1.25 + 1e-5);
  EXPECT_NEAR(y.value().at({0, 0}), 2.0 * (1 - 2.5) * is + 0.5, 1e-12);
  EXPECT_NEAR(y.value().at({3, 0}), 2.0 * (4 - 2.5) * is + 0.5, 1e-12);
  EXPECT_NEAR(y.value().at({2, 1}), -1.0, 1e-12);
  EXPECT_NEAR(rm[0], 0.9 * 0 + 0.1 * 2.5, 1e-12);
  EXPECT_NEAR(rv[0], 0.9 * 1 + 0.1 * (5.0 / 3.0), 1e-12);  // unbiased variance 5/3
  EXPECT_NEAR(rm[1], 0.2, 1e-12);
  EXPECT_NEAR(rv[1], 0.9, 1e-12);
}

TEST(BatchNormForward, EvalUsesRunningStatistics) {
  Tape<double> tape;
  Tensor<double> xv(Shape{2, 2, 1, 1, 2}, {1, 2, 3, 4, 5, 6, 7, 8});
  Tensor<double> rm(Shape{2}, {1.0, -1.0}), rv(Shape{2}, {4.0, 0.25});
  BatchNormOptions opt;
  opt.training = false;
  opt.eps = 0.0 + 1e-12;
  auto y = batch_norm(tape.constant(xv), VarD(), VarD(), &rm, &rv, opt);
  EXPECT_NEAR(y.value().at({0, 0, 0, 0, 1}), (2 - 1) / 2.0, 1e-9);
  EXPECT_NEAR(y.value().at({1, 1, 0, 0, 0}), (7 + 1) / 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(rm[0], 1.0);  // untouched
  EXPECT_DOUBLE_EQ(rv[1], 0.25);
}

TEST(BatchNormForward, ChannelsMatchNaiveStatistics) {
  auto x = test::uniform({3, 4, 3, 2, 5}, 90, -2, 3);
  Tape<double> tape;
  auto y = batch_norm(tape.constant(x), VarD(), VarD(), nullptr, nullptr, BatchNormOptions{});
  for (Index c = 0; c < 4; ++c) {
    double m = 0, v = 0;
    const Index M = 3 * 30;
    for (Index n = 0; n < 3; ++n)
      for (Index i = 0; i < 30; ++i) m += x[(n * 4 + c) * 30 + i];
    m /= M;
    for (Index n = 0; n < 3; ++n)
      for (Index i = 0; i < 30; ++i) v += std::pow(x[(n * 4 + c) * 30 + i] - m, 2);
    v /= M;
    for (Index n = 0; n < 3; ++n)
      for (Index i = 0; i < 30; ++i) {
        const Index k = (n * 4 + c) * 30 + i;
        ASSERT_NEAR(y.value()[k], (x[k] - m) / std::sqrt(v + 1e-5), 1e-12);
      }
  }
}

TEST(LayerNormForward, HandComputed) {
  Tape<double> tape;
  auto y = layer_norm(tape.constant(Tensor<double>(Shape{1, 4}, {1, 2, 3, 4})), VarD(), VarD(), 1e-12);
  const double is = 1 / std::sqrt(1.25);
  EXPECT_NEAR(y.value()[0], -1.5 * is, 1e-9);
  EXPECT_NEAR(y.value()[3], 1.5 * is, 1e-9);
}

TEST(LossForward, SigmoidCrossEntropyStableAndWeighted) {
  Tape<double> tape;
  auto x = tape.constant(Tensor<double>(Shape{3}, {0.0, 100.0, -100.0}));
  auto z = tape.constant(Tensor<double>(Shape{3}, {1.0, 0.0, 1.0}));
  auto l = sigmoid_cross_entropy(x, z, Reduction::None);
  EXPECT_NEAR(l.value()[0], std::log(2.0), 1e-12);
  EXPECT_NEAR(l.value()[1], 100.0, 1e-9);  // confident and wrong: no overflow
  EXPECT_NEAR(l.value()[2], 100.0, 1e-9);
  auto lw = sigmoid_cross_entropy(x, z, Reduction::Sum, 3.0);
  EXPECT_NEAR(lw.item(), 3 * std::log(2.0) + 100.0 + 300.0, 1e-9);
  auto lm = sigmoid_cross_entropy(x, z, Reduction::Mean);
  EXPECT_NEAR(lm.item(), (std::log(2.0) + 200.0) / 3, 1e-9);
}

TEST(LossForward, GaussianDensitiesAgree) {
  // A full-covariance Gaussian with diagonal L equals the diagonal Gaussian with log-scale log L_ii.
  Tape<double> tape;
  auto x = tape.constant(test::uniform({4, 3}, 100));
  auto mu = tape.constant(test::uniform({3}, 101));
  Tensor<double> L(Shape{3, 3});
  Tensor<double> ls(Shape{3});
  for (Index i = 0; i < 3; ++i) {
    L.at({i, i}) = 0.5 + i;
    ls[i] = std::log(0.5 + i);
  }
  auto full = gaussian_full_log_density(x, mu, tape.constant(L));
  auto diag = gaussian_diag_log_density(x, mu, tape.constant(ls));
  ASSERT_EQ(full.shape(), (Shape{4}));
  for (Index r = 0; r < 4; ++r) EXPECT_NEAR(full.value()[r], diag.value()[r], 1e-12);
  // Standard normal at 0 in 1-D: −½ log 2π.
  auto p0 = gaussian_diag_log_density(tape.constant(Tensor<double>(Shape{1}, 0.0)),
                                      tape.constant(Tensor<double>(Shape{1}, 0.0)),
                                      tape.constant(Tensor<double>(Shape{1}, 0.0)));
  EXPECT_NEAR(p0.value()[0], -0.5 * std::log(2 * M_PI), 1e-12);
  Tensor<double> bad = L;
  bad.at({1, 1}) = -1.0;
  EXPECT_THROW(gaussian_full_log_density(x, mu, tape.constant(bad)), Error);
}

TEST(ElementwiseForward, VectorisedFloatMatchesScalarFormulasIncludingExtremes) {
  // 40 values (packet body + tail) from −100 to 100 through every transcendental op.
  Tensor<float> xv(Shape{40});
  for (Index i = 0; i < 40; ++i) xv[i] = -100.f + 200.f * static_cast<float>(i) / 39.f;
  xv[3] = -1e-3f;
  xv[4] = 1e-3f;
  Tape<float> tape;
  auto x = tape.constant(xv);
  auto e = elu(x, 0.5), s = sigmoid(x), t = tanh(x), sp = softplus(x);
  auto ez = exp(x * 0.05), lg = log(x * x + 1.0);
  for (Index i = 0; i < 40; ++i) {
    const double v = xv[i];
    const auto close = [&](float got, double want, const char* op) {
      EXPECT_NEAR(got, want, 1e-6 + 2e-6 * std::abs(want)) << op << "(" << v << ")";
    };
    close(e.value()[i], v > 0 ? v : 0.5 * std::expm1(v), "elu");
    close(s.value()[i], 1 / (1 + std::exp(-v)), "sigmoid");
    close(t.value()[i], std::tanh(v), "tanh");
    close(sp.value()[i], std::max(v, 0.0) + std::log1p(std::exp(-std::abs(v))), "softplus");
    close(ez.value()[i], std::exp(0.05 * static_cast<double>(static_cast<float>(v * 0.05) / 0.05)), "exp");
    close(lg.value()[i], std::log(static_cast<double>(static_cast<float>(v * v + 1.0))), "log");
  }
  auto l = sigmoid_cross_entropy(x, tape.constant(Tensor<float>(Shape{40}, 0.25f)), Reduction::None, 2.0);
  for (Index i = 0; i < 40; ++i) {
    const double v = xv[i], z = 0.25, L = 1 + (2.0 - 1) * z;
    const double want = (1 - z) * v + L * (std::max(-v, 0.0) + std::log1p(std::exp(-std::abs(v))));
    EXPECT_NEAR(l.value()[i], want, 1e-5 + 2e-6 * std::abs(want)) << "sce(" << v << ")";
  }
}

TEST(ReduceForward, LogSumExpStable) {
  Tape<double> tape;
  auto x = tape.constant(Tensor<double>(Shape{2, 2}, {1000.0, 1000.0, -5.0, 0.0}));
  auto l = logsumexp(x, 1);
  EXPECT_NEAR(l.value()[0], 1000.0 + std::log(2.0), 1e-9);
  EXPECT_NEAR(l.value()[1], std::log(std::exp(-5.0) + 1.0), 1e-12);
}

}  // namespace
}  // namespace voxgrasp
