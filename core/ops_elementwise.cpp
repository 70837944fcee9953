// Elementwise ops: broadcasting binary ops, scalar ops and activations. Backwards read the input
// and output values from the tape, so nothing is saved.

// GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 intrinsics (hundreds per
// file); silence them for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "core/ops_elementwise.h"

#include <algorithm>
#include <cmath>

#include "core/op_util.h"

namespace voxgrasp {
namespace {

using detail::kParallelGrain;

// ---------------------------------------------------------------------------------------------
// Broadcasting: both operands aligned to 5 dims, stride 0 along broadcast dims.
struct Broadcast {
  Shape out;
  Index od[5];
  Index sa[5];
  Index sb[5];
  bool same = false;
};

// The operand's dims aligned to 5 (left-padded with 1s), with the per-channel rule applied.
void aligned_dims(const Shape& s, const Shape& other, Index* d) {
  for (int i = 0; i < 5; ++i) d[i] = 1;
  if (s.ndim() == 1 && other.ndim() >= 2 && s[0] == other[1] && other.ndim() > 2) {
    // per-channel: [C] against [B, C, ...]
    d[5 - other.ndim() + 1] = s[0];
    return;
  }
  for (int i = 0; i < s.ndim(); ++i) d[5 - s.ndim() + i] = s[i];
}

// with_shape = false skips the output shape (strides only: no allocation, for replays).
Broadcast make_broadcast(const char* op, const Shape& a, const Shape& b, bool with_shape = true) {
  Broadcast bc;
  if (a == b) {
    bc.out = a;
    bc.same = true;
    return bc;
  }
  Index da[5], db[5];
  aligned_dims(a, b, da);
  aligned_dims(b, a, db);
  int nd = std::max(a.ndim(), b.ndim());
  std::vector<Index> out;
  for (int i = 0; i < 5; ++i) {
    VG_CHECK(da[i] == db[i] || da[i] == 1 || db[i] == 1, op << ": shapes " << a << " and " << b << " do not broadcast");
    bc.od[i] = std::max(da[i], db[i]);
    if (with_shape && i >= 5 - nd) out.push_back(bc.od[i]);
  }
  if (with_shape) bc.out = Shape(out);
  Index ra = 1, rb = 1;
  for (int i = 4; i >= 0; --i) {
    bc.sa[i] = da[i] == 1 ? 0 : ra;
    bc.sb[i] = db[i] == 1 ? 0 : rb;
    ra *= da[i];
    rb *= db[i];
  }
  return bc;
}

// Calls f(o, ia, ib) for every output element in row-major order.
template <typename F>
void for_each_broadcast(const Broadcast& bc, F&& f) {
  Index o = 0;
  for (Index i0 = 0; i0 < bc.od[0]; ++i0)
    for (Index i1 = 0; i1 < bc.od[1]; ++i1)
      for (Index i2 = 0; i2 < bc.od[2]; ++i2)
        for (Index i3 = 0; i3 < bc.od[3]; ++i3) {
          Index ba = i0 * bc.sa[0] + i1 * bc.sa[1] + i2 * bc.sa[2] + i3 * bc.sa[3];
          Index bb = i0 * bc.sb[0] + i1 * bc.sb[1] + i2 * bc.sb[2] + i3 * bc.sb[3];
          for (Index i4 = 0; i4 < bc.od[4]; ++i4, ++o) f(o, ba + i4 * bc.sa[4], bb + i4 * bc.sb[4]);
        }
}

// One op per block: f, ∂y/∂a, ∂y/∂b.
// clang-format off
struct AddOp {
  static constexpr const char* name = "add";
  template <typename T> static T f(T a, T b) { return a + b; }
  template <typename T> static T da(T, T, T) { return T(1); }
  template <typename T> static T db(T, T, T) { return T(1); }
};
struct SubOp {
  static constexpr const char* name = "sub";
  template <typename T> static T f(T a, T b) { return a - b; }
  template <typename T> static T da(T, T, T) { return T(1); }
  template <typename T> static T db(T, T, T) { return T(-1); }
};
struct MulOp {
  static constexpr const char* name = "mul";
  template <typename T> static T f(T a, T b) { return a * b; }
  template <typename T> static T da(T, T b, T) { return b; }
  template <typename T> static T db(T a, T, T) { return a; }
};
struct DivOp {
  static constexpr const char* name = "div";
  template <typename T> static T f(T a, T b) { return a / b; }
  template <typename T> static T da(T, T b, T) { return T(1) / b; }
  template <typename T> static T db(T, T b, T y) { return -y / b; }
};
// clang-format on

template <typename T, typename Op>
void binary_backward(Tape<T>& tape, Node<T>& n) {
  Tensor<T>* ga = detail::grad_if_needed(tape, n, 0);
  Tensor<T>* gb = detail::grad_if_needed(tape, n, 1);
  const Tensor<T>& a = tape.node(n.in[0]).val();
  const Tensor<T>& b = tape.node(n.in[1]).val();
  const T* g = n.grad.data();
  const T* y = n.value.data();
  if (a.shape() == b.shape()) {
    const Index N = a.size();
    const T* __restrict pa = a.data();
    const T* __restrict pb = b.data();
    // One loop per gradient (restrict, simd): ga and gb may be the same buffer (x·x).
    if (ga) {
      T* __restrict pga = ga->data();
      detail::split_range(N, [&](Index i0, Index i1) {
#pragma omp simd
        for (Index i = i0; i < i1; ++i) pga[i] += g[i] * Op::da(pa[i], pb[i], y[i]);
      });
    }
    if (gb) {
      T* __restrict pgb = gb->data();
      detail::split_range(N, [&](Index i0, Index i1) {
#pragma omp simd
        for (Index i = i0; i < i1; ++i) pgb[i] += g[i] * Op::db(pa[i], pb[i], y[i]);
      });
    }
    return;
  }
  Broadcast bc = make_broadcast(Op::name, a.shape(), b.shape(), false);
  const T* pa = a.data();
  const T* pb = b.data();
  T* pga = ga ? ga->data() : nullptr;
  T* pgb = gb ? gb->data() : nullptr;
  for_each_broadcast(bc, [&](Index o, Index ia, Index ib) {
    if (pga) pga[ia] += g[o] * Op::da(pa[ia], pb[ib], y[o]);
    if (pgb) pgb[ib] += g[o] * Op::db(pa[ia], pb[ib], y[o]);
  });
}

template <typename T, typename Op>
void binary_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& a = tape.node(n.in[0]).val();
  const Tensor<T>& b = tape.node(n.in[1]).val();
  const T* pa = a.data();
  const T* pb = b.data();
  T* py = n.value.data();
  if (a.shape() == b.shape()) {
    detail::split_range(n.value.size(), [&](Index i0, Index i1) {
#pragma omp simd
      for (Index i = i0; i < i1; ++i) py[i] = Op::f(pa[i], pb[i]);
    });
  } else {
    Broadcast bc = make_broadcast(Op::name, a.shape(), b.shape(), false);
    for_each_broadcast(bc, [&](Index o, Index ia, Index ib) { py[o] = Op::f(pa[ia], pb[ib]); });
  }
}

template <typename T, typename Op>
Var<T> binary(const Var<T>& a, const Var<T>& b) {
  Tape<T>& tape = detail::same_tape(Op::name, a, b);
  Broadcast bc = make_broadcast(Op::name, a.shape(), b.shape());
  Var<T> out = tape.record(Op::name, &binary_forward<T, Op>, &binary_backward<T, Op>, {a, b});
  Node<T>& n = tape.node(out);
  n.value.resize(bc.out);
  binary_forward<T, Op>(tape, n);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Unary ops: y = f(x; attr), dy/dx from x, y and attr. Each op has a scalar f and d; ops with a
// transcendental function also give a block forward (and backward) on Eigen arrays, whose
// packet math vectorises exp / expm1 / log1p / tanh (the scalar libm calls do not).
template <typename T>
using ArrMap = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
template <typename T>
using CArrMap = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;

// The plain loops are `omp simd` over restrict pointers: without it GCC keeps ops with a select
// (ELU's and ReLU's derivatives) as scalar code with a data-dependent branch (~15 ns per element
// on random signs instead of memory speed). Each element is independent, so the bits are those of
// the scalar loop.
template <typename Op>
struct Loop {
  template <typename T>
  static void fwd(const T* __restrict x, T* __restrict y, Index n, double a) {
#pragma omp simd
    for (Index i = 0; i < n; ++i) y[i] = Op::f(x[i], a);
  }
  template <typename T>
  static void bwd(const T* __restrict x, const T* __restrict y, const T* __restrict g, T* __restrict gx, Index n,
                  double a) {
#pragma omp simd
    for (Index i = 0; i < n; ++i) gx[i] += g[i] * Op::d(x[i], y[i], a);
  }
};

// One op per block: its scalar f and d, and its block forms where it has them.
// clang-format off
struct AddScalarOp : Loop<AddScalarOp> {
  static constexpr const char* name = "add_scalar";
  template <typename T> static T f(T x, double s) { return x + T(s); }
  template <typename T> static T d(T, T, double) { return T(1); }
};
struct MulScalarOp : Loop<MulScalarOp> {
  static constexpr const char* name = "mul_scalar";
  template <typename T> static T f(T x, double s) { return x * T(s); }
  template <typename T> static T d(T, T, double s) { return T(s); }
};
struct PowScalarOp : Loop<PowScalarOp> {
  static constexpr const char* name = "pow_scalar";
  template <typename T> static T f(T x, double p) { return std::pow(x, T(p)); }
  template <typename T> static T d(T x, T, double p) { return T(p) * std::pow(x, T(p - 1)); }
};
struct NegOp : Loop<NegOp> {
  static constexpr const char* name = "neg";
  template <typename T> static T f(T x, double) { return -x; }
  template <typename T> static T d(T, T, double) { return T(-1); }
};
struct SquareOp : Loop<SquareOp> {
  static constexpr const char* name = "square";
  template <typename T> static T f(T x, double) { return x * x; }
  template <typename T> static T d(T x, T, double) { return T(2) * x; }
};
struct ReluOp : Loop<ReluOp> {
  static constexpr const char* name = "relu";
  template <typename T> static T f(T x, double) { return x > T(0) ? x : T(0); }
  template <typename T> static T d(T x, T, double) { return x > T(0) ? T(1) : T(0); }
};
struct EluOp : Loop<EluOp> {
  static constexpr const char* name = "elu";
  template <typename T> static T f(T x, double a) { return x > T(0) ? x : T(a) * std::expm1(x); }
  // m + (1 − m)·(y + a) with m = [x > 0]: exactly 1 or y + a, written without a select of loads
  // so that the backward loop vectorises (GCC keeps `x > 0 ? 1 : y + a` as a branch).
  template <typename T> static T d(T x, T y, double a) {
    const T m = x > T(0) ? T(1) : T(0);
    return m + (T(1) - m) * (y + T(a));
  }
  template <typename T> static void fwd(const T* x, T* y, Index n, double a) {
    // max(x, 0) + a·expm1(min(x, 0)): no select (Eigen 3.4 does not vectorise it), no overflow.
    CArrMap<T> X(x, n);
    ArrMap<T>(y, n) = X.max(T(0)) + T(a) * X.min(T(0)).expm1();
  }
};
struct SigmoidOp : Loop<SigmoidOp> {
  static constexpr const char* name = "sigmoid";
  template <typename T> static T f(T x, double) {
    if (x >= T(0)) return T(1) / (T(1) + std::exp(-x));
    T e = std::exp(x);
    return e / (T(1) + e);
  }
  template <typename T> static T d(T, T y, double) { return y * (T(1) - y); }
  template <typename T> static void fwd(const T* x, T* y, Index n, double) {
    // exp(min(x, 0)) / (1 + exp(−|x|)): both exponents <= 0, so no overflow for either sign.
    CArrMap<T> X(x, n);
    ArrMap<T>(y, n) = X.min(T(0)).exp() / (T(1) + (-X.abs()).exp());
  }
};
struct TanhOp : Loop<TanhOp> {
  static constexpr const char* name = "tanh";
  template <typename T> static T f(T x, double) { return std::tanh(x); }
  template <typename T> static T d(T, T y, double) { return T(1) - y * y; }
  template <typename T> static void fwd(const T* x, T* y, Index n, double) {
    ArrMap<T>(y, n) = CArrMap<T>(x, n).tanh();
  }
};
struct SoftplusOp : Loop<SoftplusOp> {
  static constexpr const char* name = "softplus";
  template <typename T> static T f(T x, double) {
    return std::max(x, T(0)) + std::log1p(std::exp(-std::abs(x)));
  }
  template <typename T> static T d(T x, T, double) { return SigmoidOp::f(x, 0.0); }
  template <typename T> static void fwd(const T* x, T* y, Index n, double) {
    CArrMap<T> X(x, n);
    ArrMap<T>(y, n) = X.max(T(0)) + (-X.abs()).exp().log1p();
  }
  template <typename T> static void bwd(const T* x, const T*, const T* g, T* gx, Index n, double) {
    CArrMap<T> X(x, n);  // d softplus = sigmoid(x)
    ArrMap<T>(gx, n) += CArrMap<T>(g, n) * X.min(T(0)).exp() / (T(1) + (-X.abs()).exp());
  }
};
struct ExpOp : Loop<ExpOp> {
  static constexpr const char* name = "exp";
  template <typename T> static T f(T x, double) { return std::exp(x); }
  template <typename T> static T d(T, T y, double) { return y; }
  template <typename T> static void fwd(const T* x, T* y, Index n, double) {
    ArrMap<T>(y, n) = CArrMap<T>(x, n).exp();
  }
};
struct LogOp : Loop<LogOp> {
  static constexpr const char* name = "log";
  template <typename T> static T f(T x, double) { return std::log(x); }
  template <typename T> static T d(T x, T, double) { return T(1) / x; }
  template <typename T> static void fwd(const T* x, T* y, Index n, double) {
    ArrMap<T>(y, n) = CArrMap<T>(x, n).log();
  }
};
// clang-format on

// Runs body(begin, count) over [0, N) in chunks, in parallel for large N.
template <typename F>
void for_chunks(Index N, F&& body) {
  detail::split_range(N, [&](Index b, Index e) { body(b, e - b); });
}

template <typename T, typename Op>
void unary_backward(Tape<T>& tape, Node<T>& n) {
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  if (!gx) return;
  const T* x = tape.node(n.in[0]).val().data();
  const T* y = n.value.data();
  const T* g = n.grad.data();
  T* px = gx->data();
  const double attr = n.dattr[0];
  for_chunks(n.value.size(), [&](Index b, Index len) { Op::template bwd<T>(x + b, y + b, g + b, px + b, len, attr); });
}

template <typename T, typename Op>
void unary_forward(Tape<T>& tape, Node<T>& n) {
  const T* px = tape.node(n.in[0]).val().data();
  T* py = n.value.data();
  const double attr = n.dattr[0];
  for_chunks(n.value.size(), [&](Index b, Index len) { Op::template fwd<T>(px + b, py + b, len, attr); });
}

template <typename T, typename Op>
Var<T> unary(const Var<T>& x, double attr) {
  Tape<T>& tape = detail::tape_of(Op::name, x);
  Var<T> out = tape.record(Op::name, &unary_forward<T, Op>, &unary_backward<T, Op>, {x});
  Node<T>& n = tape.node(out);
  n.dattr[0] = attr;
  n.value.resize(x.shape());
  unary_forward<T, Op>(tape, n);
  return out;
}

}  // namespace

// The ops, one line each.
// clang-format off
template <typename T> Var<T> add(const Var<T>& a, const Var<T>& b) { return binary<T, AddOp>(a, b); }
template <typename T> Var<T> sub(const Var<T>& a, const Var<T>& b) { return binary<T, SubOp>(a, b); }
template <typename T> Var<T> mul(const Var<T>& a, const Var<T>& b) { return binary<T, MulOp>(a, b); }
template <typename T> Var<T> div(const Var<T>& a, const Var<T>& b) { return binary<T, DivOp>(a, b); }

template <typename T> Var<T> add_scalar(const Var<T>& x, double s) { return unary<T, AddScalarOp>(x, s); }
template <typename T> Var<T> mul_scalar(const Var<T>& x, double s) { return unary<T, MulScalarOp>(x, s); }
template <typename T> Var<T> pow_scalar(const Var<T>& x, double p) { return unary<T, PowScalarOp>(x, p); }
template <typename T> Var<T> neg(const Var<T>& x) { return unary<T, NegOp>(x, 0.0); }
template <typename T> Var<T> square(const Var<T>& x) { return unary<T, SquareOp>(x, 0.0); }
template <typename T> Var<T> relu(const Var<T>& x) { return unary<T, ReluOp>(x, 0.0); }
template <typename T> Var<T> elu(const Var<T>& x, double alpha) { return unary<T, EluOp>(x, alpha); }
template <typename T> Var<T> sigmoid(const Var<T>& x) { return unary<T, SigmoidOp>(x, 0.0); }
template <typename T> Var<T> tanh(const Var<T>& x) { return unary<T, TanhOp>(x, 0.0); }
template <typename T> Var<T> softplus(const Var<T>& x) { return unary<T, SoftplusOp>(x, 0.0); }
template <typename T> Var<T> exp(const Var<T>& x) { return unary<T, ExpOp>(x, 0.0); }
template <typename T> Var<T> log(const Var<T>& x) { return unary<T, LogOp>(x, 0.0); }
// clang-format on

#define VG_INSTANTIATE(T)                               \
  template Var<T> add<T>(const Var<T>&, const Var<T>&); \
  template Var<T> sub<T>(const Var<T>&, const Var<T>&); \
  template Var<T> mul<T>(const Var<T>&, const Var<T>&); \
  template Var<T> div<T>(const Var<T>&, const Var<T>&); \
  template Var<T> add_scalar<T>(const Var<T>&, double); \
  template Var<T> mul_scalar<T>(const Var<T>&, double); \
  template Var<T> pow_scalar<T>(const Var<T>&, double); \
  template Var<T> neg<T>(const Var<T>&);                \
  template Var<T> square<T>(const Var<T>&);             \
  template Var<T> relu<T>(const Var<T>&);               \
  template Var<T> elu<T>(const Var<T>&, double);        \
  template Var<T> sigmoid<T>(const Var<T>&);            \
  template Var<T> tanh<T>(const Var<T>&);               \
  template Var<T> softplus<T>(const Var<T>&);           \
  template Var<T> exp<T>(const Var<T>&);                \
  template Var<T> log<T>(const Var<T>&);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp
