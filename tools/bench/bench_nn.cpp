// Benchmarks of nn/: a full-size autoencoder training step, an encoder forward pass, a classifier
// training step on cached encoder features, an MDN training step (recorded afresh or replayed),
// and a GMM fit. Each reports samples/s. The timed loops start after warm-up steps (a tape's
// first use allocates and first-touches its buffers).
//
//   OMP_WAIT_POLICY=passive OMP_NUM_THREADS=2 build/bin/voxgrasp_bench
//   --benchmark_filter='Autoencoder|Encoder|Classifier|Mdn|Gmm'
#include <benchmark/benchmark.h>

#include "core/random.h"
#include "nn/gmm.h"
#include "nn/grasp_net.h"
#include "nn/mdn.h"
#include "nn/optim.h"
#include "nn/voxel_autoencoder.h"

namespace voxgrasp {
namespace {

TensorF bench_voxels(Index b, Index g, std::uint64_t seed) {
  Rng rng(seed);
  TensorF t(Shape{b, 1, g, g, g});
  for (Index i = 0; i < t.size(); ++i) t[i] = rng.bernoulli(0.2) ? 1.0f : 0.0f;
  return t;
}

// A batch of cached-encoder inputs: features ~ N(0, 1) [b, latent], sizes in [0.05, 0.3] m [b, 3],
// θ uniform in [−1, 1] [b, 14], drawn in that order from rng.
struct CachedBatch {
  TensorF feat, size, theta;
};
CachedBatch cached_batch(Index b, Index latent, Rng& rng) {
  CachedBatch c{TensorF(Shape{b, latent}), TensorF(Shape{b, 3}), TensorF(Shape{b, 14})};
  for (Index i = 0; i < c.feat.size(); ++i) c.feat[i] = static_cast<float>(rng.normal());
  for (Index i = 0; i < c.size.size(); ++i) c.size[i] = static_cast<float>(rng.uniform(0.05, 0.3));
  for (Index i = 0; i < c.theta.size(); ++i) c.theta[i] = static_cast<float>(rng.uniform(-1, 1));
  return c;
}

// Two warm-up steps, then the timed loop; items per second = rows per second.
template <typename Step>
void time_steps(benchmark::State& state, Index rows, Step&& step) {
  for (int i = 0; i < 2; ++i) step();
  for (auto _ : state) step();
  state.SetItemsProcessed(state.iterations() * rows);
}

// Full-size autoencoder: forward, backward and a momentum-SGD step on a batch.
void BM_AutoencoderTrainStep(benchmark::State& state) {
  const Index b = state.range(0);
  VoxelAutoencoder<float> ae(AutoencoderConfig{});
  SgdOptions so;
  so.lr = 1e-3;
  so.momentum = 0.9;
  Sgd<float> opt(ae.parameters(), so);
  const TensorF partial = bench_voxels(b, 32, 1), full = bench_voxels(b, 32, 2);
  TapeF tape;
  auto run = [&] {
    tape.clear();
    opt.zero_grad();
    auto loss = ae.loss(tape.constant(partial), tape.constant(full));
    tape.backward(loss);
    opt.step();
    benchmark::DoNotOptimize(loss.item());
  };
  run();  // warm-up: the tape's first use allocates and first-touches every buffer (~2x slower)
  for (auto _ : state) run();
  state.SetItemsProcessed(state.iterations() * b);
}
BENCHMARK(BM_AutoencoderTrainStep)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

// Full-size encoder in eval mode without gradients (planning / feature caching).
void BM_EncoderForward(benchmark::State& state) {
  const Index b = state.range(0);
  VoxelEncoder<float> enc(EncoderConfig{});
  enc.eval();
  const TensorF x = bench_voxels(b, 32, 3);
  TapeF tape;
  NoGradGuard<float> ng(tape);
  auto run = [&] {
    tape.clear();
    auto z = enc.forward(tape.constant(x));
    benchmark::DoNotOptimize(z.value().data());
  };
  for (int i = 0; i < 2; ++i) run();  // warm-up: first touch of the tape's buffers
  for (auto _ : state) run();
  state.SetItemsProcessed(state.iterations() * b);
}
BENCHMARK(BM_EncoderForward)->Arg(1)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

// Grasp success net training step (Adam) on precomputed encoder features.
void BM_ClassifierTrainStepCached(benchmark::State& state) {
  const Index b = state.range(0);
  GraspSuccessNet<float> net(GraspNetConfig{});
  net.train();
  Adam<float> opt(net.trainable_parameters(), AdamOptions{});
  Rng rng(4);
  const CachedBatch in = cached_batch(b, 100, rng);
  TensorF labels(Shape{b, 1});
  for (Index i = 0; i < b; ++i) labels[i] = rng.bernoulli(0.5) ? 1.0f : 0.0f;
  TapeF tape;
  time_steps(state, b, [&] {
    tape.clear();
    opt.zero_grad();
    auto loss = net.loss(net.forward_features(tape.constant(in.feat), tape.constant(in.size), tape.constant(in.theta)),
                         tape.constant(labels));
    tape.backward(loss);
    opt.step();
    benchmark::DoNotOptimize(loss.item());
  });
}
BENCHMARK(BM_ClassifierTrainStepCached)->Arg(64)->Unit(benchmark::kMicrosecond)->UseRealTime();

// MDN prior training step (Adam) on cached features, batch B = range(0): range(1) = 0 records the
// graph afresh each step (what MdnTrainer does), 1 records it once and replays it (set_value on
// the three batch leaves; the parameters are read through their references). Compares the two:
// whether replay helps training at this size.
void BM_MdnTrainStep(benchmark::State& state) {
  const Index b = state.range(0);
  const bool replay = state.range(1) == 1;
  Mdn<float> mdn(MdnConfig{});
  mdn.train();
  Adam<float> opt(mdn.trainable_parameters(), AdamOptions{});
  Rng rng(6);
  const CachedBatch in = cached_batch(b, MdnConfig{}.encoder.latent, rng);
  TapeF tape;
  VarF f, s, t, loss;
  auto record = [&] {
    tape.clear();
    f = tape.constant(in.feat);
    s = tape.constant(in.size);
    t = tape.constant(in.theta);
    loss = mdn.nll(mdn.forward_features(f, s), t);
  };
  record();
  time_steps(state, b, [&] {
    opt.zero_grad();
    if (replay) {
      tape.set_value(f, in.feat);
      tape.set_value(s, in.size);
      tape.set_value(t, in.theta);
      tape.replay();
    } else {
      record();
    }
    tape.backward(loss);
    opt.step();
    benchmark::DoNotOptimize(loss.item());
  });
  state.SetLabel(replay ? "replayed" : "recorded afresh");
}
BENCHMARK(BM_MdnTrainStep)
    ->Args({64, 0})
    ->Args({64, 1})
    ->Args({8, 0})
    ->Args({8, 1})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// GMM prior fit: 9000 grasps × 14, 2 components, full covariance, 1 restart.
void BM_GmmFit(benchmark::State& state) {
  const int n = 9000, d = 14;
  Rng rng(5);
  Eigen::MatrixXd x(n, d);
  for (int i = 0; i < n; ++i) {
    const bool over = rng.bernoulli(0.4);
    for (int j = 0; j < d; ++j) x(i, j) = rng.normal(over ? 0.1 : -0.1, over ? 0.05 : 0.08);
    x(i, 2) += over ? 0.15 : 0.0;
  }
  GmmOptions opt;
  opt.restarts = 1;
  for (auto _ : state) {
    Gmm g = Gmm::fit(x, opt);
    benchmark::DoNotOptimize(g.weights().data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_GmmFit)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace voxgrasp
