// Losses and log-densities: sigmoid cross-entropy, squared error, diagonal and full-covariance
// Gaussian log-densities.

// GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 intrinsics (hundreds per
// file); silence them for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "core/ops_loss.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "core/op_util.h"

namespace voxgrasp {
namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112;

// Output shape and scale of a reduction over n elements; iattr[0] = reduced, dattr[1] = scale.
template <typename T>
void setup_reduction(Node<T>& n, const Shape& s, Reduction r) {
  n.iattr[0] = r == Reduction::None ? 0 : 1;
  n.dattr[1] = r == Reduction::Mean ? 1.0 / static_cast<double>(std::max<Index>(s.numel(), 1)) : 1.0;
  n.value.resize(r == Reduction::None ? s : Shape{});
}

// Incoming gradient for element i.
template <typename T>
inline T upstream(const Node<T>& n, Index i) {
  return n.iattr[0] ? n.grad[0] * static_cast<T>(n.dattr[1]) : n.grad[i];
}

template <typename T>
using ArrMap = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
template <typename T>
using CArrMap = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;
constexpr Index kChunk = 1 << 14;

// Elementwise sigmoid cross-entropy of a block on Eigen arrays (vectorised exp / log1p):
// (1 − z)·x + (1 + (w − 1)·z)·(max(−x, 0) + log1p(exp(−|x|))).
template <typename T>
auto sce_block(const CArrMap<T>& X, const CArrMap<T>& Z, T w) {
  return (T(1) - Z) * X + (T(1) + (w - T(1)) * Z) * ((-X).max(T(0)) + (-X.abs()).exp().log1p());
}

template <typename T>
void sce_backward(Tape<T>& tape, Node<T>& n) {
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  Tensor<T>* gz = detail::grad_if_needed(tape, n, 1);
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& z = tape.node(n.in[1]).val();
  const T w = static_cast<T>(n.dattr[0]);
  const Index N = x.size();
  const bool reduced = n.iattr[0] != 0;
  const T gs = reduced ? n.grad[0] * static_cast<T>(n.dattr[1]) : T(0);
  const Index chunks = (N + kChunk - 1) / kChunk;
  detail::parallel_for(chunks, N > detail::kParallelGrain, [&](Index c) {
    const Index b = c * kChunk, len = std::min(kChunk, N - b);
    CArrMap<T> X(x.data() + b, len), Z(z.data() + b, len);
    // G: the upstream gradient of each element (an expression, no buffer).
    auto apply = [&](const auto& G) {
      const auto e = (-X.abs()).exp();  // in (0, 1]
      if (gx) {
        // sigmoid(−x) = exp(min(−x, 0)) / (1 + exp(−|x|)), stable for either sign, no select
        const auto sig_neg = (-X).min(T(0)).exp() / (T(1) + e);
        ArrMap<T>(gx->data() + b, len) += G * ((T(1) - Z) - (T(1) + (w - T(1)) * Z) * sig_neg);
      }
      if (gz) {
        const auto sp_neg = (-X).max(T(0)) + e.log1p();  // log(1 + exp(−x))
        ArrMap<T>(gz->data() + b, len) += G * (-X + (w - T(1)) * sp_neg);
      }
    };
    if (reduced) {
      apply(Eigen::Array<T, Eigen::Dynamic, 1>::Constant(len, gs));
    } else {
      apply(CArrMap<T>(n.grad.data() + b, len));
    }
  });
}

template <typename T>
void sqerr_backward(Tape<T>& tape, Node<T>& n) {
  Tensor<T>* ga = detail::grad_if_needed(tape, n, 0);
  Tensor<T>* gb = detail::grad_if_needed(tape, n, 1);
  const Tensor<T>& a = tape.node(n.in[0]).val();
  const Tensor<T>& b = tape.node(n.in[1]).val();
  const Index N = a.size();
  detail::parallel_for(N, N > detail::kParallelGrain, [&](Index i) {
    const T d = T(2) * upstream(n, i) * (a[i] - b[i]);
    if (ga) (*ga)[i] += d;
    if (gb) (*gb)[i] -= d;
  });
}

// Rows of [N, D] or [D] inputs: row r of input k starts at (rows_k > 1 ? r·D : 0).
struct RowLayout {
  Index N = 0, D = 0;
};

template <typename T>
RowLayout row_layout(const char* op, std::initializer_list<const Var<T>*> vs,
                     std::initializer_list<const char*> names) {
  RowLayout L;
  L.N = 1;
  bool have_rows = false;
  auto name = names.begin();
  for (const Var<T>* v : vs) {
    const Shape& s = v->shape();
    VG_CHECK(s.ndim() == 1 || s.ndim() == 2, op << ": " << *name << " has shape " << s << ", expected [N, D] or [D]");
    const Index d = s[-1];
    if (L.D == 0) L.D = d;
    VG_CHECK(d == L.D, op << ": " << *name << " has shape " << s << ", expected last dim " << L.D);
    if (s.ndim() == 2 && s[0] != 1) {
      if (have_rows)
        VG_CHECK(s[0] == L.N, op << ": " << *name << " has shape " << s << ", expected " << L.N << " rows");
      L.N = s[0];
      have_rows = true;
    }
    ++name;
  }
  return L;
}

inline Index row_stride(const Shape& s, Index D) { return (s.ndim() == 2 && s[0] != 1) ? D : 0; }

// Inputs x, mu, log_scale. Output [N].
template <typename T>
void gdiag_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& mu = tape.node(n.in[1]).val();
  const Tensor<T>& ls = tape.node(n.in[2]).val();
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  Tensor<T>* gm = detail::grad_if_needed(tape, n, 1);
  Tensor<T>* gl = detail::grad_if_needed(tape, n, 2);
  const Index N = n.value.size(), D = n.iattr[0];
  const Index sx = row_stride(x.shape(), D), sm = row_stride(mu.shape(), D), sl = row_stride(ls.shape(), D);
  for (Index r = 0; r < N; ++r) {
    const T g = n.grad[r];
    for (Index d = 0; d < D; ++d) {
      const T iv = std::exp(-ls[r * sl + d]);
      const T z = (x[r * sx + d] - mu[r * sm + d]) * iv;
      if (gx) (*gx)[r * sx + d] -= g * z * iv;
      if (gm) (*gm)[r * sm + d] += g * z * iv;
      if (gl) (*gl)[r * sl + d] += g * (z * z - T(1));
    }
  }
}

// Inputs x, mu, L. saved[0]: Z [N, D] with L·z_r = x_r − mu_r. Output [N].
template <typename T>
void gfull_backward(Tape<T>& tape, Node<T>& n) {
  using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& mu = tape.node(n.in[1]).val();
  const Tensor<T>& Lt = tape.node(n.in[2]).val();
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  Tensor<T>* gm = detail::grad_if_needed(tape, n, 1);
  Tensor<T>* gL = detail::grad_if_needed(tape, n, 2);
  const Index N = n.value.size(), D = n.iattr[0];
  const Index sx = row_stride(x.shape(), D), sm = row_stride(mu.shape(), D);
  const Mat L = Lt.matrix(D, D);
  const Mat Zt = n.saved[0].matrix(N, D).transpose();                              // [D, N]
  const Mat Wt = L.template triangularView<Eigen::Lower>().transpose().solve(Zt);  // L⁻ᵀ z
  for (Index r = 0; r < N; ++r) {
    const T g = n.grad[r];
    for (Index d = 0; d < D; ++d) {
      if (gx) (*gx)[r * sx + d] -= g * Wt(d, r);
      if (gm) (*gm)[r * sm + d] += g * Wt(d, r);
    }
  }
  if (gL) {
    Eigen::Matrix<T, Eigen::Dynamic, 1> gv(N);
    for (Index r = 0; r < N; ++r) gv[r] = n.grad[r];
    const Mat G = Wt * gv.asDiagonal() * Zt.transpose();  // Σ_r g_r w_r z_rᵀ
    const T gs = gv.sum();
    for (Index i = 0; i < D; ++i)
      for (Index j = 0; j <= i; ++j) (*gL)[i * D + j] += G(i, j) - (i == j ? gs / L(i, i) : T(0));
  }
}

template <typename T>
void sce_forward(Tape<T>& tape, Node<T>& n);
template <typename T>
void sqerr_forward(Tape<T>& tape, Node<T>& n);
template <typename T>
void gdiag_forward(Tape<T>& tape, Node<T>& n);
template <typename T>
void gfull_forward(Tape<T>& tape, Node<T>& n);
}  // namespace

template <typename T>
Var<T> sigmoid_cross_entropy(const Var<T>& logits, const Var<T>& targets, Reduction reduction, double pos_weight) {
  Tape<T>& tape = detail::same_tape("sigmoid_cross_entropy", logits, targets);
  VG_CHECK(logits.shape() == targets.shape(),
           "sigmoid_cross_entropy: logits have shape " << logits.shape() << ", targets have " << targets.shape());
  VG_CHECK(pos_weight > 0, "sigmoid_cross_entropy: pos_weight " << pos_weight << " must be positive");
  Var<T> out = tape.record("sigmoid_cross_entropy", &sce_forward<T>, &sce_backward<T>, {logits, targets});
  Node<T>& n = tape.node(out);
  n.dattr[0] = pos_weight;
  setup_reduction(n, logits.shape(), reduction);
  sce_forward<T>(tape, n);
  return out;
}

namespace {
template <typename T>
void sce_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& z = tape.node(n.in[1]).val();
  const T w = static_cast<T>(n.dattr[0]);
  const Index N = x.size();
  const Index chunks = (N + kChunk - 1) / kChunk;
  const bool none = n.iattr[0] == 0;
  // Chunk c's losses into the output (none), or their sum (returned, accumulated in double).
  auto chunk = [&](Index c) -> double {
    const Index b = c * kChunk, len = std::min(kChunk, N - b);
    CArrMap<T> X(x.data() + b, len), Z(z.data() + b, len);
    if (none) {
      ArrMap<T>(n.value.data() + b, len) = sce_block(X, Z, w);
      return 0.0;
    }
    return static_cast<double>(sce_block(X, Z, w).sum());
  };
  double s = 0;
  if (N > detail::kParallelGrain) {
#pragma omp parallel for schedule(static) reduction(+ : s)
    for (Index c = 0; c < chunks; ++c) s += chunk(c);
  } else {
    for (Index c = 0; c < chunks; ++c) s += chunk(c);  // no OpenMP region: see detail::parallel_for
  }
  if (!none) n.value[0] = static_cast<T>(s * n.dattr[1]);
}
}  // namespace

template <typename T>
Var<T> squared_error(const Var<T>& a, const Var<T>& b, Reduction reduction) {
  Tape<T>& tape = detail::same_tape("squared_error", a, b);
  VG_CHECK(a.shape() == b.shape(), "squared_error: shapes " << a.shape() << " and " << b.shape() << " differ");
  Var<T> out = tape.record("squared_error", &sqerr_forward<T>, &sqerr_backward<T>, {a, b});
  Node<T>& n = tape.node(out);
  setup_reduction(n, a.shape(), reduction);
  sqerr_forward<T>(tape, n);
  return out;
}

namespace {
template <typename T>
void sqerr_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& pa = tape.node(n.in[0]).val();
  const Tensor<T>& pb = tape.node(n.in[1]).val();
  if (n.iattr[0] == 0) {
    for (Index i = 0; i < pa.size(); ++i) n.value[i] = (pa[i] - pb[i]) * (pa[i] - pb[i]);
  } else {
    double s = 0;
    for (Index i = 0; i < pa.size(); ++i) s += (pa[i] - pb[i]) * (pa[i] - pb[i]);
    n.value[0] = static_cast<T>(s * n.dattr[1]);
  }
}
}  // namespace

template <typename T>
Var<T> gaussian_diag_log_density(const Var<T>& x, const Var<T>& mu, const Var<T>& log_scale) {
  const char* op = "gaussian_diag_log_density";
  Tape<T>& tape = detail::same_tape(op, x, mu);
  detail::same_tape(op, x, log_scale);
  const RowLayout L = row_layout<T>(op, {&x, &mu, &log_scale}, {"x", "mu", "log_scale"});
  Var<T> out = tape.record(op, &gdiag_forward<T>, &gdiag_backward<T>, {x, mu, log_scale});
  Node<T>& n = tape.node(out);
  n.iattr[0] = L.D;
  n.value.resize(Shape{L.N});
  gdiag_forward<T>(tape, n);
  return out;
}

namespace {
// iattr[0]: D. Output [N].
template <typename T>
void gdiag_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& px = tape.node(n.in[0]).val();
  const Tensor<T>& pm = tape.node(n.in[1]).val();
  const Tensor<T>& pl = tape.node(n.in[2]).val();
  struct {
    Index N, D;
  } L{n.value.size(), n.iattr[0]};
  const Index sx = row_stride(px.shape(), L.D), sm = row_stride(pm.shape(), L.D), sl = row_stride(pl.shape(), L.D);
  for (Index r = 0; r < L.N; ++r) {
    T s = 0;
    for (Index d = 0; d < L.D; ++d) {
      const T l = pl[r * sl + d];
      const T z = (px[r * sx + d] - pm[r * sm + d]) * std::exp(-l);
      s += T(-0.5) * z * z - l;
    }
    n.value[r] = s - T(0.5 * kLog2Pi) * static_cast<T>(L.D);
  }
}
}  // namespace

template <typename T>
Var<T> gaussian_full_log_density(const Var<T>& x, const Var<T>& mu, const Var<T>& Lv) {
  const char* op = "gaussian_full_log_density";
  Tape<T>& tape = detail::same_tape(op, x, mu);
  detail::same_tape(op, x, Lv);
  const RowLayout R = row_layout<T>(op, {&x, &mu}, {"x", "mu"});
  const Index D = R.D, N = R.N;
  VG_CHECK(Lv.ndim() == 2 && Lv.dim(0) == D && Lv.dim(1) == D,
           op << ": L has shape " << Lv.shape() << ", expected [" << D << "," << D << "] for x " << x.shape());
  const Tensor<T>& Lval = Lv.value();
  for (Index i = 0; i < D; ++i) {
    VG_CHECK(Lval[i * D + i] > T(0), op << ": L[" << i << "," << i << "] = " << Lval[i * D + i]
                                        << ", the Cholesky factor needs a positive diagonal");
  }
  Var<T> out = tape.record(op, &gfull_forward<T>, &gfull_backward<T>, {x, mu, Lv});
  Node<T>& n = tape.node(out);
  n.iattr[0] = D;
  n.value.resize(Shape{N});
  gfull_forward<T>(tape, n);
  return out;
}

namespace {
// iattr[0]: D. Output [N]; saved[0]: Z [N, D] when a gradient is needed.
template <typename T>
void gfull_forward(Tape<T>& tape, Node<T>& n) {
  using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  const Tensor<T>& px = tape.node(n.in[0]).val();
  const Tensor<T>& pm = tape.node(n.in[1]).val();
  const Index D = n.iattr[0], N = n.value.size();
  const Mat L = tape.node(n.in[2]).val().matrix(D, D);
  T logdet = 0;
  for (Index i = 0; i < D; ++i) logdet += std::log(L(i, i));
  const Index sx = row_stride(px.shape(), D), sm = row_stride(pm.shape(), D);
  Mat Rt(D, N);
  for (Index r = 0; r < N; ++r)
    for (Index d = 0; d < D; ++d) Rt(d, r) = px[r * sx + d] - pm[r * sm + d];
  const Mat Zt = L.template triangularView<Eigen::Lower>().solve(Rt);
  for (Index r = 0; r < N; ++r)
    n.value[r] = T(-0.5) * Zt.col(r).squaredNorm() - logdet - T(0.5 * kLog2Pi) * static_cast<T>(D);
  if (n.requires_grad) {
    n.saved[0].resize(Shape{N, D});
    n.saved[0].matrix(N, D) = Zt.transpose();
  }
}
}  // namespace

#define VG_INSTANTIATE(T)                                                                    \
  template Var<T> sigmoid_cross_entropy<T>(const Var<T>&, const Var<T>&, Reduction, double); \
  template Var<T> squared_error<T>(const Var<T>&, const Var<T>&, Reduction);                 \
  template Var<T> gaussian_diag_log_density<T>(const Var<T>&, const Var<T>&, const Var<T>&); \
  template Var<T> gaussian_full_log_density<T>(const Var<T>&, const Var<T>&, const Var<T>&);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp
