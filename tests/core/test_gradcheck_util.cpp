// The gradient checker itself: it must reject a wrong backward and name the worst element.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/gradcheck.h"
#include "core/ops.h"
#include "test_util.h"

namespace voxgrasp {
namespace {

// A test-only op y = 2·x whose backward is scaled by kPermille/1000 (1010: off by 1%).
template <int kPermille>
void scaled_backward(Tape<double>& tape, Node<double>& n) {
  if (!tape.needs_grad(n.in[0])) return;
  Tensor<double>& gx = tape.grad_buffer(n.in[0]);
  for (Index i = 0; i < gx.size(); ++i) gx[i] += (kPermille / 1000.0) * 2.0 * n.grad[i];
}

template <int kPermille>
VarD twice(const VarD& x) {
  VarD out = x.tape().record("twice", &scaled_backward<kPermille>, {x});
  Node<double>& n = x.tape().node(out);
  n.value.resize(x.shape());
  for (Index i = 0; i < x.size(); ++i) n.value[i] = 2.0 * x.value()[i];
  return out;
}

TEST(GradcheckUtil, AcceptsCorrectCustomOp) {
  auto r = gradcheck("twice", [](TapeD&, const std::vector<VarD>& in) { return twice<1000>(in[0]); },
                     {{"x", test::uniform({3, 5}, 1)}});
  EXPECT_TRUE(r.ok) << r.str();
  EXPECT_EQ(r.checked, 15);
  EXPECT_EQ(r.failures, 0);
}

TEST(GradcheckUtil, RejectsBackwardOffByOnePercent) {
  auto r = gradcheck("twice_wrong", [](TapeD&, const std::vector<VarD>& in) { return twice<1010>(in[0]) * in[1]; },
                     {{"a", test::uniform({3, 5}, 2, 0.5, 1.0)}, {"b", test::uniform({3, 5}, 3, 0.5, 1.0)}});
  EXPECT_FALSE(r.ok) << r.str();
  EXPECT_EQ(r.input, "a");  // b's gradient (through mul) is right; a's is 1% off
  EXPECT_EQ(r.failures, 15);
  EXPECT_EQ(r.checked, 30);
  EXPECT_NEAR(r.analytic / r.numeric, 1.01, 1e-6);
  const std::string s = r.str();
  EXPECT_NE(s.find("twice_wrong"), std::string::npos) << s;
  EXPECT_NE(s.find("FAIL"), std::string::npos) << s;
  EXPECT_NE(s.find("a["), std::string::npos) << s;
}

TEST(GradcheckUtil, RejectsWrongParameterGradient) {
  Parameter<double> p("layer.weight", test::uniform({4}, 4, 0.5, 1.0));
  auto r = gradcheck("param_wrong",
                     [&](TapeD& tape, const std::vector<VarD>& in) { return twice<990>(tape.param(p)) * in[0]; },
                     {{"x", test::uniform({4}, 5)}}, {&p});
  EXPECT_FALSE(r.ok) << r.str();
  EXPECT_EQ(r.input, "layer.weight");
}

TEST(GradcheckUtil, InvalidOptionsThrow) {
  GradcheckOptions o;
  o.eps = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(
      gradcheck(
          "x", [](TapeD&, const std::vector<VarD>& in) { return in[0]; }, {{"x", test::uniform({2}, 6)}}, {}, o),
      Error);
}

}  // namespace
}  // namespace voxgrasp
