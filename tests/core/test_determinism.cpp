// Bitwise determinism regardless of memory address: tensor storage is 64-byte aligned, so a
// vectorised op (whose unaligned head would otherwise run in scalar code and round differently)
// gives the same bits for the same values wherever its buffers live.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "core/ops_conv.h"
#include "core/ops_elementwise.h"
#include "core/ops_linalg.h"
#include "core/ops_loss.h"
#include "core/ops_norm.h"
#include "core/ops_reduce.h"
#include "core/random.h"
#include "core/tape.h"

namespace voxgrasp {
namespace {

bool aligned64(const float* p) { return reinterpret_cast<std::uintptr_t>(p) % 64 == 0; }

bool bitwise_equal(const TensorF& a, const TensorF& b) {
  return a.shape() == b.shape() && std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<size_t>(a.size())) == 0;
}

TensorF random_tensor(const Shape& s, std::uint64_t seed, double scale = 2.0) {
  Rng rng(seed);
  TensorF t(s);
  for (Index i = 0; i < t.size(); ++i) t[i] = static_cast<float>(rng.normal() * scale);
  return t;
}

// Copies of t, each allocated after a differently sized heap block, so that with a 16-byte
// aligned allocator their addresses would differ modulo 64.
std::vector<std::unique_ptr<TensorF>> scattered_copies(const TensorF& t, int n, std::vector<std::vector<char>>* pads) {
  std::vector<std::unique_ptr<TensorF>> out;
  for (int i = 0; i < n; ++i) {
    pads->emplace_back(static_cast<size_t>(16 * i + 8));
    out.push_back(std::make_unique<TensorF>(t));
  }
  return out;
}

TEST(Determinism, TensorStorageIs64ByteAligned) {
  std::vector<std::vector<char>> pads;
  for (Index n : {1, 3, 17, 100, 4097}) {
    pads.emplace_back(static_cast<size_t>(n * 3 + 5));
    TensorF t(Shape{n});
    EXPECT_TRUE(aligned64(t.data())) << "numel " << n;
    t.resize(Shape{n * 7 + 1});  // regrowth reallocates
    EXPECT_TRUE(aligned64(t.data())) << "numel " << n * 7 + 1;
    TensorF c = t;
    EXPECT_TRUE(aligned64(c.data()));
  }
  TapeF tape;
  auto x = tape.constant(random_tensor(Shape{5, 33}, 1));
  auto y = elu(x);
  EXPECT_TRUE(aligned64(x.value().data()));
  EXPECT_TRUE(aligned64(y.value().data()));
}

// The same ELU / sigmoid / linear / conv3d / batch norm forward and backward on copies of one
// input at different addresses, each on its own tape, give identical bits.
TEST(Determinism, OpsGiveTheSameBitsAtAnyAddress) {
  // Odd sizes so that vectorised loops have heads and tails.
  const TensorF x0 = random_tensor(Shape{3, 2, 9, 10, 11}, 2);
  const TensorF w0 = random_tensor(Shape{4, 2, 3, 3, 3}, 3, 0.3);
  const TensorF m0 = random_tensor(Shape{7, 1001}, 4);
  const TensorF lw0 = random_tensor(Shape{13, 1001}, 5, 0.05);
  const TensorF lb0 = random_tensor(Shape{13}, 6);
  std::vector<std::vector<char>> pads;
  auto xs = scattered_copies(x0, 4, &pads);
  auto ms = scattered_copies(m0, 4, &pads);

  struct Result {
    TensorF elu, sig, lin, conv, bn, gx, gm, gw;
  };
  auto run = [&](const TensorF& x, const TensorF& m) {
    Parameter<float> w("w", w0), lw("lw", lw0), lb("lb", lb0);
    TensorF rm(Shape{4}, 0.f), rv(Shape{4}, 1.f);
    TapeF tape;
    auto vx = tape.input(x);
    auto vm = tape.input(m);
    auto e = elu(vx);
    auto s = sigmoid(vm);
    auto l = linear(s, tape.param(lw), tape.param(lb));
    auto c = conv3d(e, tape.param(w), Conv3dOptions{1, PadMode::Same, 0});
    auto b = batch_norm(c, Var<float>(), Var<float>(), &rm, &rv, BatchNormOptions{});
    auto loss = add(sum(elu(b)), sum(tanh(l)));
    tape.backward(loss);
    return Result{e.value(), s.value(), l.value(), c.value(), b.value(), tape.grad(vx), tape.grad(vm), w.grad};
  };
  const Result ref = run(*xs[0], *ms[0]);
  for (size_t i = 1; i < xs.size(); ++i) {
    const Result r = run(*xs[i], *ms[i]);
    EXPECT_TRUE(bitwise_equal(ref.elu, r.elu)) << "elu, copy " << i;
    EXPECT_TRUE(bitwise_equal(ref.sig, r.sig)) << "sigmoid, copy " << i;
    EXPECT_TRUE(bitwise_equal(ref.lin, r.lin)) << "linear, copy " << i;
    EXPECT_TRUE(bitwise_equal(ref.conv, r.conv)) << "conv3d, copy " << i;
    EXPECT_TRUE(bitwise_equal(ref.bn, r.bn)) << "batch_norm, copy " << i;
    EXPECT_TRUE(bitwise_equal(ref.gx, r.gx)) << "grad x, copy " << i;
    EXPECT_TRUE(bitwise_equal(ref.gm, r.gm)) << "grad m, copy " << i;
    EXPECT_TRUE(bitwise_equal(ref.gw, r.gw)) << "grad conv weight, copy " << i;
  }
}

}  // namespace
}  // namespace voxgrasp
