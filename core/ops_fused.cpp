// Fused ops: linear + eval-mode batch norm + activation, and the Gaussian mixture log-densities
// (diagonal and full covariance). Forwards write into buffers sized when the node is recorded,
// so a replay allocates nothing.

// GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 intrinsics (hundreds per
// file); silence them for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "core/ops_fused.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "core/op_util.h"

namespace voxgrasp {
namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112;
constexpr Index kMaxComponents = 64;  // mixture components (stack buffers)
// Products below this many multiply-adds never reach Eigen's threaded GEMM: no thread guard.
constexpr double kTinyProductMacs = 32768;

template <typename T>
using MapM = Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
template <typename T>
using CMapM = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
template <typename T>
using ArrMap = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
template <typename T>
using CArrMap = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;

// Keeps Eigen's GEMM on the calling thread for a small product of m×k by k×n (core/op_util.h).
struct ProductThreads {
  std::optional<detail::GemmThreads> guard;
  ProductThreads(Index m, Index n, Index k) {
    if (static_cast<double>(m) * static_cast<double>(n) * static_cast<double>(k) >= kTinyProductMacs)
      guard.emplace(m, n, k);
  }
};

// ---------------------------------------------------------------------------------------------
// Activations on a block (the formulas of core/ops_elementwise.cpp): y = act(u); gu += g·act'(u, y).
template <typename T>
void act_forward(Act act, double alpha, const T* u, T* y, Index n) {
  CArrMap<T> U(u, n);
  ArrMap<T> Y(y, n);
  switch (act) {
    case Act::Identity: Y = U; break;
    case Act::Relu:
      for (Index i = 0; i < n; ++i) y[i] = u[i] > T(0) ? u[i] : T(0);
      break;
    case Act::Elu:  // expm1 only where it is used (same bits as max(u, 0) + alpha·expm1(min(u, 0)))
      for (Index i = 0; i < n; ++i) y[i] = u[i] > T(0) ? u[i] : T(0) + T(alpha) * std::expm1(u[i]);
      break;
    case Act::Sigmoid: Y = U.min(T(0)).exp() / (T(1) + (-U.abs()).exp()); break;
    case Act::Tanh: Y = U.tanh(); break;
    case Act::Softplus: Y = U.max(T(0)) + (-U.abs()).exp().log1p(); break;
  }
}

// du = g · act'(u, y) (overwrites du).
template <typename T>
void act_backward(Act act, double alpha, const T* u, const T* y, const T* g, T* __restrict du, Index n) {
  switch (act) {
    case Act::Identity: std::copy(g, g + n, du); break;
    case Act::Relu:
#pragma omp simd
      for (Index i = 0; i < n; ++i) du[i] = g[i] * (u[i] > T(0) ? T(1) : T(0));
      break;
    case Act::Elu:
#pragma omp simd
      for (Index i = 0; i < n; ++i) {
        const T m = u[i] > T(0) ? T(1) : T(0);
        du[i] = g[i] * (m + (T(1) - m) * (y[i] + T(alpha)));
      }
      break;
    case Act::Sigmoid:
#pragma omp simd
      for (Index i = 0; i < n; ++i) du[i] = g[i] * (y[i] * (T(1) - y[i]));
      break;
    case Act::Tanh:
#pragma omp simd
      for (Index i = 0; i < n; ++i) du[i] = g[i] * (T(1) - y[i] * y[i]);
      break;
    case Act::Softplus: {
      CArrMap<T> U(u, n);
      ArrMap<T>(du, n) = CArrMap<T>(g, n) * U.min(T(0)).exp() / (T(1) + (-U.abs()).exp());
      break;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// linear_bn_act. Inputs: x, w, then b if iattr[0], gamma if iattr[1], beta if iattr[2].
// iattr[3]: batch norm (ext: running mean, running var); iattr[4]: Act. dattr: alpha, eps.
// saved[0]: u = pre-activation [N, out] (when act is not the identity); saved[1]: invstd [out]
// then the running variance it was computed from [out] (recomputed only when that changes);
// saved[2]: z = x·wᵀ + b [N, out] (with batch norm); saved[3]: backward workspace [N, out].
struct LbaInputs {
  int b = -1, gamma = -1, beta = -1;
};
template <typename T>
LbaInputs lba_inputs(const Node<T>& n) {
  LbaInputs in;
  int k = 2;
  if (n.iattr[0]) in.b = k++;
  if (n.iattr[1]) in.gamma = k++;
  if (n.iattr[2]) in.beta = k++;
  return in;
}

// Whether src [n] differs (bitwise) from the copy it was last seen as; if so, updates the copy.
// Lets a forward skip work that depends only on slowly changing inputs with the same bits.
template <typename T>
bool refresh(const T* src, T* copy, Index n) {
  if (std::memcmp(src, copy, sizeof(T) * static_cast<size_t>(n)) == 0) return false;
  std::copy(src, src + n, copy);
  return true;
}

template <typename T>
void lba_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& w = tape.node(n.in[1]).val();
  const LbaInputs ins = lba_inputs(n);
  const bool bn = n.iattr[3] != 0;
  const Act act = static_cast<Act>(n.iattr[4]);
  const Index N = x.dim(0), in = x.dim(1), out = w.dim(0);
  Tensor<T>& u = act == Act::Identity ? n.value : n.saved[0];
  Tensor<T>& z = bn ? n.saved[2] : u;
  MapM<T> Z(z.data(), N, out);
  {
    ProductThreads pt(N, out, in);
    Z.noalias() = CMapM<T>(x.data(), N, in) * CMapM<T>(w.data(), out, in).transpose();
  }
  if (ins.b >= 0)
    Z.rowwise() += Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>(tape.node(n.in[ins.b]).val().data(), out);
  if (bn) {
    const T* mean = n.ext[0]->data();
    const T* var = n.ext[1]->data();
    const T* pg = ins.gamma >= 0 ? tape.node(n.in[ins.gamma]).val().data() : nullptr;
    const T* pb = ins.beta >= 0 ? tape.node(n.in[ins.beta]).val().data() : nullptr;
    const T eps = static_cast<T>(n.dattr[1]);
    T* is = n.saved[1].data();
    if (refresh(var, is + out, out))
      for (Index c = 0; c < out; ++c) is[c] = T(1) / std::sqrt(var[c] + eps);
    const T* pz = z.data();
    T* pu = u.data();
    for (Index r = 0; r < N; ++r)
      for (Index c = 0; c < out; ++c) {
        const Index i = r * out + c;
        pu[i] = (pg ? pg[c] : T(1)) * (pz[i] - mean[c]) * is[c] + (pb ? pb[c] : T(0));
      }
  }
  if (act != Act::Identity) act_forward(act, n.dattr[0], u.data(), n.value.data(), N * out);
}

template <typename T>
void lba_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& w = tape.node(n.in[1]).val();
  const LbaInputs ins = lba_inputs(n);
  const bool bn = n.iattr[3] != 0;
  const Act act = static_cast<Act>(n.iattr[4]);
  const Index N = x.dim(0), in = x.dim(1), out = w.dim(0);
  T* d = n.saved[3].data();  // du, then dz
  const T* u = act == Act::Identity ? n.value.data() : n.saved[0].data();
  act_backward(act, n.dattr[0], u, n.value.data(), n.grad.data(), d, N * out);
  if (bn) {
    const T* mean = n.ext[0]->data();
    const T* is = n.saved[1].data();
    const T* pz = n.saved[2].data();
    const T* pg = ins.gamma >= 0 ? tape.node(n.in[ins.gamma]).val().data() : nullptr;
    Tensor<T>* ggamma = ins.gamma >= 0 ? detail::grad_if_needed(tape, n, static_cast<size_t>(ins.gamma)) : nullptr;
    Tensor<T>* gbeta = ins.beta >= 0 ? detail::grad_if_needed(tape, n, static_cast<size_t>(ins.beta)) : nullptr;
    for (Index c = 0; c < out; ++c) {
      if (ggamma || gbeta) {
        T sg = 0, sgx = 0;  // Σ du, Σ du·x̂ over the rows
        for (Index r = 0; r < N; ++r) {
          const Index i = r * out + c;
          sg += d[i];
          sgx += d[i] * (pz[i] - mean[c]) * is[c];
        }
        if (ggamma) (*ggamma)[c] += sgx;
        if (gbeta) (*gbeta)[c] += sg;
      }
      const T a = (pg ? pg[c] : T(1)) * is[c];
      for (Index r = 0; r < N; ++r) d[r * out + c] *= a;
    }
  }
  CMapM<T> D(d, N, out);
  if (ins.b >= 0) {
    if (Tensor<T>* gb = detail::grad_if_needed(tape, n, static_cast<size_t>(ins.b))) gb->matrix() += D.colwise().sum();
  }
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  ProductThreads pt(N, out, in);
  if (gx) MapM<T>(gx->data(), N, in).noalias() += D * CMapM<T>(w.data(), out, in);
  if (Tensor<T>* gw = detail::grad_if_needed(tape, n, 1))
    MapM<T>(gw->data(), out, in).noalias() += D.transpose() * CMapM<T>(x.data(), N, in);
}

// ---------------------------------------------------------------------------------------------
// Diagonal mixture. Inputs x [N,D], logits, means, log_scales. iattr: K, D, row strides of logits,
// means and log_scales (0 = one shared row). saved[0]: responsibilities [N, K], saved[1]: softmax
// of the logits [N, K] (when a gradient is needed); saved[2]: exp(−log_scales) and saved[3] the
// log_scales it came from (recomputed only when they change).
template <typename T>
void gmd_forward(Tape<T>& tape, Node<T>& n) {
  const T* x = tape.node(n.in[0]).val().data();
  const T* lg = tape.node(n.in[1]).val().data();
  const T* mu = tape.node(n.in[2]).val().data();
  const T* ls = tape.node(n.in[3]).val().data();
  const Index K = n.iattr[0], D = n.iattr[1], sl = n.iattr[2], sm = n.iattr[3], ss = n.iattr[4];
  const Index N = n.value.size();
  const T c0 = T(0.5 * kLog2Pi) * static_cast<T>(D);
  T* inv = n.saved[2].data();
  const Index n_ls = n.saved[2].size();
  if (refresh(ls, n.saved[3].data(), n_ls))
    for (Index i = 0; i < n_ls; ++i) inv[i] = std::exp(-ls[i]);
  T lp[kMaxComponents];
  for (Index r = 0; r < N; ++r) {
    const T* xr = x + r * D;
    const T* lr = lg + r * sl;
    T lmax = -std::numeric_limits<T>::infinity();
    for (Index k = 0; k < K; ++k) lmax = std::max(lmax, lr[k]);
    T ls_sum = 0;
    for (Index k = 0; k < K; ++k) ls_sum += std::exp(lr[k] - lmax);
    const T lse_logits = lmax + std::log(ls_sum);
    T m = -std::numeric_limits<T>::infinity();
    for (Index k = 0; k < K; ++k) {
      const T* mk = mu + r * sm + k * D;
      const T* sk = ls + r * ss + k * D;
      const T* ik = inv + r * ss + k * D;
      T s = 0;
      for (Index j = 0; j < D; ++j) {
        const T zz = (xr[j] - mk[j]) * ik[j];
        s += T(-0.5) * zz * zz - sk[j];
      }
      lp[k] = (lr[k] - lse_logits) + s - c0;
      m = std::max(m, lp[k]);
    }
    T s = 0;
    for (Index k = 0; k < K; ++k) s += std::exp(lp[k] - m);
    const T out = std::isfinite(m) ? m + std::log(s) : m;
    n.value[r] = out;
    if (n.requires_grad) {
      for (Index k = 0; k < K; ++k) {
        n.saved[0][r * K + k] = std::exp(lp[k] - out);
        n.saved[1][r * K + k] = std::exp(lr[k] - lse_logits);
      }
    }
  }
}

template <typename T>
void gmd_backward(Tape<T>& tape, Node<T>& n) {
  const T* x = tape.node(n.in[0]).val().data();
  const T* mu = tape.node(n.in[2]).val().data();
  const T* inv = n.saved[2].data();  // exp(−log_scales)
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  Tensor<T>* glg = detail::grad_if_needed(tape, n, 1);
  Tensor<T>* gmu = detail::grad_if_needed(tape, n, 2);
  Tensor<T>* gls = detail::grad_if_needed(tape, n, 3);
  const Index K = n.iattr[0], D = n.iattr[1], sl = n.iattr[2], sm = n.iattr[3], ss = n.iattr[4];
  const Index N = n.value.size();
  for (Index r = 0; r < N; ++r) {
    const T g = n.grad[r];
    const T* xr = x + r * D;
    for (Index k = 0; k < K; ++k) {
      const T rk = n.saved[0][r * K + k];
      if (glg) (*glg)[r * sl + k] += g * (rk - n.saved[1][r * K + k]);
      const T gk = g * rk;
      const Index om = r * sm + k * D, os = r * ss + k * D;
      for (Index j = 0; j < D; ++j) {
        const T iv = inv[os + j];
        const T zz = (xr[j] - mu[om + j]) * iv;
        if (gx) (*gx)[r * D + j] -= gk * zz * iv;
        if (gmu) (*gmu)[om + j] += gk * zz * iv;
        if (gls) (*gls)[os + j] += gk * (zz * zz - T(1));
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Full-covariance mixture on precision factors. Inputs x [N,D], log_weights [K], means [K,D],
// U [K,D,D] (Σ_k⁻¹ = U_kᵀ U_k, lower triangular). iattr: K, D. saved[0]: responsibilities [N, K]
// (with a gradient); saved[1]: workspace [D]; saved[2]: z = U_k (x − mean_k) [N, K, D]; saved[3]:
// log |U_k| = Σ_i log U_kii [K] and the diagonals it came from [K, D] (recomputed only when a
// diagonal changes: a comparison of K·D values, where the factors would be K·D²).
template <typename T>
void gmf_forward(Tape<T>& tape, Node<T>& n) {
  const T* x = tape.node(n.in[0]).val().data();
  const T* lw = tape.node(n.in[1]).val().data();
  const T* mu = tape.node(n.in[2]).val().data();
  const T* U = tape.node(n.in[3]).val().data();
  const Index K = n.iattr[0], D = n.iattr[1], N = n.value.size();
  const T c0 = T(0.5 * kLog2Pi) * static_cast<T>(D);
  T* logdet = n.saved[3].data();
  T* diag = logdet + K;
  for (Index k = 0; k < K; ++k) {
    bool same = true;
    for (Index i = 0; i < D; ++i) same &= U[(k * D + i) * D + i] == diag[k * D + i];
    if (same) continue;
    T s = 0;
    for (Index i = 0; i < D; ++i) {
      diag[k * D + i] = U[(k * D + i) * D + i];
      s += std::log(diag[k * D + i]);
    }
    logdet[k] = s;
  }
  T lp[kMaxComponents];
  for (Index r = 0; r < N; ++r) {
    T m = -std::numeric_limits<T>::infinity();
    T* delta = n.saved[1].data();
    for (Index k = 0; k < K; ++k) {
      const T* Uk = U + k * D * D;
      T* z = n.saved[2].data() + (r * K + k) * D;
      for (Index i = 0; i < D; ++i) delta[i] = x[r * D + i] - mu[k * D + i];
      // z = U_k (x − mean_k) over the lower triangle; q = |z|².
      T q = 0;
      for (Index i = 0; i < D; ++i) {
        const T* row = Uk + i * D;
        T zi = 0;
        for (Index j = 0; j <= i; ++j) zi += row[j] * delta[j];
        z[i] = zi;
        q += zi * zi;
      }
      lp[k] = lw[k] + logdet[k] - T(0.5) * q - c0;
      m = std::max(m, lp[k]);
    }
    T s = 0;
    for (Index k = 0; k < K; ++k) s += std::exp(lp[k] - m);
    const T out = std::isfinite(m) ? m + std::log(s) : m;
    n.value[r] = out;
    if (n.requires_grad)
      for (Index k = 0; k < K; ++k) n.saved[0][r * K + k] = std::exp(lp[k] - out);
  }
}

template <typename T>
void gmf_backward(Tape<T>& tape, Node<T>& n) {
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  Tensor<T>* glw = detail::grad_if_needed(tape, n, 1);
  Tensor<T>* gmu = detail::grad_if_needed(tape, n, 2);
  const T* U = tape.node(n.in[3]).val().data();
  const Index K = n.iattr[0], D = n.iattr[1], N = n.value.size();
  T* v = n.saved[1].data();
  for (Index r = 0; r < N; ++r) {
    const T g = n.grad[r];
    for (Index k = 0; k < K; ++k) {
      const T gk = g * n.saved[0][r * K + k];
      if (glw) (*glw)[k] += gk;
      if (!gx && !gmu) continue;
      const T* Uk = U + k * D * D;
      const T* z = n.saved[2].data() + (r * K + k) * D;
      // v = U_kᵀ z = Σ_k⁻¹ (x − mean_k): v_i = Σ_{j ≥ i} U_kji z_j.
      for (Index i = 0; i < D; ++i) {
        T vi = 0;
        for (Index j = i; j < D; ++j) vi += Uk[j * D + i] * z[j];
        v[i] = vi;
      }
      for (Index i = 0; i < D; ++i) {
        if (gx) (*gx)[r * D + i] -= gk * v[i];
        if (gmu) (*gmu)[k * D + i] += gk * v[i];
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// neg_log_posterior: inputs logit, log_prior (same element count); dattr[0]: the prior's weight w.
// saved[0]: u = −logit; saved[1]: backward workspace. Forward c = softplus(u) − log_prior·w;
// backward d c/d logit = −σ(u), d c/d log_prior = −w (softplus and σ: act_forward, act_backward).
template <typename T>
void nlp_forward(Tape<T>& tape, Node<T>& n) {
  const T* l = tape.node(n.in[0]).val().data();
  const T* lp = tape.node(n.in[1]).val().data();
  const T w = static_cast<T>(n.dattr[0]);
  const Index N = n.value.size();
  T* u = n.saved[0].data();
  for (Index i = 0; i < N; ++i) u[i] = -l[i];
  act_forward(Act::Softplus, 0.0, u, n.value.data(), N);
  for (Index i = 0; i < N; ++i) n.value[i] -= lp[i] * w;
}

template <typename T>
void nlp_backward(Tape<T>& tape, Node<T>& n) {
  const T w = static_cast<T>(n.dattr[0]);
  const Index N = n.value.size();
  if (Tensor<T>* gl = detail::grad_if_needed(tape, n, 0)) {
    T* du = n.saved[1].data();  // g · σ(u)
    act_backward(Act::Softplus, 0.0, n.saved[0].data(), n.value.data(), n.grad.data(), du, N);
    for (Index i = 0; i < N; ++i) (*gl)[i] -= du[i];
  }
  if (Tensor<T>* glp = detail::grad_if_needed(tape, n, 1))
    for (Index i = 0; i < N; ++i) (*glp)[i] -= n.grad[i] * w;
}

}  // namespace

template <typename T>
Var<T> linear_bn_act(const Var<T>& x, const Var<T>& w, const Var<T>& b, const Var<T>& gamma, const Var<T>& beta,
                     const typename NonDeduced<Tensor<T>>::type* running_mean,
                     const typename NonDeduced<Tensor<T>>::type* running_var, const LinearBnActOptions& opt) {
  const char* op = "linear_bn_act";
  Tape<T>& tape = detail::same_tape(op, x, w);
  VG_CHECK(x.ndim() == 2, op << ": input has shape " << x.shape() << ", expected [N, in]");
  VG_CHECK(w.ndim() == 2 && w.dim(1) == x.dim(1),
           op << ": weight has shape " << w.shape() << ", expected [out, " << x.dim(1) << "] for input " << x.shape());
  const Index N = x.dim(0), out = w.dim(0);
  const bool bn = running_mean != nullptr || running_var != nullptr;
  VG_CHECK(!bn || (running_mean && running_var), op << ": batch norm needs both running mean and variance");
  VG_CHECK(bn || (!gamma.valid() && !beta.valid()), op << ": gamma / beta given without running statistics");
  if (bn) {
    VG_CHECK(running_mean->size() == out && running_var->size() == out,
             op << ": running statistics have shapes " << running_mean->shape() << " and " << running_var->shape()
                << ", expected [" << out << "]");
    VG_CHECK(opt.eps > 0, op << ": eps " << opt.eps << " must be positive");
  }
  std::vector<Var<T>> ins{x, w};
  const char* names[] = {"bias", "gamma", "beta"};
  int k = 0;
  for (const Var<T>* p : {&b, &gamma, &beta}) {
    if (p->valid()) {
      detail::same_tape(op, x, *p);
      VG_CHECK(p->ndim() == 1 && p->dim(0) == out,
               op << ": " << names[k] << " has shape " << p->shape() << ", expected [" << out << "]");
      ins.push_back(*p);
    }
    ++k;
  }
  Var<T> y = tape.record(op, &lba_forward<T>, &lba_backward<T>, ins);
  Node<T>& n = tape.node(y);
  n.iattr[0] = b.valid() ? 1 : 0;
  n.iattr[1] = gamma.valid() ? 1 : 0;
  n.iattr[2] = beta.valid() ? 1 : 0;
  n.iattr[3] = bn ? 1 : 0;
  n.iattr[4] = static_cast<Index>(opt.act);
  n.dattr[0] = opt.alpha;
  n.dattr[1] = opt.eps;
  n.ext = {const_cast<Tensor<T>*>(running_mean), const_cast<Tensor<T>*>(running_var)};  // read only
  n.value.resize(Shape{N, out});
  if (opt.act != Act::Identity) n.saved[0].resize(Shape{N, out});
  if (bn) {
    n.saved[1].resize(Shape{2 * out});
    n.saved[1].fill(std::numeric_limits<T>::quiet_NaN());
    n.saved[2].resize(Shape{N, out});
  }
  if (n.requires_grad) n.saved[3].resize(Shape{N, out});
  lba_forward<T>(tape, n);
  return y;
}

template <typename T>
Var<T> gaussian_mixture_diag_log_density(const Var<T>& x, const Var<T>& logits, const Var<T>& means,
                                         const Var<T>& log_scales) {
  const char* op = "gaussian_mixture_diag_log_density";
  Tape<T>& tape = detail::same_tape(op, x, logits);
  detail::same_tape(op, x, means);
  detail::same_tape(op, x, log_scales);
  VG_CHECK(x.ndim() == 2, op << ": x has shape " << x.shape() << ", expected [N, D]");
  const Index N = x.dim(0), D = x.dim(1);
  VG_CHECK(logits.ndim() == 2 && (logits.dim(0) == N || logits.dim(0) == 1) && logits.dim(1) >= 1,
           op << ": logits have shape " << logits.shape() << ", expected [" << N << ", K] or [1, K]");
  const Index K = logits.dim(1);
  VG_CHECK(K <= kMaxComponents, op << ": " << K << " components, at most " << kMaxComponents);
  for (const Var<T>* p : {&means, &log_scales}) {
    VG_CHECK(p->ndim() == 2 && (p->dim(0) == N || p->dim(0) == 1) && p->dim(1) == K * D,
             op << ": " << (p == &means ? "means" : "log_scales") << " have shape " << p->shape() << ", expected [" << N
                << ", " << K * D << "] or [1, " << K * D << "] for x " << x.shape() << " and " << K << " components");
  }
  Var<T> y = tape.record(op, &gmd_forward<T>, &gmd_backward<T>, {x, logits, means, log_scales});
  Node<T>& n = tape.node(y);
  n.iattr[0] = K;
  n.iattr[1] = D;
  n.iattr[2] = logits.dim(0) == 1 ? 0 : K;
  n.iattr[3] = means.dim(0) == 1 ? 0 : K * D;
  n.iattr[4] = log_scales.dim(0) == 1 ? 0 : K * D;
  n.value.resize(Shape{N});
  if (n.requires_grad) {
    n.saved[0].resize(Shape{N, K});
    n.saved[1].resize(Shape{N, K});
  }
  n.saved[2].resize(log_scales.shape());
  n.saved[3].resize(log_scales.shape());
  n.saved[3].fill(std::numeric_limits<T>::quiet_NaN());
  gmd_forward<T>(tape, n);
  return y;
}

template <typename T>
Var<T> gaussian_mixture_full_log_density(const Var<T>& x, const Var<T>& log_weights, const Var<T>& means,
                                         const Var<T>& U) {
  const char* op = "gaussian_mixture_full_log_density";
  Tape<T>& tape = detail::same_tape(op, x, log_weights);
  detail::same_tape(op, x, means);
  detail::same_tape(op, x, U);
  VG_CHECK(x.ndim() == 2, op << ": x has shape " << x.shape() << ", expected [N, D]");
  const Index N = x.dim(0), D = x.dim(1);
  VG_CHECK(log_weights.ndim() == 1 && log_weights.dim(0) >= 1,
           op << ": log_weights have shape " << log_weights.shape() << ", expected [K]");
  const Index K = log_weights.dim(0);
  VG_CHECK(K <= kMaxComponents, op << ": " << K << " components, at most " << kMaxComponents);
  VG_CHECK(means.ndim() == 2 && means.dim(0) == K && means.dim(1) == D,
           op << ": means have shape " << means.shape() << ", expected [" << K << ", " << D << "]");
  VG_CHECK(U.ndim() == 3 && U.dim(0) == K && U.dim(1) == D && U.dim(2) == D,
           op << ": U has shape " << U.shape() << ", expected [" << K << ", " << D << ", " << D << "]");
  VG_CHECK(!U.requires_grad(), op << ": U needs a gradient, which this op does not give (pass it as a constant)");
  const Tensor<T>& Uv = U.value();
  for (Index k = 0; k < K; ++k)
    for (Index i = 0; i < D; ++i)
      VG_CHECK(Uv[(k * D + i) * D + i] > T(0), op << ": U[" << k << "," << i << "," << i
                                                  << "] = " << Uv[(k * D + i) * D + i]
                                                  << ", the precision factor needs a positive diagonal");
  Var<T> y = tape.record(op, &gmf_forward<T>, &gmf_backward<T>, {x, log_weights, means, U});
  Node<T>& n = tape.node(y);
  n.iattr[0] = K;
  n.iattr[1] = D;
  n.value.resize(Shape{N});
  n.saved[1].resize(Shape{D});
  n.saved[2].resize(Shape{N, K, D});
  n.saved[3].resize(Shape{K + K * D});
  n.saved[3].fill(std::numeric_limits<T>::quiet_NaN());  // no diagonal seen yet: NaN equals nothing
  if (n.requires_grad) n.saved[0].resize(Shape{N, K});
  gmf_forward<T>(tape, n);
  return y;
}

template <typename T>
Var<T> neg_log_posterior(const Var<T>& logit, const Var<T>& log_prior, double prior_weight) {
  const char* op = "neg_log_posterior";
  Tape<T>& tape = detail::same_tape(op, logit, log_prior);
  VG_CHECK(logit.size() == log_prior.size(), op << ": logit " << logit.shape() << " and log_prior " << log_prior.shape()
                                                << " hold different numbers of values");
  VG_CHECK(std::isfinite(prior_weight), op << ": prior weight " << prior_weight << " is not finite");
  Var<T> y = tape.record(op, &nlp_forward<T>, &nlp_backward<T>, {logit, log_prior});
  Node<T>& n = tape.node(y);
  n.dattr[0] = prior_weight;
  n.value.resize(logit.shape());
  n.saved[0].resize(Shape{logit.size()});
  if (n.requires_grad) n.saved[1].resize(Shape{logit.size()});
  nlp_forward<T>(tape, n);
  return y;
}

#define VG_INSTANTIATE(T)                                                                                           \
  template Var<T> linear_bn_act<T>(const Var<T>&, const Var<T>&, const Var<T>&, const Var<T>&, const Var<T>&,       \
                                   const Tensor<T>*, const Tensor<T>*, const LinearBnActOptions&);                  \
  template Var<T> gaussian_mixture_diag_log_density<T>(const Var<T>&, const Var<T>&, const Var<T>&, const Var<T>&); \
  template Var<T> gaussian_mixture_full_log_density<T>(const Var<T>&, const Var<T>&, const Var<T>&, const Var<T>&); \
  template Var<T> neg_log_posterior<T>(const Var<T>&, const Var<T>&, double);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp
