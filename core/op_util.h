// Helpers shared by the op implementations (core/ops_*.cpp); not needed by users of the ops.
#pragma once

#include <omp.h>

#include <algorithm>
#include <string>

#include "core/error.h"
#include "core/tape.h"

namespace voxgrasp::detail {

// Element count above which elementwise loops use OpenMP threads.
constexpr Index kParallelGrain = 1 << 15;

// Runs body(begin, end) over [0, n): at or below kParallelGrain once on the calling thread (no
// OpenMP region: entering one, even with a false if clause, cost microseconds per op on small
// graphs), above it in blocks of 16k elements over the threads. For elementwise loops, whose bits do
// not depend on the split.
template <typename F>
void split_range(Index n, F&& body) {
  if (n <= kParallelGrain) {
    body(Index(0), n);
    return;
  }
  constexpr Index kBlock = Index(1) << 14;
  const Index blocks = (n + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static)
  for (Index b = 0; b < blocks; ++b) body(b * kBlock, std::min(n, (b + 1) * kBlock));
}

// for (i = 0; i < n; ++i) body(i): over the threads when `parallel`, else on the calling thread
// without entering an OpenMP region (a region whose if clause is false still costs a few µs, as
// split_range notes). The iterations must be independent, so the bits do not depend on the split.
template <typename F>
void parallel_for(Index n, bool parallel, F&& body) {
  if (!parallel) {
    for (Index i = 0; i < n; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) body(i);
}

// Both values live on the same tape (returns it).
template <typename T>
Tape<T>& same_tape(const char* op, const Var<T>& a, const Var<T>& b) {
  VG_CHECK(a.valid() && b.valid(), op << ": invalid (default-constructed) input");
  VG_CHECK(a.tape_ptr() == b.tape_ptr(), op << ": inputs are on different tapes");
  return a.tape();
}

template <typename T>
Tape<T>& tape_of(const char* op, const Var<T>& a) {
  VG_CHECK(a.valid(), op << ": invalid (default-constructed) input");
  return a.tape();
}

// Normalises a possibly negative axis for ndim dims (throws naming the op).
inline int norm_axis(const char* op, int axis, int ndim, const Shape& s) {
  int a = axis < 0 ? axis + ndim : axis;
  VG_CHECK(a >= 0 && a < ndim, op << ": axis " << axis << " out of range for shape " << s);
  return a;
}

// Accumulates g into the gradient buffer of input k of node n if it needs one.
template <typename T>
Tensor<T>* grad_if_needed(Tape<T>& tape, const Node<T>& n, size_t k) {
  if (k >= n.in.size()) return nullptr;
  int id = n.in[k];
  return tape.needs_grad(id) ? &tape.grad_buffer(id) : nullptr;
}

// Products below this many multiply-adds run on the calling thread only. Eigen's OpenMP GEMM
// otherwise splits any product above ~50k multiply-adds; on a loaded machine waking (and then
// waiting for) a second thread costs far more than a 64×128×100 product itself.
inline constexpr double kSerialGemmMacs = double(1 << 22);

// RAII: limits Eigen's GEMM to the calling thread (Eigen reads omp_get_max_threads(), a per-thread
// setting) for a product of m×k by k×n when it is small.
class GemmThreads {
 public:
  GemmThreads(Index m, Index n, Index k) {
    if (static_cast<double>(m) * static_cast<double>(n) * static_cast<double>(k) < kSerialGemmMacs &&
        omp_get_max_threads() > 1) {
      old_ = omp_get_max_threads();
      omp_set_num_threads(1);
    }
  }
  ~GemmThreads() {
    if (old_ > 0) omp_set_num_threads(old_);
  }
  GemmThreads(const GemmThreads&) = delete;
  GemmThreads& operator=(const GemmThreads&) = delete;

 private:
  int old_ = 0;
};

}  // namespace voxgrasp::detail
