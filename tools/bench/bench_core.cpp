// Benchmarks of core/: the voxel encoder's four 3-D convolutions and the decoder's two transposed
// convolutions at batch 64, forward and backward, in float. GFLOP/s counts 2 flops per
// multiply-add of the work actually done (the first layer's backward computes only the weight
// gradient: its data input needs none).
//
//   OMP_NUM_THREADS=2 build/bin/voxgrasp_bench --benchmark_filter=Conv --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include "core/ops.h"
#include "core/random.h"

namespace {

using voxgrasp::Conv3dOptions;
using voxgrasp::ConvTranspose3dOptions;
using voxgrasp::Index;
using voxgrasp::PadMode;
using voxgrasp::Parameter;
using voxgrasp::Shape;
using voxgrasp::Tape;
using voxgrasp::Tensor;

constexpr Index kBatch = 64;

Tensor<float> random_tensor(const Shape& s, std::uint64_t seed) {
  voxgrasp::Rng rng(seed);
  Tensor<float> t(s);
  for (Index i = 0; i < t.size(); ++i) t[i] = static_cast<float>(rng.uniform(-1.0, 1.0));
  return t;
}

struct ConvLayer {
  Index cin, cout, size;  // input channels, output channels, input edge
  int stride;
  PadMode pad;
  bool data_input;  // the first layer: its input needs no gradient
};

const ConvLayer kEnc1{1, 8, 32, 1, PadMode::Valid, true};
const ConvLayer kEnc2{8, 16, 30, 2, PadMode::Same, false};
const ConvLayer kEnc3{16, 32, 15, 1, PadMode::Valid, false};
const ConvLayer kEnc4{32, 64, 13, 2, PadMode::Same, false};

double conv_macs(const ConvLayer& l) {
  const Conv3dOptions opt{l.stride, l.pad, 0};
  const Index out = voxgrasp::conv_output_dim(l.size, 3, opt).out;
  return static_cast<double>(kBatch) * l.cout * l.cin * 27.0 * static_cast<double>(out * out * out);
}

void BM_Conv3dForward(benchmark::State& state, ConvLayer l) {
  Tape<float> tape;
  voxgrasp::NoGradGuard<float> ng(tape);
  Parameter<float> w("w", random_tensor(Shape{l.cout, l.cin, 3, 3, 3}, 1));
  const Tensor<float> x = random_tensor(Shape{kBatch, l.cin, l.size, l.size, l.size}, 2);
  const Conv3dOptions opt{l.stride, l.pad, 0};
  auto run = [&] {
    tape.clear();
    auto y = voxgrasp::conv3d(tape.constant(x), tape.param(w), opt);
    benchmark::DoNotOptimize(y.value().data());
  };
  for (int i = 0; i < 2; ++i) run();  // warm-up: first touch of outputs and workspaces
  for (auto _ : state) run();
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * conv_macs(l) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Conv3dBackward(benchmark::State& state, ConvLayer l) {
  Tape<float> tape;
  Parameter<float> w("w", random_tensor(Shape{l.cout, l.cin, 3, 3, 3}, 1));
  const Tensor<float> x = random_tensor(Shape{kBatch, l.cin, l.size, l.size, l.size}, 2);
  const Conv3dOptions opt{l.stride, l.pad, 0};
  auto xv = l.data_input ? tape.constant(x) : tape.input(x);
  auto y = voxgrasp::conv3d(xv, tape.param(w), opt);
  const Tensor<float> seed = random_tensor(y.shape(), 3);
  for (int i = 0; i < 2; ++i) tape.backward(y, seed);  // warm-up
  for (auto _ : state) {
    tape.backward(y, seed);
    benchmark::DoNotOptimize(w.grad.data());
  }
  const double passes = l.data_input ? 1.0 : 2.0;  // weight grad (+ input grad)
  state.counters["GFLOP/s"] =
      benchmark::Counter(passes * 2.0 * conv_macs(l) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

struct DeconvLayer {
  Index cin, cout, size, kernel;
};
const DeconvLayer kDec1{64, 32, 7, 3};  // 7³×64 -> 15³×32
const DeconvLayer kDec2{16, 8, 15, 4};  // 15³×16 -> 32³×8

double deconv_macs(const DeconvLayer& l) {
  return static_cast<double>(kBatch) * l.cin * l.cout * static_cast<double>(l.kernel * l.kernel * l.kernel) *
         static_cast<double>(l.size * l.size * l.size);
}

void BM_ConvTranspose3dForward(benchmark::State& state, DeconvLayer l) {
  Tape<float> tape;
  voxgrasp::NoGradGuard<float> ng(tape);
  Parameter<float> w("w", random_tensor(Shape{l.cin, l.cout, l.kernel, l.kernel, l.kernel}, 1));
  const Tensor<float> x = random_tensor(Shape{kBatch, l.cin, l.size, l.size, l.size}, 2);
  auto run = [&] {
    tape.clear();
    auto y = voxgrasp::conv_transpose3d(tape.constant(x), tape.param(w), ConvTranspose3dOptions{2, 0});
    benchmark::DoNotOptimize(y.value().data());
  };
  for (int i = 0; i < 2; ++i) run();  // warm-up
  for (auto _ : state) run();
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * deconv_macs(l) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ConvTranspose3dBackward(benchmark::State& state, DeconvLayer l) {
  Tape<float> tape;
  Parameter<float> w("w", random_tensor(Shape{l.cin, l.cout, l.kernel, l.kernel, l.kernel}, 1));
  const Tensor<float> x = random_tensor(Shape{kBatch, l.cin, l.size, l.size, l.size}, 2);
  auto y = voxgrasp::conv_transpose3d(tape.input(x), tape.param(w), ConvTranspose3dOptions{2, 0});
  const Tensor<float> seed = random_tensor(y.shape(), 3);
  for (int i = 0; i < 2; ++i) tape.backward(y, seed);  // warm-up
  for (auto _ : state) {
    tape.backward(y, seed);
    benchmark::DoNotOptimize(w.grad.data());
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * 2.0 * deconv_macs(l) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Conv3dForward, enc1_1to8_s1, kEnc1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Conv3dForward, enc2_8to16_s2, kEnc2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Conv3dForward, enc3_16to32_s1, kEnc3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Conv3dForward, enc4_32to64_s2, kEnc4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Conv3dBackward, enc1_1to8_s1, kEnc1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Conv3dBackward, enc2_8to16_s2, kEnc2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Conv3dBackward, enc3_16to32_s1, kEnc3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Conv3dBackward, enc4_32to64_s2, kEnc4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ConvTranspose3dForward, dec1_64to32_k3s2, kDec1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ConvTranspose3dForward, dec2_16to8_k4s2, kDec2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ConvTranspose3dBackward, dec1_64to32_k3s2, kDec1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ConvTranspose3dBackward, dec2_16to8_k4s2, kDec2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Per-node cost of the tape: a chain of 1,000 scalar adds y ← y + x ([1] values) with its
// backward, either recorded afresh every iteration (clear, record, backward) or recorded once and
// replayed (set_value, replay, backward). The ns_per_node counter is time / 1,000 nodes.
namespace {
constexpr int kChainNodes = 1000;

voxgrasp::VarF add_chain(voxgrasp::VarF x) {
  voxgrasp::VarF y = x;
  for (int i = 0; i < kChainNodes; ++i) y = y + x;
  return y;
}

void set_ns_per_node(benchmark::State& state) {
  state.counters["ns_per_node"] = benchmark::Counter(
      1e-9 * kChainNodes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
}  // namespace

void BM_TapeChainRecord(benchmark::State& state) {
  voxgrasp::TapeF tape;
  voxgrasp::TensorF x0(voxgrasp::Shape{1}, 0.5f);
  for (auto _ : state) {
    tape.clear();
    voxgrasp::VarF x = tape.input(x0);
    voxgrasp::VarF y = add_chain(x);
    tape.backward(y);
    benchmark::DoNotOptimize(tape.value(y).data());
  }
  set_ns_per_node(state);
}
BENCHMARK(BM_TapeChainRecord)->Unit(benchmark::kMicrosecond);

void BM_TapeChainReplay(benchmark::State& state) {
  voxgrasp::TapeF tape;
  voxgrasp::TensorF x0(voxgrasp::Shape{1}, 0.5f);
  voxgrasp::VarF x = tape.input(x0);
  voxgrasp::VarF y = add_chain(x);
  float v = 0.5f;
  for (auto _ : state) {
    v += 1e-6f;
    tape.set_value(x, &v, 1);
    tape.replay();
    tape.backward(y);
    benchmark::DoNotOptimize(tape.value(y).data());
  }
  set_ns_per_node(state);
}
BENCHMARK(BM_TapeChainReplay)->Unit(benchmark::kMicrosecond);
