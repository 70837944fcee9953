// Batch norm (per feature / per channel, train and eval) and layer norm.

// GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 intrinsics (hundreds per
// file); silence them for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "core/ops_norm.h"

#include <cmath>
#include <vector>

#include "core/op_util.h"
#include "core/replicas.h"

namespace voxgrasp {
namespace {

// Contiguous blocks as Eigen arrays: their reductions vectorise (plain loops with an in-order
// floating-point sum do not).
template <typename T>
using CArr = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;

// Per-channel sums in double, `n` of them, in a per-thread buffer kept between calls, so that a
// replayed batch norm allocates nothing once warm. One user at a time per thread (batch norm's
// forward or backward; they do not nest).
double* channel_sums(size_t n) {
  thread_local std::vector<double> buffer;
  if (buffer.size() < n) buffer.resize(n);
  return buffer.data();
}

// Inputs: x, then gamma if iattr[1], then beta if iattr[2]. iattr[0]: training.
// saved[0]: mean [C], saved[1]: invstd [C] (batch statistics in training, running in eval).
template <typename T>
void batch_norm_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const bool training = n.iattr[0] != 0, has_g = n.iattr[1] != 0, has_b = n.iattr[2] != 0;
  size_t k = 1;
  const Tensor<T>* gamma = nullptr;
  Tensor<T>* ggamma = nullptr;
  Tensor<T>* gbeta = nullptr;
  if (has_g) {
    gamma = &tape.node(n.in[k]).val();
    ggamma = detail::grad_if_needed(tape, n, k);
    ++k;
  }
  if (has_b) gbeta = detail::grad_if_needed(tape, n, k);
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  const Index outer = x.dim(0), C = x.dim(1), inner = x.shape().prod(2, x.ndim());
  const T* px = x.data();
  const T* g = n.grad.data();
  const T* mean = n.saved[0].data();
  const T* invstd = n.saved[1].data();
  // Per channel: Σ dy [0, C) and Σ dy·(x − mean) [C, 2C), per-block vector sums in double.
  double* sums = channel_sums(static_cast<size_t>(2 * C));
  detail::parallel_for(C, x.size() > detail::kParallelGrain, [&](Index c) {
    const T m = mean[c];
    double dsg = 0, dsgx = 0;
    for (Index o = 0; o < outer; ++o) {
      const Index base = (o * C + c) * inner;
      CArr<T> G(g + base, inner), X(px + base, inner);
      dsg += static_cast<double>(G.sum());
      dsgx += static_cast<double>((G * (X - m)).sum());
    }
    sums[static_cast<size_t>(c)] = dsg;
    sums[static_cast<size_t>(C + c)] = dsgx;
  });
  // gamma's and beta's gradients are this slice's share (the replicas sum parameter gradients
  // afterwards); x's gradient needs the whole batch's sums.
  for (Index c = 0; c < C; ++c) {
    if (ggamma) (*ggamma)[c] += static_cast<T>(sums[static_cast<size_t>(C + c)]) * invstd[c];
    if (gbeta) (*gbeta)[c] += static_cast<T>(sums[static_cast<size_t>(c)]);
  }
  if (!gx) return;
  if (training && tape.replicas()) tape.replicas()->sum(sums, static_cast<size_t>(2 * C));
  const double M = n.dattr[2];  // values per channel in the whole batch
  T* pgx = gx->data();
  detail::parallel_for(C, x.size() > detail::kParallelGrain, [&](Index c) {
    const T m = mean[c], is = invstd[c];
    const T sg = static_cast<T>(sums[static_cast<size_t>(c)]);
    const T sgx = static_cast<T>(sums[static_cast<size_t>(C + c)]) * is;  // Σ dy·x̂
    const T gm = gamma ? (*gamma)[c] : T(1);
    if (training) {
      const T a = gm * is, mg = sg / static_cast<T>(M), mgx = sgx / static_cast<T>(M);
      for (Index o = 0; o < outer; ++o) {
        const Index base = (o * C + c) * inner;
        for (Index i = 0; i < inner; ++i) {
          const T xh = (px[base + i] - m) * is;
          pgx[base + i] += a * (g[base + i] - mg - xh * mgx);
        }
      }
    } else {
      const T a = gm * is;
      for (Index o = 0; o < outer; ++o) {
        const Index base = (o * C + c) * inner;
        for (Index i = 0; i < inner; ++i) pgx[base + i] += a * g[base + i];
      }
    }
  });
}

// Inputs: x, then gamma if iattr[1], then beta if iattr[2]. saved[0]: mean [N], saved[1]: invstd [N].
template <typename T>
void layer_norm_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const bool has_g = n.iattr[1] != 0, has_b = n.iattr[2] != 0;
  size_t k = 1;
  const Tensor<T>* gamma = nullptr;
  Tensor<T>* ggamma = nullptr;
  Tensor<T>* gbeta = nullptr;
  if (has_g) {
    gamma = &tape.node(n.in[k]).val();
    ggamma = detail::grad_if_needed(tape, n, k);
    ++k;
  }
  if (has_b) gbeta = detail::grad_if_needed(tape, n, k);
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  const Index N = x.dim(0), F = x.size() / std::max<Index>(N, 1);
  const T* px = x.data();
  const T* g = n.grad.data();
  for (Index r = 0; r < N; ++r) {
    const T m = n.saved[0][r], is = n.saved[1][r];
    const T* xr = px + r * F;
    const T* gr = g + r * F;
    T sd = 0, sdx = 0;  // Σ dx̂, Σ dx̂·x̂ with dx̂ = dy·gamma
    for (Index j = 0; j < F; ++j) {
      const T xh = (xr[j] - m) * is;
      if (ggamma) (*ggamma)[j] += gr[j] * xh;
      if (gbeta) (*gbeta)[j] += gr[j];
      const T dxh = gr[j] * (gamma ? (*gamma)[j] : T(1));
      sd += dxh;
      sdx += dxh * xh;
    }
    if (!gx) continue;
    T* gxr = gx->data() + r * F;
    const T md = sd / T(F), mdx = sdx / T(F);
    for (Index j = 0; j < F; ++j) {
      const T xh = (xr[j] - m) * is;
      const T dxh = gr[j] * (gamma ? (*gamma)[j] : T(1));
      gxr[j] += is * (dxh - md - xh * mdx);
    }
  }
}

template <typename T>
void batch_norm_forward(Tape<T>& tape, Node<T>& n);
template <typename T>
void layer_norm_forward(Tape<T>& tape, Node<T>& n);

}  // namespace

template <typename T>
Var<T> batch_norm(const Var<T>& x, const Var<T>& gamma, const Var<T>& beta,
                  typename NonDeduced<Tensor<T>>::type* running_mean, typename NonDeduced<Tensor<T>>::type* running_var,
                  const BatchNormOptions& opt) {
  Tape<T>& tape = detail::tape_of("batch_norm", x);
  VG_CHECK(x.ndim() >= 2, "batch_norm: input has shape " << x.shape() << ", expected [N,F] or [B,C,D,H,W]");
  const Index outer = x.dim(0), C = x.dim(1), inner = x.shape().prod(2, x.ndim());
  const Index M = outer * inner;
  std::vector<Var<T>> ins{x};
  for (const Var<T>* p : {&gamma, &beta}) {
    if (!p->valid()) continue;
    detail::same_tape("batch_norm", x, *p);
    VG_CHECK(p->ndim() == 1 && p->dim(0) == C, "batch_norm: " << (p == &gamma ? "gamma" : "beta") << " has shape "
                                                              << p->shape() << ", expected [" << C << "] for input "
                                                              << x.shape());
    ins.push_back(*p);
  }
  for (Tensor<T>* r : {running_mean, running_var}) {
    if (r)
      VG_CHECK(r->size() == C,
               "batch_norm: running statistics have shape " << r->shape() << ", expected [" << C << "]");
  }
  if (opt.training) {
    VG_CHECK(M > 1 || tape.replicas(),
             "batch_norm: training needs more than one value per channel, input " << x.shape());
  } else {
    VG_CHECK(running_mean && running_var, "batch_norm: eval mode needs running mean and variance");
  }
  VG_CHECK(opt.eps > 0 && opt.momentum >= 0 && opt.momentum <= 1,
           "batch_norm: eps " << opt.eps << " / momentum " << opt.momentum << " invalid");
  Var<T> out = tape.record("batch_norm", &batch_norm_forward<T>, &batch_norm_backward<T>, ins);
  Node<T>& n = tape.node(out);
  n.iattr[0] = opt.training ? 1 : 0;
  n.iattr[1] = gamma.valid() ? 1 : 0;
  n.iattr[2] = beta.valid() ? 1 : 0;
  n.dattr[0] = opt.eps;
  n.dattr[1] = opt.momentum;
  n.ext = {running_mean, running_var};
  n.saved[0].resize(Shape{C});
  n.saved[1].resize(Shape{C});
  n.value.resize(x.shape());
  batch_norm_forward<T>(tape, n);
  return out;
}

namespace {
// iattr: training, has gamma, has beta; dattr: eps, momentum, (set here) the values per channel
// in the whole batch; ext: running mean, running var.
template <typename T>
void batch_norm_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const bool training = n.iattr[0] != 0;
  size_t k = 1;
  const T* pg = n.iattr[1] ? tape.node(n.in[k++]).val().data() : nullptr;
  const T* pb = n.iattr[2] ? tape.node(n.in[k]).val().data() : nullptr;
  Tensor<T>* running_mean = n.ext[0];
  Tensor<T>* running_var = n.ext[1];
  const Index outer = x.dim(0), C = x.dim(1), inner = x.shape().prod(2, x.ndim());
  const Index M = outer * inner;
  T* mean = n.saved[0].data();
  T* invstd = n.saved[1].data();
  const T* px = x.data();
  T* py = n.value.data();
  const T eps = static_cast<T>(n.dattr[0]);
  const double momentum = n.dattr[1];
  const Replicas* replicas = training ? tape.replicas() : nullptr;
  if (training) {
    // Σ x per channel [0, C) and the values per channel [C]; then Σ (x − mean)² (two-pass
    // variance). Per-block vector sums in double; summed over the replicas when there are any,
    // so the statistics are the whole batch's.
    // s: [0, C] the first pass, then [C + 1, 2C + 1) the second.
    double* s = channel_sums(static_cast<size_t>(2 * C + 1));
    detail::parallel_for(C, x.size() > detail::kParallelGrain, [&](Index c) {
      double sc = 0;
      for (Index o = 0; o < outer; ++o) sc += static_cast<double>(CArr<T>(px + (o * C + c) * inner, inner).sum());
      s[static_cast<size_t>(c)] = sc;
    });
    s[static_cast<size_t>(C)] = static_cast<double>(M);
    if (replicas) replicas->sum(s, static_cast<size_t>(C + 1));
    const double Mb = s[static_cast<size_t>(C)];
    VG_CHECK(Mb > 1, "batch_norm: training needs more than one value per channel, input " << x.shape());
    n.dattr[2] = Mb;
    double* s2 = s + C + 1;
    detail::parallel_for(C, x.size() > detail::kParallelGrain, [&](Index c) {
      const T m = static_cast<T>(s[static_cast<size_t>(c)] / Mb);
      mean[c] = m;
      double sc = 0;
      for (Index o = 0; o < outer; ++o)
        sc += static_cast<double>((CArr<T>(px + (o * C + c) * inner, inner) - m).square().sum());
      s2[static_cast<size_t>(c)] = sc;
    });
    if (replicas) replicas->sum(s2, static_cast<size_t>(C));
    const T mom = static_cast<T>(momentum);
    for (Index c = 0; c < C; ++c) {
      const double sc = s2[static_cast<size_t>(c)];
      invstd[c] = T(1) / std::sqrt(static_cast<T>(sc / Mb) + eps);
      if (running_mean) (*running_mean)[c] = (T(1) - mom) * (*running_mean)[c] + mom * mean[c];
      if (running_var) (*running_var)[c] = (T(1) - mom) * (*running_var)[c] + mom * static_cast<T>(sc / (Mb - 1));
    }
  } else {
    n.dattr[2] = static_cast<double>(M);
    for (Index c = 0; c < C; ++c) {
      mean[c] = (*running_mean)[c];
      invstd[c] = T(1) / std::sqrt((*running_var)[c] + eps);
    }
  }
  detail::parallel_for(C, x.size() > detail::kParallelGrain, [&](Index c) {
    const T m = mean[c], is = invstd[c];
    const T gm = pg ? pg[c] : T(1), bt = pb ? pb[c] : T(0);
    for (Index o = 0; o < outer; ++o) {
      const Index base = (o * C + c) * inner;
      for (Index i = 0; i < inner; ++i) py[base + i] = gm * (px[base + i] - m) * is + bt;
    }
  });
}
}  // namespace

template <typename T>
Var<T> layer_norm(const Var<T>& x, const Var<T>& gamma, const Var<T>& beta, double eps) {
  Tape<T>& tape = detail::tape_of("layer_norm", x);
  VG_CHECK(x.ndim() >= 2, "layer_norm: input has shape " << x.shape() << ", expected [N, F, ...]");
  const Index N = x.dim(0), F = x.shape().prod(1, x.ndim());
  VG_CHECK(F > 1, "layer_norm: each sample of " << x.shape() << " needs more than one value");
  VG_CHECK(eps > 0, "layer_norm: eps " << eps << " must be positive");
  std::vector<Var<T>> ins{x};
  for (const Var<T>* p : {&gamma, &beta}) {
    if (!p->valid()) continue;
    detail::same_tape("layer_norm", x, *p);
    VG_CHECK(p->size() == F, "layer_norm: " << (p == &gamma ? "gamma" : "beta") << " has shape " << p->shape()
                                            << ", expected " << F << " values for input " << x.shape());
    ins.push_back(*p);
  }
  Var<T> out = tape.record("layer_norm", &layer_norm_forward<T>, &layer_norm_backward<T>, ins);
  Node<T>& n = tape.node(out);
  n.iattr[1] = gamma.valid() ? 1 : 0;
  n.iattr[2] = beta.valid() ? 1 : 0;
  n.dattr[0] = eps;
  n.saved[0].resize(Shape{N});
  n.saved[1].resize(Shape{N});
  n.value.resize(x.shape());
  layer_norm_forward<T>(tape, n);
  return out;
}

namespace {
// iattr: -, has gamma, has beta; dattr[0]: eps.
template <typename T>
void layer_norm_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  size_t k = 1;
  const T* pg = n.iattr[1] ? tape.node(n.in[k++]).val().data() : nullptr;
  const T* pb = n.iattr[2] ? tape.node(n.in[k]).val().data() : nullptr;
  const double eps = n.dattr[0];
  const Index N = x.dim(0), F = x.shape().prod(1, x.ndim());
  const T* px = x.data();
  T* py = n.value.data();
  for (Index r = 0; r < N; ++r) {
    const T* xr = px + r * F;
    double s = 0;
    for (Index j = 0; j < F; ++j) s += xr[j];
    const T m = static_cast<T>(s / static_cast<double>(F));
    double s2 = 0;
    for (Index j = 0; j < F; ++j) s2 += (xr[j] - m) * (xr[j] - m);
    const T is = T(1) / std::sqrt(static_cast<T>(s2 / static_cast<double>(F)) + static_cast<T>(eps));
    n.saved[0][r] = m;
    n.saved[1][r] = is;
    T* yr = py + r * F;
    for (Index j = 0; j < F; ++j) yr[j] = (pg ? pg[j] : T(1)) * (xr[j] - m) * is + (pb ? pb[j] : T(0));
  }
}
}  // namespace

#define VG_INSTANTIATE(T)                                                                            \
  template Var<T> batch_norm<T>(const Var<T>&, const Var<T>&, const Var<T>&, Tensor<T>*, Tensor<T>*, \
                                const BatchNormOptions&);                                            \
  template Var<T> layer_norm<T>(const Var<T>&, const Var<T>&, const Var<T>&, double);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp
