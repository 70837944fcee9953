// conv3d and conv_transpose3d: vol2col into a per-thread workspace + one GEMM per slab (a few
// output depth slices of one sample, sized to stay in L2). OpenMP runs over the batch (Eigen's
// GEMM then runs single-threaded inside each thread); the conv3d forward runs over (sample, slab)
// pairs instead, so a batch of one (planning, inference) uses every thread too. Passes whose
// slabs would scatter into overlapping regions (col2vol) stay parallel over samples only.
// Stride-1 convolutions with one output channel use direct kernels instead (core/conv_direct.h)
// for the forward and the input gradient: for them vol2col / col2vol cost more than the GEMM.

// GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 intrinsics (hundreds per
// file); silence them for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "core/ops_conv.h"

#include <omp.h>

#include <algorithm>
#include <vector>

#include "core/conv_direct.h"
#include "core/op_util.h"
#include "core/vol2col.h"

namespace voxgrasp {
namespace {

using detail::ConvGeometry;

template <typename T>
using RowMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using MapM = Eigen::Map<RowMat<T>>;
template <typename T>
using CMapM = Eigen::Map<const RowMat<T>>;

// A per-thread scratch buffer that grows and is never shrunk; 64-byte aligned like tensor
// storage, so the GEMMs reading it give the same bits whichever thread runs the slab.
template <typename T>
T* workspace(int slot, Index n) {
  thread_local std::vector<T, AlignedAllocator<T>> buf[2];
  auto& b = buf[slot];
  if (static_cast<Index>(b.size()) < n) b.resize(static_cast<size_t>(n));
  return b.data();
}

// Parallel over `items` work items when there are at least two and enough work (multiply-adds)
// to pay for waking the threads.
inline bool batch_parallel(Index items, Index macs) {
  return items >= 2 && macs >= (Index(1) << 18) && omp_get_max_threads() > 1 && !omp_in_parallel();
}

template <typename T>
using StridedMapM = Eigen::Map<RowMat<T>, 0, Eigen::OuterStride<>>;
template <typename T>
using CStridedMapM = Eigen::Map<const RowMat<T>, 0, Eigen::OuterStride<>>;

// Output depth slices per slab, so that one slab's column matrix (rows × slab voxels) stays in
// the core's L2 cache between vol2col and the GEMM.
// (2^16 floats = 256 KiB; measured against whole-sample columns on the encoder layers.)
inline Index slab_depth(Index rows, Index hw, Index depth) {
  constexpr Index kTargetFloats = Index(1) << 16;
  return std::min(depth, std::max<Index>(1, kTargetFloats / std::max<Index>(rows * hw, 1)));
}

// Geometry of the convolution whose *input* is the volume (C, D, H, W) and whose output has
// spatial size (Do, Ho, Wo); iattr: [0] stride, [1..3] leading pads.
ConvGeometry geometry(Index C, const Shape& vol, const Shape& w, const Shape& out, const std::array<Index, 16>& ia) {
  ConvGeometry g;
  g.C = C;
  g.D = vol[2];
  g.H = vol[3];
  g.W = vol[4];
  g.kd = w[2];
  g.kh = w[3];
  g.kw = w[4];
  g.stride = ia[0];
  g.pd = ia[1];
  g.ph = ia[2];
  g.pw = ia[3];
  g.Do = out[2];
  g.Ho = out[3];
  g.Wo = out[4];
  return g;
}

template <typename T>
void add_bias_forward(Tensor<T>& y, const Tensor<T>& bias) {
  const Index B = y.dim(0), C = y.dim(1), P = y.shape().prod(2, 5);
  T* py = y.data();
#pragma omp parallel for if (y.size() > detail::kParallelGrain && !omp_in_parallel())
  for (Index bc = 0; bc < B * C; ++bc) {
    const T v = bias[bc % C];
    T* p = py + bc * P;
    for (Index i = 0; i < P; ++i) p[i] += v;
  }
}

template <typename T>
void add_bias_backward(const Tensor<T>& g, Tensor<T>& gb) {
  const Index B = g.dim(0), C = g.dim(1), P = g.shape().prod(2, 5);
  const T* pg = g.data();
#pragma omp parallel for if (g.size() > detail::kParallelGrain && !omp_in_parallel())
  for (Index c = 0; c < C; ++c) {
    T s = 0;
    for (Index b = 0; b < B; ++b) {
      const T* p = pg + (b * C + c) * P;
      for (Index i = 0; i < P; ++i) s += p[i];
    }
    gb[c] += s;
  }
}

// Sums per-thread partial weight gradients into gw.
template <typename T>
struct Partials {
  std::vector<T, AlignedAllocator<T>> data;
  Index n = 0;
  int threads = 1;
  Partials(Index n_, int threads_) : data(static_cast<size_t>(n_ * threads_), T(0)), n(n_), threads(threads_) {}
  T* slot(int t) { return data.data() + t * n; }
  void reduce_into(Tensor<T>& gw) {
    for (int t = 0; t < threads; ++t) {
      const T* p = slot(t);
      T* q = gw.data();
      for (Index i = 0; i < n; ++i) q[i] += p[i];
    }
  }
};

// ---------------------------------------------------------------------------------------------
// conv3d. Inputs: x [B,Cin,D,H,W], w [Cout,Cin,k,k,k], optional bias [Cout].
template <typename T>
void conv3d_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& w = tape.node(n.in[1]).val();
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  Tensor<T>* gw = detail::grad_if_needed(tape, n, 1);
  Tensor<T>* gb = detail::grad_if_needed(tape, n, 2);
  const Index B = x.dim(0), Cin = x.dim(1), Cout = w.dim(0);
  const ConvGeometry g = geometry(Cin, x.shape(), w.shape(), n.value.shape(), n.iattr);
  const Index K = g.rows(), P = g.cols(), V = g.volume();
  if (gb) add_bias_backward(n.grad, *gb);
  if (!gx && !gw) return;
  const bool par = batch_parallel(B, B * Cout * K * P);
  const int threads = par ? omp_get_max_threads() : 1;
  Partials<T> part(gw ? Cout * K : 0, gw ? threads : 0);
  // One output channel: the input gradient by the direct kernel (no col2vol); the
  // weight gradient stays a GEMM over vol2col columns (faster than short direct dot products).
  const bool direct_gx = gx && detail::conv_direct_applies(g, Cout);
  CMapM<T> Wm(w.data(), Cout, K);
#pragma omp parallel num_threads(threads) if (par)
  {
    const int t = par ? omp_get_thread_num() : 0;
    const Index HW = g.Ho * g.Wo, slab = slab_depth(K, HW, g.Do);
    T* col = workspace<T>(0, K * slab * HW);
#pragma omp for schedule(static)
    for (Index b = 0; b < B; ++b) {
      if (direct_gx)
        detail::conv_direct_input_grad(g, Cout, w.data(), n.grad.data() + b * Cout * P, gx->data() + b * V);
      if (!gw && direct_gx) continue;
      for (Index d0 = 0; d0 < g.Do; d0 += slab) {
        const Index d1 = std::min(g.Do, d0 + slab), Pc = (d1 - d0) * HW;
        CStridedMapM<T> G(n.grad.data() + b * Cout * P + d0 * HW, Cout, Pc, Eigen::OuterStride<>(P));
        if (gw) {
          detail::vol2col(g, x.data() + b * V, col, d0, d1);
          MapM<T> GW(part.slot(t), Cout, K);
          GW.noalias() += G * CMapM<T>(col, K, Pc).transpose();
        }
        if (gx && !direct_gx) {
          MapM<T>(col, K, Pc).noalias() = Wm.transpose() * G;
          detail::col2vol(g, col, gx->data() + b * V, d0, d1);
        }
      }
    }
  }
  if (gw) part.reduce_into(*gw);
}

template <typename T>
void conv3d_forward(Tape<T>& tape, Node<T>& n);
template <typename T>
void convt3d_forward(Tape<T>& tape, Node<T>& n);

template <typename T>
Var<T> conv3d_impl(const Var<T>& x, const Var<T>& w, const Var<T>* bias, const Conv3dOptions& opt) {
  Tape<T>& tape = detail::same_tape("conv3d", x, w);
  VG_CHECK(x.ndim() == 5,
           "conv3d: input has shape " << x.shape() << " (" << x.ndim() << " dims), expected 5 [B,C,D,H,W]");
  VG_CHECK(w.ndim() == 5 && w.dim(1) == x.dim(1), "conv3d: weight has shape " << w.shape() << ", expected [Cout, "
                                                                              << x.dim(1) << ", kd, kh, kw] for input "
                                                                              << x.shape());
  VG_CHECK(opt.stride >= 1, "conv3d: stride " << opt.stride << " must be >= 1");
  if (bias) {
    detail::same_tape("conv3d", x, *bias);
    VG_CHECK(bias->ndim() == 1 && bias->dim(0) == w.dim(0),
             "conv3d: bias has shape " << bias->shape() << ", expected [" << w.dim(0) << "]");
  }
  ConvDim dd = conv_output_dim(x.dim(2), w.dim(2), opt);
  ConvDim dh = conv_output_dim(x.dim(3), w.dim(3), opt);
  ConvDim dw = conv_output_dim(x.dim(4), w.dim(4), opt);
  VG_CHECK(dd.out > 0 && dh.out > 0 && dw.out > 0,
           "conv3d: input " << x.shape() << " is smaller than kernel " << w.shape());
  Var<T> out = bias ? tape.record("conv3d", &conv3d_forward<T>, &conv3d_backward<T>, {x, w, *bias})
                    : tape.record("conv3d", &conv3d_forward<T>, &conv3d_backward<T>, {x, w});
  Node<T>& n = tape.node(out);
  n.iattr[0] = opt.stride;
  n.iattr[1] = dd.pad_before;
  n.iattr[2] = dh.pad_before;
  n.iattr[3] = dw.pad_before;
  n.value.resize(Shape{x.dim(0), w.dim(0), dd.out, dh.out, dw.out});
  conv3d_forward<T>(tape, n);
  return out;
}

// iattr: stride, pad before along D, H, W.
template <typename T>
void conv3d_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& xv = tape.node(n.in[0]).val();
  const Tensor<T>& wv = tape.node(n.in[1]).val();
  const Tensor<T>* bias = n.in.size() > 2 ? &tape.node(n.in[2]).val() : nullptr;
  const Index B = xv.dim(0), Cin = xv.dim(1), Cout = wv.dim(0);
  const ConvGeometry g = geometry(Cin, xv.shape(), wv.shape(), n.value.shape(), n.iattr);
  const Index K = g.rows(), P = g.cols(), V = g.volume();
  const T* px = xv.data();
  T* py = n.value.data();
  CMapM<T> Wm(wv.data(), Cout, K);
  if (detail::conv_direct_applies(g, Cout)) {
    // One output channel: direct kernel, parallel over samples.
    const Index items = B * Cout;
    const bool dpar = batch_parallel(items, B * Cout * K * P);
#pragma omp parallel for schedule(static) if (dpar)
    for (Index item = 0; item < items; ++item) {
      const Index b = item / Cout, co = item % Cout;
      detail::conv_direct_forward(g, Cout, wv.data(), px + b * V, py + b * Cout * P, co, co + 1);
    }
    if (bias) add_bias_forward(n.value, *bias);
    return;
  }
  const Index HW = g.Ho * g.Wo, slab = slab_depth(K, HW, g.Do);
  const Index nslab = (g.Do + slab - 1) / slab;
  const bool par = batch_parallel(B * nslab, B * Cout * K * P);
#pragma omp parallel if (par)
  {
    T* col = workspace<T>(0, K * slab * HW);
#pragma omp for schedule(static)
    for (Index item = 0; item < B * nslab; ++item) {
      const Index b = item / nslab, d0 = (item % nslab) * slab;
      const Index d1 = std::min(g.Do, d0 + slab), Pc = (d1 - d0) * HW;
      detail::vol2col(g, px + b * V, col, d0, d1);
      StridedMapM<T>(py + b * Cout * P + d0 * HW, Cout, Pc, Eigen::OuterStride<>(P)).noalias() =
          Wm * CMapM<T>(col, K, Pc);
    }
  }
  if (bias) add_bias_forward(n.value, *bias);
}

// ---------------------------------------------------------------------------------------------
// conv_transpose3d. Inputs: x [B,Cin,Di,Hi,Wi], w [Cin,Cout,k,k,k], optional bias [Cout]. The
// output volume [Cout, Do, Ho, Wo] is the *input* of the adjoint convolution (geometry g).
template <typename T>
void convt3d_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& w = tape.node(n.in[1]).val();
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  Tensor<T>* gw = detail::grad_if_needed(tape, n, 1);
  Tensor<T>* gb = detail::grad_if_needed(tape, n, 2);
  const Index B = x.dim(0), Cin = x.dim(1), Cout = w.dim(1);
  const ConvGeometry g = geometry(Cout, n.value.shape(), w.shape(), x.shape(), n.iattr);
  const Index K = g.rows(), P = g.cols(), V = g.volume();  // K = Cout·k³, P = input voxels
  if (gb) add_bias_backward(n.grad, *gb);
  if (!gx && !gw) return;
  const bool par = batch_parallel(B, B * Cin * K * P);
  const int threads = par ? omp_get_max_threads() : 1;
  Partials<T> part(gw ? Cin * K : 0, gw ? threads : 0);
  CMapM<T> Wm(w.data(), Cin, K);
#pragma omp parallel num_threads(threads) if (par)
  {
    const int t = par ? omp_get_thread_num() : 0;
    const Index HW = g.Ho * g.Wo, slab = slab_depth(K, HW, g.Do);
    T* col = workspace<T>(0, K * slab * HW);
#pragma omp for schedule(static)
    for (Index b = 0; b < B; ++b) {
      for (Index d0 = 0; d0 < g.Do; d0 += slab) {
        const Index d1 = std::min(g.Do, d0 + slab), Pc = (d1 - d0) * HW;
        detail::vol2col(g, n.grad.data() + b * V, col, d0, d1);
        CMapM<T> C(col, K, Pc);
        if (gx)
          StridedMapM<T>(gx->data() + b * Cin * P + d0 * HW, Cin, Pc, Eigen::OuterStride<>(P)).noalias() += Wm * C;
        if (gw) {
          MapM<T> GW(part.slot(t), Cin, K);
          GW.noalias() +=
              CStridedMapM<T>(x.data() + b * Cin * P + d0 * HW, Cin, Pc, Eigen::OuterStride<>(P)) * C.transpose();
        }
      }
    }
  }
  if (gw) part.reduce_into(*gw);
}

template <typename T>
Var<T> convt3d_impl(const Var<T>& x, const Var<T>& w, const Var<T>* bias, const ConvTranspose3dOptions& opt) {
  Tape<T>& tape = detail::same_tape("conv_transpose3d", x, w);
  VG_CHECK(x.ndim() == 5,
           "conv_transpose3d: input has shape " << x.shape() << " (" << x.ndim() << " dims), expected 5 [B,C,D,H,W]");
  VG_CHECK(w.ndim() == 5 && w.dim(0) == x.dim(1), "conv_transpose3d: weight has shape "
                                                      << w.shape() << ", expected [" << x.dim(1)
                                                      << ", Cout, kd, kh, kw] for input " << x.shape());
  VG_CHECK(opt.stride >= 1 && opt.pad >= 0,
           "conv_transpose3d: stride " << opt.stride << " / pad " << opt.pad << " invalid");
  if (bias) {
    detail::same_tape("conv_transpose3d", x, *bias);
    VG_CHECK(bias->ndim() == 1 && bias->dim(0) == w.dim(1),
             "conv_transpose3d: bias has shape " << bias->shape() << ", expected [" << w.dim(1) << "]");
  }
  const Index B = x.dim(0), Cout = w.dim(1);
  Index od[3];
  for (int i = 0; i < 3; ++i) {
    od[i] = (x.dim(2 + i) - 1) * opt.stride + w.dim(2 + i) - 2 * opt.pad;
    VG_CHECK(od[i] > 0, "conv_transpose3d: input " << x.shape() << " with weight " << w.shape() << ", stride "
                                                   << opt.stride << ", pad " << opt.pad << " gives an empty output");
  }
  Var<T> out = bias ? tape.record("conv_transpose3d", &convt3d_forward<T>, &convt3d_backward<T>, {x, w, *bias})
                    : tape.record("conv_transpose3d", &convt3d_forward<T>, &convt3d_backward<T>, {x, w});
  Node<T>& n = tape.node(out);
  n.iattr[0] = opt.stride;
  n.iattr[1] = n.iattr[2] = n.iattr[3] = opt.pad;
  n.value.resize(Shape{B, Cout, od[0], od[1], od[2]});
  convt3d_forward<T>(tape, n);
  return out;
}

// iattr: stride, crop pad (three times).
template <typename T>
void convt3d_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& xv = tape.node(n.in[0]).val();
  const Tensor<T>& wv = tape.node(n.in[1]).val();
  const Tensor<T>* bias = n.in.size() > 2 ? &tape.node(n.in[2]).val() : nullptr;
  const Index B = xv.dim(0), Cin = xv.dim(1), Cout = wv.dim(1);
  n.value.set_zero();
  const ConvGeometry g = geometry(Cout, n.value.shape(), wv.shape(), xv.shape(), n.iattr);
  const Index K = g.rows(), P = g.cols(), V = g.volume();
  CMapM<T> Wm(wv.data(), Cin, K);
  const T* px = xv.data();
  T* py = n.value.data();
  const bool par = batch_parallel(B, B * Cin * K * P);
#pragma omp parallel if (par)
  {
    const Index HW = g.Ho * g.Wo, slab = slab_depth(K, HW, g.Do);
    T* col = workspace<T>(0, K * slab * HW);
#pragma omp for schedule(static)
    for (Index b = 0; b < B; ++b) {
      for (Index d0 = 0; d0 < g.Do; d0 += slab) {
        const Index d1 = std::min(g.Do, d0 + slab), Pc = (d1 - d0) * HW;
        MapM<T>(col, K, Pc).noalias() =
            Wm.transpose() * CStridedMapM<T>(px + b * Cin * P + d0 * HW, Cin, Pc, Eigen::OuterStride<>(P));
        detail::col2vol(g, col, py + b * V, d0, d1);
      }
    }
  }
  if (bias) add_bias_forward(n.value, *bias);
}

}  // namespace

ConvDim conv_output_dim(Index in, Index k, const Conv3dOptions& opt) {
  const Index s = opt.stride;
  VG_CHECK(s >= 1, "conv3d: stride " << s << " must be >= 1");
  ConvDim d;
  switch (opt.padding) {
    case PadMode::Valid:
      d.out = in >= k ? (in - k) / s + 1 : 0;
      d.pad_before = 0;
      break;
    case PadMode::Same: {
      d.out = (in + s - 1) / s;
      const Index total = std::max<Index>((d.out - 1) * s + k - in, 0);
      d.pad_before = total / 2;
      break;
    }
    case PadMode::Explicit:
      VG_CHECK(opt.pad >= 0, "conv3d: explicit pad " << opt.pad << " must be >= 0");
      d.out = in + 2 * opt.pad >= k ? (in + 2 * opt.pad - k) / s + 1 : 0;
      d.pad_before = opt.pad;
      break;
  }
  return d;
}

template <typename T>
Var<T> conv3d(const Var<T>& x, const Var<T>& weight, const Conv3dOptions& opt) {
  return conv3d_impl(x, weight, static_cast<const Var<T>*>(nullptr), opt);
}
template <typename T>
Var<T> conv3d(const Var<T>& x, const Var<T>& weight, const Var<T>& bias, const Conv3dOptions& opt) {
  return conv3d_impl(x, weight, &bias, opt);
}
template <typename T>
Var<T> conv_transpose3d(const Var<T>& x, const Var<T>& weight, const ConvTranspose3dOptions& opt) {
  return convt3d_impl(x, weight, static_cast<const Var<T>*>(nullptr), opt);
}
template <typename T>
Var<T> conv_transpose3d(const Var<T>& x, const Var<T>& weight, const Var<T>& bias, const ConvTranspose3dOptions& opt) {
  return convt3d_impl(x, weight, &bias, opt);
}

#define VG_INSTANTIATE(T)                                                                           \
  template Var<T> conv3d<T>(const Var<T>&, const Var<T>&, const Conv3dOptions&);                    \
  template Var<T> conv3d<T>(const Var<T>&, const Var<T>&, const Var<T>&, const Conv3dOptions&);     \
  template Var<T> conv_transpose3d<T>(const Var<T>&, const Var<T>&, const ConvTranspose3dOptions&); \
  template Var<T> conv_transpose3d<T>(const Var<T>&, const Var<T>&, const Var<T>&, const ConvTranspose3dOptions&);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp
