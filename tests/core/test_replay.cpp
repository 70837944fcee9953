// Record once, replay: for every op family, a graph recorded on inputs A and replayed on inputs B
// gives bit for bit the values and gradients of a fresh recording on B, into the same buffers.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>

#include "core/error.h"
#include "core/ops.h"
#include "test_util.h"

namespace voxgrasp {
namespace {

using test::away_from_zero;
using test::uniform;
using Ins = std::vector<VarD>;
using Build = std::function<VarD(TapeD&, const Ins&)>;

bool same_bits(const Tensor<double>& a, const Tensor<double>& b) {
  return a.shape() == b.shape() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The graph's scalar loss: sum of the output weighted by a fixed ramp (so each element's gradient
// differs).
VarD weighted_sum(const VarD& y) {
  Tensor<double> w(y.shape());
  for (Index i = 0; i < w.size(); ++i) w[i] = 0.5 + 0.01 * static_cast<double>(i % 17);
  return sum(y * y.tape().constant(w));
}

// Records f on a, replays on b (twice, with a replay on a in between) and compares with a fresh
// recording on b: output value, loss, every input's gradient, every parameter's gradient.
void expect_replay_equals_fresh(const char* name, const Build& f, const std::vector<Tensor<double>>& a,
                                const std::vector<Tensor<double>>& b, std::vector<ParameterD*> params = {}) {
  SCOPED_TRACE(name);
  TapeD rec;
  Ins in;
  for (const auto& t : a) in.push_back(rec.input(t));
  VarD y = f(rec, in);
  VarD loss = weighted_sum(y);
  std::vector<const double*> buffers;
  for (int i = 0; i < rec.size(); ++i) buffers.push_back(rec.node(i).value.data());
  for (const std::vector<Tensor<double>>* vals : {&b, &a, &b}) {
    for (size_t k = 0; k < in.size(); ++k) rec.set_value(in[k], (*vals)[k]);
    rec.replay();
    for (ParameterD* p : params) p->zero_grad();
    rec.backward(loss);
  }
  // Replays reuse the recorded buffers.
  for (int i = 0; i < rec.size(); ++i) EXPECT_EQ(rec.node(i).value.data(), buffers[static_cast<size_t>(i)]) << i;
  std::vector<Tensor<double>> replay_param_grads;
  for (ParameterD* p : params) replay_param_grads.push_back(p->grad);

  TapeD fresh;
  Ins fin;
  for (const auto& t : b) fin.push_back(fresh.input(t));
  for (ParameterD* p : params) p->zero_grad();
  VarD fy = f(fresh, fin);
  VarD floss = weighted_sum(fy);
  fresh.backward(floss);
  EXPECT_TRUE(same_bits(y.value(), fy.value())) << "value";
  EXPECT_TRUE(same_bits(loss.value(), floss.value())) << "loss";
  for (size_t k = 0; k < in.size(); ++k) EXPECT_TRUE(same_bits(rec.grad(in[k]), fresh.grad(fin[k]))) << "grad " << k;
  for (size_t k = 0; k < params.size(); ++k)
    EXPECT_TRUE(same_bits(replay_param_grads[k], params[k]->grad)) << "param grad " << k;
  // And the replay did change something: B's values differ from A's.
  TapeD ta;
  Ins ain;
  for (const auto& t : a) ain.push_back(ta.input(t));
  EXPECT_FALSE(same_bits(f(ta, ain).value(), fy.value())) << "inputs A and B give the same value";
}

TEST(Replay, Elementwise) {
  expect_replay_equals_fresh("binary and broadcast",
                             [](TapeD&, const Ins& v) { return (v[0] + v[1]) * v[0] - v[1] / (v[2] + 3.0); },
                             {uniform({3, 5}, 1), uniform({5}, 2), uniform({3, 5}, 3)},
                             {uniform({3, 5}, 4), uniform({5}, 5), uniform({3, 5}, 6)});
  expect_replay_equals_fresh("unary",
                             [](TapeD&, const Ins& v) {
                               VarD x = v[0];
                               return relu(x) + elu(x, 0.7) + sigmoid(x) + tanh(x) + softplus(x) + exp(x) +
                                      log(square(x) + 1.0) + pow_scalar(x * x + 0.5, 1.5) +
                                      neg(mul_scalar(add_scalar(x, 0.2), 3.0));
                             },
                             {away_from_zero({4, 6}, 7)}, {away_from_zero({4, 6}, 8)});
}

TEST(Replay, ReduceAndShape) {
  expect_replay_equals_fresh(
      "reduce",
      [](TapeD&, const Ins& v) {
        return concat<double>({reshape(sum(v[0], 1), Shape{3, 1}), mean(v[0], 1, true), logsumexp(v[0], 1, true)}, 1) +
               mean(v[0]) * sum(v[0]);
      },
      {uniform({3, 4}, 10)}, {uniform({3, 4}, 11)});
  expect_replay_equals_fresh(
      "shape",
      [](TapeD&, const Ins& v) {
        VarD c = concat<double>({v[0], v[1]}, 1);  // [2, 7]
        return flatten(reshape(slice_cols(c, 1, 5), Shape{-1, 5})) * 2.0 + slice_cols(slice(c, 0, 1, 1), 2, 5);
      },
      {uniform({2, 3}, 12), uniform({2, 4}, 13)}, {uniform({2, 3}, 14), uniform({2, 4}, 15)});
}

TEST(Replay, LinalgWithParameters) {
  ParameterD w("w", uniform({4, 3}, 20)), bias("b", uniform({4}, 21));
  expect_replay_equals_fresh(
      "linear and matmul",
      [&](TapeD& t, const Ins& v) { return matmul(linear(v[0], t.param(w), t.param(bias)), v[1]); },
      {uniform({5, 3}, 22), uniform({4, 2}, 23)}, {uniform({5, 3}, 24), uniform({4, 2}, 25)}, {&w, &bias});
}

TEST(Replay, Convolutions) {
  ParameterD w("w", uniform({2, 2, 3, 3, 3}, 30)), wt("wt", uniform({2, 3, 3, 3, 3}, 31)), b("b", uniform({3}, 32));
  Conv3dOptions co;
  co.stride = 2;
  co.padding = PadMode::Same;
  ConvTranspose3dOptions cto;
  cto.stride = 2;
  expect_replay_equals_fresh("conv3d and conv_transpose3d",
                             [&](TapeD& t, const Ins& v) {
                               return conv_transpose3d(conv3d(v[0], t.param(w), co), t.param(wt), t.param(b), cto);
                             },
                             {uniform({2, 2, 5, 4, 5}, 33)}, {uniform({2, 2, 5, 4, 5}, 34)}, {&w, &wt, &b});
}

TEST(Replay, Norms) {
  Tensor<double> rm = uniform({3}, 40), rv = uniform({3}, 41, 0.5, 2.0);
  BatchNormOptions eval;
  eval.training = false;
  expect_replay_equals_fresh("batch_norm eval and layer_norm",
                             [&](TapeD&, const Ins& v) {
                               return layer_norm(batch_norm(v[0], v[1], v[2], &rm, &rv, eval), VarD(), VarD()) +
                                      batch_norm(v[0], VarD(), VarD(), &rm, &rv, eval);
                             },
                             {uniform({5, 3}, 42), uniform({3}, 43, 0.5, 1.5), uniform({3}, 44)},
                             {uniform({5, 3}, 45), uniform({3}, 46, 0.5, 1.5), uniform({3}, 47)});
}

TEST(Replay, BatchNormTrainingUpdatesRunningStatisticsAsAFreshStep) {
  // A training replay is a training step: it updates the running statistics exactly as a fresh
  // recording of the same step does.
  const Tensor<double> rm0 = uniform({3}, 50), rv0 = uniform({3}, 51, 0.5, 2.0);
  Tensor<double> rm = rm0, rv = rv0;
  BatchNormOptions train;
  TapeD rec;
  VarD x = rec.input(uniform({6, 3}, 52));
  VarD y = batch_norm(x, VarD(), VarD(), &rm, &rv, train);
  rec.set_value(x, uniform({6, 3}, 53));
  rec.replay();
  Tensor<double> rm2 = rm0, rv2 = rv0;
  {
    TapeD t;
    batch_norm(t.input(uniform({6, 3}, 52)), VarD(), VarD(), &rm2, &rv2, train);
    VarD fy = batch_norm(t.input(uniform({6, 3}, 53)), VarD(), VarD(), &rm2, &rv2, train);
    EXPECT_TRUE(same_bits(y.value(), fy.value()));
  }
  EXPECT_TRUE(same_bits(rm, rm2));
  EXPECT_TRUE(same_bits(rv, rv2));
}

TEST(Replay, LossesAndDensities) {
  Tensor<double> L = uniform({3, 3}, 60, -0.3, 0.3);
  for (Index i = 0; i < 3; ++i) L[i * 3 + i] = 0.8;
  expect_replay_equals_fresh(
      "losses",
      [&](TapeD& t, const Ins& v) {
        VarD z = t.constant(uniform({4, 3}, 61, 0.0, 1.0));
        VarD sce = sigmoid_cross_entropy(v[0], z, Reduction::None, 1.5) + sigmoid_cross_entropy(v[0], z);
        VarD se = squared_error(v[0], v[1], Reduction::None) + squared_error(v[0], v[1]);
        VarD dens = reshape(
            gaussian_diag_log_density(v[0], v[1], v[1] * 0.3) + gaussian_full_log_density(v[0], v[1], t.constant(L)),
            Shape{4, 1});
        return sce + se + dens;
      },
      {uniform({4, 3}, 62), uniform({4, 3}, 63)}, {uniform({4, 3}, 64), uniform({4, 3}, 65)});
}

TEST(Replay, FusedOps) {
  Tensor<double> rm = uniform({4}, 70), rv = uniform({4}, 71, 0.5, 2.0);
  Tensor<double> L({2, 3, 3});
  L.set_zero();
  for (Index k = 0; k < 2; ++k)
    for (Index i = 0; i < 3; ++i) L[(k * 3 + i) * 3 + i] = 0.5 + 0.3 * static_cast<double>(k + i);
  L[1 * 3 + 0] = 0.2;
  expect_replay_equals_fresh(
      "linear_bn_act, the mixtures and neg_log_posterior",
      [&](TapeD& t, const Ins& v) {
        LinearBnActOptions o;
        o.act = Act::Elu;
        VarD h = linear_bn_act(v[0], v[1], v[2], v[3], v[4], &rm, &rv, o);  // [2, 4]
        VarD x3 = slice_cols(h, 0, 3);
        VarD diag =
            gaussian_mixture_diag_log_density(x3, slice(slice_cols(v[1], 0, 2), 0, 0, 2) * 0.1, v[5], v[5] * 0.2);
        VarD full = gaussian_mixture_full_log_density(
            x3, v[6],
            slice_cols(v[5], 0, 3) + slice_cols(v[5], 3, 3) * 0.0 + t.constant(Tensor<double>(Shape{2, 3}, 0.1)),
            t.constant(L));
        return linear_bn_act(h, slice_cols(v[1], 0, 4), VarD(), VarD(), VarD(), nullptr, nullptr,
                             LinearBnActOptions{Act::Tanh}) +
               reshape(neg_log_posterior(diag, full, 0.5), Shape{2, 1});
      },
      {uniform({2, 5}, 72), uniform({4, 5}, 73), uniform({4}, 74), uniform({4}, 75, 0.5, 1.5), uniform({4}, 76),
       uniform({2, 6}, 77), uniform({2}, 78, -1.0, -0.3)},
      {uniform({2, 5}, 79), uniform({4, 5}, 80), uniform({4}, 81), uniform({4}, 82, 0.5, 1.5), uniform({4}, 83),
       uniform({2, 6}, 84), uniform({2}, 85, -1.0, -0.3)});
}

TEST(Replay, ParametersAreReadThroughTheirReference) {
  ParameterD w("w", uniform({2, 3}, 90));
  TapeD t;
  VarD x = t.constant(uniform({1, 3}, 91));
  VarD y = linear(x, t.param(w));
  w.value = uniform({2, 3}, 92);  // a training step changed the parameter's value
  t.replay();
  TapeD fresh;
  EXPECT_TRUE(same_bits(y.value(), linear(fresh.constant(uniform({1, 3}, 91)), fresh.param(w)).value()));
}

TEST(Replay, SetValueRefusesANewShapeAndNonLeaves) {
  TapeD t;
  VarD x = t.input(uniform({2, 3}, 100));
  VarD y = exp(x);
  EXPECT_THROW(t.set_value(x, uniform({3, 2}, 101)), Error);
  EXPECT_THROW(t.set_value(y, uniform({2, 3}, 102)), Error);
  ParameterD p("p", uniform({2}, 103));
  VarD pv = t.param(p);
  EXPECT_THROW(t.set_value(pv, uniform({2}, 104)), Error);
}

// A test-only op recorded without a forward function: replaying it must fail loudly.
void twice_backward(TapeD& tape, Node<double>& n) { tape.grad_buffer(n.in[0]).vec() += 2.0 * n.grad.vec(); }

TEST(Replay, RefusesAnOpWithoutAForward) {
  TapeD t;
  VarD x = t.input(uniform({3}, 110));
  VarD y = t.record("twice", &twice_backward, {x});
  t.node(y).value = x.value();
  EXPECT_THROW(t.replay(), Error);
}

}  // namespace
}  // namespace voxgrasp
