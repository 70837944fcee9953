// Learning tests that fail on a wrong implementation: XOR, autoencoder overfitting, MDN recovery
// of a known conditional mixture.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

#include "core/ops_loss.h"
#include "nn/layers.h"
#include "nn/mdn.h"
#include "nn/optim.h"
#include "nn/schedule.h"
#include "nn/voxel_autoencoder.h"

namespace voxgrasp {
namespace {

class SingleThread {  // tiny tensors: thread wake-ups would dominate
 public:
  SingleThread() : old_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SingleThread() { omp_set_num_threads(old_); }

 private:
  int old_;
};

TEST(Learning, MlpFitsXor) {
  SingleThread single;
  Rng rng(1);
  Sequential<float> mlp;
  add_mlp_blocks<float>(mlp, "", 2, {8}, NormKind::None, ActivationKind::Tanh, rng);
  mlp.add("out", std::make_unique<Linear<float>>(8, 1, rng, true, InitKind::Xavier));
  const TensorF x(Shape{4, 2}, {0, 0, 0, 1, 1, 0, 1, 1});
  const TensorF y(Shape{4, 1}, {0, 1, 1, 0});
  AdamOptions ao;
  ao.lr = 0.05;
  Adam<float> opt(mlp.parameters(), ao);
  TapeF tape;
  float first = 0, last = 0;
  for (int step = 0; step < 600; ++step) {
    tape.clear();
    opt.zero_grad();
    auto loss = sigmoid_cross_entropy(mlp.forward(tape.constant(x)), tape.constant(y));
    tape.backward(loss);
    opt.step();
    if (step == 0) first = loss.item();
    last = loss.item();
  }
  EXPECT_LT(last, 0.05f) << "first loss " << first;
  tape.clear();
  auto logits = mlp.forward(tape.constant(x));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(logits.value()[i] > 0, y[i] > 0.5f) << "sample " << i;
}

// Eight solid boxes and spheres in a 12³ grid; the partial view drops the voxels with j > 6.
void make_grids(int n, TensorF* partial, TensorF* full) {
  const int g = 12;
  *full = TensorF::zeros(Shape{n, 1, g, g, g});
  Rng rng(5);
  for (int s = 0; s < n; ++s) {
    const double cx = rng.uniform(4, 8), cy = rng.uniform(4, 8), cz = rng.uniform(4, 8);
    const double r = rng.uniform(2, 4);
    const bool sphere = s % 2 == 0;
    for (int i = 0; i < g; ++i)
      for (int j = 0; j < g; ++j)
        for (int k = 0; k < g; ++k) {
          const double dx = i - cx, dy = j - cy, dz = k - cz;
          const bool in = sphere ? dx * dx + dy * dy + dz * dz <= r * r
                                 : std::abs(dx) <= r && std::abs(dy) <= 0.7 * r && std::abs(dz) <= r;
          if (in) full->at({s, 0, i, j, k}) = 1.0f;
        }
  }
  *partial = *full;
  for (int s = 0; s < n; ++s)
    for (int i = 0; i < g; ++i)
      for (int j = 7; j < g; ++j)
        for (int k = 0; k < g; ++k) partial->at({s, 0, i, j, k}) = 0.0f;
}

TEST(Learning, SmallAutoencoderOverfitsEightGrids) {
  SingleThread single;
  TensorF partial, full;
  make_grids(8, &partial, &full);
  VoxelAutoencoder<float> ae(AutoencoderConfig::small());
  AdamOptions ao;
  ao.lr = 0.01;
  Adam<float> opt(ae.parameters(), ao);
  TapeF tape;
  float first = 0, last = 0;
  for (int step = 0; step < 400; ++step) {
    tape.clear();
    opt.zero_grad();
    auto loss = ae.loss(tape.constant(partial), tape.constant(full));
    tape.backward(loss);
    opt.step();
    if (step == 0) first = loss.item();
    last = loss.item();
  }
  EXPECT_LT(last, first / 10) << "first " << first << " last " << last;
}

// Trains the MDN on the known mixture and checks the recovered means within `tol` on held-out
// objects.
void check_mdn_recovery(NormKind norm, double tol) {
  MdnConfig cfg = MdnConfig::small();
  cfg.theta_dim = 2;
  cfg.object_widths = {32, 16};
  cfg.norm = norm;
  cfg.grasp_vector_version = 1;  // the object input is [features ‖ size]: no grasp type here
  Mdn<float> mdn(cfg);
  const int n = 2000, latent = cfg.encoder.latent;
  TensorF feat(Shape{n, latent}), size(Shape{n, 3}), theta(Shape{n, 2});
  Rng rng(7);
  // Component A: mean (f0, 0.5 + 0.5·f1); component B: mean (−f0, −0.5); sd 0.05; weights ½.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < latent; ++j) feat[i * latent + j] = static_cast<float>(rng.uniform(-1, 1));
    for (int j = 0; j < 3; ++j) size[i * 3 + j] = static_cast<float>(rng.uniform(0.05, 0.3));
    const float f0 = feat[i * latent], f1 = feat[i * latent + 1];
    const bool a = rng.bernoulli(0.5);
    theta[i * 2] = static_cast<float>((a ? f0 : -f0) + rng.normal(0, 0.05));
    theta[i * 2 + 1] = static_cast<float>((a ? 0.5f + 0.5f * f1 : -0.5f) + rng.normal(0, 0.05));
  }
  AdamOptions ao;
  ao.lr = 5e-3;
  Adam<float> opt(mdn.trainable_parameters(), ao);
  const MultiStepLr schedule(ao.lr, {150, 220}, 0.2);
  TapeF tape;
  const int batch = 100;
  TensorF fb(Shape{batch, latent}), sb(Shape{batch, 3}), tb(Shape{batch, 2});
  for (int epoch = 0; epoch < 250; ++epoch) {
    opt.set_lr(schedule.lr(epoch));
    for (int start = 0; start < n; start += batch) {
      std::copy(feat.data() + start * latent, feat.data() + (start + batch) * latent, fb.data());
      std::copy(size.data() + start * 3, size.data() + (start + batch) * 3, sb.data());
      std::copy(theta.data() + start * 2, theta.data() + (start + batch) * 2, tb.data());
      tape.clear();
      opt.zero_grad();
      auto loss = mdn.nll(mdn.forward_features(tape.constant(fb), tape.constant(sb)), tape.constant(tb));
      tape.backward(loss);
      opt.step();
    }
  }
  mdn.eval();
  TensorF ft(Shape{10, latent}), st(Shape{10, 3});
  for (Index i = 0; i < ft.size(); ++i) ft[i] = static_cast<float>(rng.uniform(-0.9, 0.9));
  for (Index i = 0; i < st.size(); ++i) st[i] = 0.15f;
  auto mixes = mdn.mixtures(tape, ft, st);
  for (int i = 0; i < 10; ++i) {
    const DiagonalMixture& m = mixes[i];
    const int a = m.overhead_component(1), b = m.side_component(1);
    ASSERT_NE(a, b);
    const double f0 = ft[i * latent], f1 = ft[i * latent + 1];
    EXPECT_NEAR(m.means(a, 0), f0, tol) << "object " << i;
    EXPECT_NEAR(m.means(a, 1), 0.5 + 0.5 * f1, tol) << "object " << i;
    EXPECT_NEAR(m.means(b, 0), -f0, tol) << "object " << i;
    EXPECT_NEAR(m.means(b, 1), -0.5, tol) << "object " << i;
    EXPECT_NEAR(m.weights[a], 0.5, 0.15) << "object " << i;
  }
}

// Means within 0.1 with and without batch norm (the fitted maps are typically within 0.03-0.065:
// a few ReLU units approximating linear maps of the features).
TEST(Learning, MdnRecoversKnownConditionalMixture) {
  SingleThread single;
  {
    SCOPED_TRACE("batch norm");
    check_mdn_recovery(NormKind::Batch, 0.1);
  }
  {
    SCOPED_TRACE("no norm");
    check_mdn_recovery(NormKind::None, 0.1);
  }
}

}  // namespace
}  // namespace voxgrasp
