// The tape: fan-out, constants, parameters, input-leaf gradients, no-grad mode, reuse after clear.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/ops.h"
#include "test_util.h"

namespace voxgrasp {
namespace {

TEST(Tensor, ShapeIndexingAndReshape) {
  Tensor<float> t(Shape{2, 3, 4});
  EXPECT_EQ(t.size(), 24);
  EXPECT_EQ(t.shape().str(), "[2,3,4]");
  t.at({1, 2, 3}) = 5.f;
  EXPECT_EQ(t[23], 5.f);
  t.reshape(Shape{4, -1});
  EXPECT_EQ(t.shape(), (Shape{4, 6}));
  EXPECT_THROW(t.reshape(Shape{5, 5}), Error);
  EXPECT_THROW(Shape({1, 2, 3, 4, 5, 6}), Error);
  EXPECT_EQ(Tensor<double>::scalar(3.0).ndim(), 0);
  EXPECT_EQ(Tensor<double>::scalar(3.0).item(), 3.0);
}

TEST(Tensor, ResizeKeepsCapacity) {
  Tensor<float> t(Shape{1000});
  const float* p = t.data();
  t.resize(Shape{10, 10});
  t.resize(Shape{999});
  EXPECT_EQ(t.data(), p);
}

TEST(Tape, FanOutAccumulatesBothContributions) {
  // y = x * x + x  -> dy/dx = 2x + 1, x used three times.
  Tape<double> tape;
  Tensor<double> xv(Shape{3}, {1.0, -2.0, 0.5});
  auto x = tape.input(xv);
  auto y = sum(x * x + x);
  tape.backward(y);
  const auto& g = tape.grad(x);
  for (Index i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(g[i], 2 * xv[i] + 1);
}

TEST(Tape, ConstantsGetNoGradientAndNoBackwardWork) {
  Tape<double> tape;
  auto c = tape.constant(test::uniform(Shape{4, 5}, 1));
  auto c2 = exp(c) * 2.0;  // depends only on constants: 2 nodes, no backward
  auto x = tape.input(test::uniform(Shape{4, 5}, 2));
  auto loss = sum(c2 * x);  // mul + sum need backward
  EXPECT_FALSE(c.requires_grad());
  EXPECT_FALSE(c2.requires_grad());
  EXPECT_TRUE(loss.requires_grad());
  tape.backward(loss);
  EXPECT_EQ(tape.backward_calls(), 2);  // mul and sum only
  EXPECT_FALSE(tape.has_grad(c));
  EXPECT_FALSE(tape.has_grad(c2));
  EXPECT_EQ(tape.node(c).grad.size(), 0);  // never allocated
  EXPECT_EQ(tape.node(c2).grad.size(), 0);
  EXPECT_TRUE(tape.has_grad(x));
  for (Index i = 0; i < 20; ++i) EXPECT_DOUBLE_EQ(tape.grad(x)[i], c2.value()[i]);
}

TEST(Tape, ParameterGradAccumulatesAcrossUsesAndSteps) {
  Parameter<double> w("w", Tensor<double>(Shape{2}, {3.0, -1.0}));
  Tape<double> tape;
  for (int step = 0; step < 2; ++step) {
    tape.clear();
    auto a = tape.param(w);
    auto b = tape.param(w);           // two leaves for one parameter
    tape.backward(sum(a * 2.0 + b));  // d/dw = 3 per use of the step
  }
  EXPECT_DOUBLE_EQ(w.grad[0], 6.0);
  EXPECT_DOUBLE_EQ(w.grad[1], 6.0);
  w.zero_grad();
  EXPECT_DOUBLE_EQ(w.grad[0], 0.0);
}

TEST(Tape, NoGradModeSavesNothing) {
  Parameter<float> w("w", Tensor<float>(Shape{3, 4}, 0.5f));
  Tape<float> tape;
  {
    NoGradGuard<float> ng(tape);
    auto x = tape.input(Tensor<float>(Shape{2, 4}, 1.f));
    auto y = relu(linear(x, tape.param(w)));
    EXPECT_FALSE(y.requires_grad());
    EXPECT_FLOAT_EQ(y.value()[0], 2.f);
    EXPECT_THROW(tape.backward(sum(y)), Error);
  }
  EXPECT_TRUE(tape.grad_enabled());
}

TEST(Tape, ClearReusesNodeBuffers) {
  Tape<float> tape;
  Tensor<float> big(Shape{64, 100}, 1.f);
  auto run = [&] {
    tape.clear();
    auto x = tape.input(big);
    auto y = tanh(x * 3.0);
    tape.backward(sum(y));
    return y;
  };
  auto y1 = run();
  const float* p = tape.node(y1).value.data();
  const float* g = tape.node(y1).grad.data();
  auto y2 = run();
  EXPECT_EQ(y1.id(), y2.id());
  EXPECT_EQ(tape.node(y2).value.data(), p);
  EXPECT_EQ(tape.node(y2).grad.data(), g);
}

TEST(Tape, GradientOfUnreachedInputIsZero) {
  Tape<double> tape;
  auto x = tape.input(test::uniform(Shape{3}, 3));
  auto z = tape.input(test::uniform(Shape{3}, 4));
  tape.backward(sum(x));
  EXPECT_FALSE(tape.has_grad(z));
  EXPECT_EQ(tape.grad(z).size(), 3);
  EXPECT_EQ(tape.grad(z)[0], 0.0);
  (void)z;
}

// grad() hands out no buffer the tape keeps: the zero gradients of two unreached values of
// different shapes stay what they are side by side (they once shared one resized buffer).
TEST(Tape, GradientsOfUnreachedValuesDoNotAlias) {
  Tape<double> tape;
  auto x = tape.input(test::uniform(Shape{3}, 3));
  auto a = tape.input(test::uniform(Shape{3}, 4));
  auto b = tape.input(test::uniform(Shape{2, 5}, 5));
  tape.backward(sum(x));
  const auto& ga = tape.grad(a);
  const auto& gb = tape.grad(b);
  EXPECT_EQ(ga.shape(), Shape{3});
  EXPECT_EQ(gb.shape(), (Shape{2, 5}));
  EXPECT_NE(ga.data(), gb.data());
  for (Index i = 0; i < ga.size(); ++i) EXPECT_EQ(ga[i], 0.0);
  for (Index i = 0; i < gb.size(); ++i) EXPECT_EQ(gb[i], 0.0);
}

TEST(Tape, ErrorsNameOpAndShapes) {
  Tape<float> tape;
  auto a = tape.input(Tensor<float>(Shape{2, 3}));
  auto b = tape.input(Tensor<float>(Shape{4, 5}));
  try {
    add(a, b);
    FAIL() << "expected a throw";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("add"), std::string::npos) << m;
    EXPECT_NE(m.find("[2,3]"), std::string::npos) << m;
    EXPECT_NE(m.find("[4,5]"), std::string::npos) << m;
  }
  auto x4 = tape.input(Tensor<float>(Shape{1, 2, 3, 4}));
  auto w = tape.input(Tensor<float>(Shape{2, 2, 3, 3, 3}));
  try {
    conv3d(x4, w);
    FAIL() << "expected a throw";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("conv3d"), std::string::npos) << m;
    EXPECT_NE(m.find("[1,2,3,4]"), std::string::npos) << m;
  }
  EXPECT_THROW(matmul(a, a), Error);
  EXPECT_THROW(tape.backward(a), Error);  // not one element
  Tape<float> other;
  auto c = other.input(Tensor<float>(Shape{2, 3}));
  EXPECT_THROW(add(a, c), Error);
}

TEST(Broadcast, PerFeatureAndPerChannel) {
  Tape<double> tape;
  auto x = tape.input(test::uniform(Shape{2, 3, 2, 2, 2}, 5));
  auto c = tape.input(Tensor<double>(Shape{3}, {10, 20, 30}));
  auto y = x + c;
  EXPECT_EQ(y.shape(), x.shape());
  EXPECT_DOUBLE_EQ(y.value().at({1, 2, 1, 0, 1}), x.value().at({1, 2, 1, 0, 1}) + 30);
  auto f = tape.input(test::uniform(Shape{4, 3}, 6));
  auto z = f * c;
  EXPECT_DOUBLE_EQ(z.value().at({3, 1}), f.value().at({3, 1}) * 20);
  auto col = tape.input(test::uniform(Shape{4, 1}, 7));
  auto w = f - col;
  EXPECT_DOUBLE_EQ(w.value().at({2, 2}), f.value().at({2, 2}) - col.value()[2]);
  EXPECT_THROW(f + tape.input(Tensor<double>(Shape{2})), Error);
}

TEST(ConvShapes, TensorFlowSamePaddingAndDeconvSizes) {
  Conv3dOptions same2{2, PadMode::Same, 0};
  EXPECT_EQ(conv_output_dim(30, 3, same2).out, 15);
  EXPECT_EQ(conv_output_dim(13, 3, same2).out, 7);
  EXPECT_EQ(conv_output_dim(30, 3, same2).pad_before, 0);  // total pad 1: 0 before, 1 after
  EXPECT_EQ(conv_output_dim(13, 3, same2).pad_before, 1);  // total pad 2
  EXPECT_EQ(conv_output_dim(32, 3, Conv3dOptions{}).out, 30);
  EXPECT_EQ(conv_output_dim(7, 3, Conv3dOptions{1, PadMode::Same, 0}).out, 7);
  Tape<float> tape;
  auto x = tape.constant(Tensor<float>(Shape{1, 2, 7, 7, 7}));
  auto w = tape.constant(Tensor<float>(Shape{2, 3, 3, 3, 3}));
  EXPECT_EQ(conv_transpose3d(x, w, {2, 0}).shape(), (Shape{1, 3, 15, 15, 15}));
  auto x2 = tape.constant(Tensor<float>(Shape{1, 2, 15, 15, 15}));
  auto w2 = tape.constant(Tensor<float>(Shape{2, 1, 4, 4, 4}));
  EXPECT_EQ(conv_transpose3d(x2, w2, {2, 0}).shape(), (Shape{1, 1, 32, 32, 32}));
}

}  // namespace
}  // namespace voxgrasp
