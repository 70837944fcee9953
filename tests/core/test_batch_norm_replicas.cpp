// Batch norm on data-parallel replicas (Tape::set_replicas): replicas that each hold a slice of
// one batch compute, after summing their parameter gradients, what one tape computes on the whole
// batch: outputs, input gradients, gamma/beta gradients and the running statistics (double, to
// 1e-12). Slices of unequal size included; [N, F] and [B, C, D, H, W].
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/ops.h"
#include "tests/core/test_util.h"
#include "tests/core/thread_replicas.h"

namespace voxgrasp {
namespace {

// Rows [begin, end) (axis 0) of t.
Tensor<double> rows_of(const Tensor<double>& t, Index begin, Index end) {
  std::vector<Index> dims = t.shape().dims();
  const Index stride = t.size() / dims[0];
  dims[0] = end - begin;
  Tensor<double> out{Shape(dims)};
  std::copy(t.data() + begin * stride, t.data() + end * stride, out.data());
  return out;
}

struct BatchNormResult {
  Tensor<double> y, gx;                      // the slice's rows
  Tensor<double> ggamma, gbeta;              // after summing over the replicas
  Tensor<double> running_mean, running_var;  // after one training step
};

// batch_norm on x's rows [begin, end) in training mode, loss Σ y·w over those rows, backward;
// with `replicas` the parameter gradients are summed over them afterwards.
BatchNormResult run_batch_norm(const Tensor<double>& x, const Tensor<double>& w, Index begin, Index end,
                               const Replicas* replicas) {
  const Index C = x.dim(1);
  Parameter<double> gamma("gamma", test::uniform(Shape{C}, 5, 0.5, 1.5)), beta("beta", test::uniform(Shape{C}, 6));
  Tensor<double> rm = test::uniform(Shape{C}, 7), rv = test::uniform(Shape{C}, 8, 0.5, 2.0);
  Tape<double> tape;
  tape.set_replicas(replicas);
  Var<double> xv = tape.input(rows_of(x, begin, end));
  Var<double> y = batch_norm(xv, tape.param(gamma), tape.param(beta), &rm, &rv);
  tape.backward(sum(y * tape.constant(rows_of(w, begin, end))));
  if (replicas) {
    replicas->sum(gamma.grad.data(), static_cast<size_t>(C));
    replicas->sum(beta.grad.data(), static_cast<size_t>(C));
  }
  return {y.value(), tape.grad(xv), gamma.grad, beta.grad, rm, rv};
}

void expect_near(const Tensor<double>& a, const Tensor<double>& b, const char* what) {
  ASSERT_EQ(a.shape(), b.shape()) << what;
  for (Index i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-12) << what << " [" << i << "]";
}

// The replicas split x's rows at `cuts` (replica r: rows [cuts[r], cuts[r + 1])).
void expect_replicas_match_one_tape(const Shape& shape, const std::vector<Index>& cuts) {
  const Tensor<double> x = test::uniform(shape, 1, -2.0, 3.0), w = test::uniform(shape, 2);
  const BatchNormResult whole = run_batch_norm(x, w, 0, shape.dims()[0], nullptr);
  const int n = static_cast<int>(cuts.size()) - 1;
  test::ThreadReplicaGroup group(n);
  std::vector<BatchNormResult> parts(static_cast<size_t>(n));
  group.run([&](int r) {
    parts[static_cast<size_t>(r)] =
        run_batch_norm(x, w, cuts[static_cast<size_t>(r)], cuts[static_cast<size_t>(r + 1)], &group.replica(r));
  });
  for (int r = 0; r < n; ++r) {
    const BatchNormResult& p = parts[static_cast<size_t>(r)];
    const Index b = cuts[static_cast<size_t>(r)], e = cuts[static_cast<size_t>(r + 1)];
    expect_near(p.y, rows_of(whole.y, b, e), "y");
    expect_near(p.gx, rows_of(whole.gx, b, e), "dL/dx");
    expect_near(p.ggamma, whole.ggamma, "dL/dgamma");
    expect_near(p.gbeta, whole.gbeta, "dL/dbeta");
    expect_near(p.running_mean, whole.running_mean, "running mean");
    expect_near(p.running_var, whole.running_var, "running var");
  }
}

TEST(BatchNormReplicas, TwoEqualSlicesOfFeaturesMatchOneTape) {
  expect_replicas_match_one_tape(Shape{8, 3}, {0, 4, 8});
}

TEST(BatchNormReplicas, UnequalSlicesMatchOneTape) { expect_replicas_match_one_tape(Shape{9, 4}, {0, 1, 3, 9}); }

TEST(BatchNormReplicas, ChannelsOfVolumesMatchOneTape) {
  expect_replicas_match_one_tape(Shape{4, 2, 3, 2, 3}, {0, 1, 4});
}

// One row per replica is enough: the statistics are the whole batch's.
TEST(BatchNormReplicas, OneRowPerReplicaIsEnough) { expect_replicas_match_one_tape(Shape{2, 3}, {0, 1, 2}); }

// A failure on one replica reaches every replica through agree(): the failing one reports it.
TEST(BatchNormReplicas, AgreeEndsEveryReplica) {
  test::ThreadReplicaGroup group(3);
  std::vector<int> quiet(3, -1);
  std::vector<std::string> messages(3);
  group.run([&](int r) {
    try {
      group.replica(r).agree(r == 1 ? "disk full" : "");
    } catch (const ReplicaFailure& e) {
      quiet[static_cast<size_t>(r)] = e.quiet() ? 1 : 0;
      messages[static_cast<size_t>(r)] = e.what();
    }
  });
  EXPECT_EQ(quiet, (std::vector<int>{1, 0, 1}));
  EXPECT_EQ(messages[1], "rank 1: disk full");
  group.run([&](int r) { group.replica(r).agree(""); });  // nobody failed: returns
}

}  // namespace
}  // namespace voxgrasp
