// Reductions: sum, mean (all or along an axis), log-sum-exp along an axis.
#include "core/ops_reduce.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/op_util.h"

namespace voxgrasp {
namespace {

// x viewed as [outer, A, inner] around `axis`.
struct AxisView {
  Index outer, A, inner;
};
AxisView axis_view(const Shape& s, int axis) { return {s.prod(0, axis), s[axis], s.prod(axis + 1, s.ndim())}; }

Shape reduced_shape(const Shape& s, int axis, bool keepdim) {
  std::vector<Index> d;
  for (int i = 0; i < s.ndim(); ++i) {
    if (i != axis) d.push_back(s[i]);
    else if (keepdim) d.push_back(1);
  }
  return Shape(d);
}

template <typename T>
void sum_all_backward(Tape<T>& tape, Node<T>& n) {
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  if (!gx) return;
  const T g = n.grad[0] * static_cast<T>(n.dattr[0]);  // dattr[0]: 1 (sum) or 1/N (mean)
  gx->vec().array() += g;
}

// dattr[0]: 1 (sum) or 1/N (mean); the sum runs in double.
template <typename T>
void sum_all_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  double s = 0;
  const T* p = x.data();
  for (Index i = 0; i < x.size(); ++i) s += static_cast<double>(p[i]);
  n.value[0] = static_cast<T>(s * n.dattr[0]);
}

template <typename T>
Var<T> reduce_all(const Var<T>& x, bool is_mean) {
  const char* name = is_mean ? "mean" : "sum";
  Tape<T>& tape = detail::tape_of(name, x);
  VG_CHECK(x.size() > 0, name << ": input of shape " << x.shape() << " is empty");
  Var<T> out = tape.record(name, &sum_all_forward<T>, &sum_all_backward<T>, {x});
  Node<T>& n = tape.node(out);
  n.value.resize(Shape{});
  n.dattr[0] = is_mean ? 1.0 / static_cast<double>(x.size()) : 1.0;
  sum_all_forward<T>(tape, n);
  return out;
}

// iattr: axis; dattr[0]: scale (1 or 1/A).
template <typename T>
void sum_axis_backward(Tape<T>& tape, Node<T>& n) {
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  if (!gx) return;
  const AxisView v = axis_view(gx->shape(), static_cast<int>(n.iattr[0]));
  const T scale = static_cast<T>(n.dattr[0]);
  const T* g = n.grad.data();
  T* px = gx->data();
  for (Index o = 0; o < v.outer; ++o)
    for (Index a = 0; a < v.A; ++a)
      for (Index i = 0; i < v.inner; ++i) px[(o * v.A + a) * v.inner + i] += scale * g[o * v.inner + i];
}

template <typename T>
void sum_axis_forward(Tape<T>& tape, Node<T>& n);

template <typename T>
Var<T> reduce_axis(const Var<T>& x, int axis, bool keepdim, bool is_mean) {
  const char* name = is_mean ? "mean" : "sum";
  Tape<T>& tape = detail::tape_of(name, x);
  const int ax = detail::norm_axis(name, axis, x.ndim(), x.shape());
  const AxisView v = axis_view(x.shape(), ax);
  VG_CHECK(v.A > 0, name << ": axis " << axis << " of shape " << x.shape() << " is empty");
  Var<T> out = tape.record(name, &sum_axis_forward<T>, &sum_axis_backward<T>, {x});
  Node<T>& n = tape.node(out);
  n.iattr[0] = ax;
  n.dattr[0] = is_mean ? 1.0 / static_cast<double>(v.A) : 1.0;
  n.value.resize(reduced_shape(x.shape(), ax, keepdim));
  sum_axis_forward<T>(tape, n);
  return out;
}

template <typename T>
void sum_axis_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const AxisView v = axis_view(x.shape(), static_cast<int>(n.iattr[0]));
  const T scale = static_cast<T>(n.dattr[0]);
  const T* px = x.data();
  T* py = n.value.data();
  for (Index o = 0; o < v.outer; ++o)
    for (Index i = 0; i < v.inner; ++i) {
      T s = 0;
      for (Index a = 0; a < v.A; ++a) s += px[(o * v.A + a) * v.inner + i];
      py[o * v.inner + i] = s * scale;
    }
}

template <typename T>
void logsumexp_backward(Tape<T>& tape, Node<T>& n) {
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  if (!gx) return;
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const AxisView v = axis_view(x.shape(), static_cast<int>(n.iattr[0]));
  const T* px = x.data();
  const T* py = n.value.data();
  const T* g = n.grad.data();
  T* pg = gx->data();
  for (Index o = 0; o < v.outer; ++o)
    for (Index a = 0; a < v.A; ++a)
      for (Index i = 0; i < v.inner; ++i) {
        const Index k = (o * v.A + a) * v.inner + i;
        const Index r = o * v.inner + i;
        pg[k] += g[r] * std::exp(px[k] - py[r]);
      }
}

template <typename T>
void logsumexp_forward(Tape<T>& tape, Node<T>& n);
}  // namespace

template <typename T>
Var<T> sum(const Var<T>& x) {
  return reduce_all(x, false);
}
template <typename T>
Var<T> mean(const Var<T>& x) {
  return reduce_all(x, true);
}
template <typename T>
Var<T> sum(const Var<T>& x, int axis, bool keepdim) {
  return reduce_axis(x, axis, keepdim, false);
}
template <typename T>
Var<T> mean(const Var<T>& x, int axis, bool keepdim) {
  return reduce_axis(x, axis, keepdim, true);
}

template <typename T>
Var<T> logsumexp(const Var<T>& x, int axis, bool keepdim) {
  Tape<T>& tape = detail::tape_of("logsumexp", x);
  const int ax = detail::norm_axis("logsumexp", axis, x.ndim(), x.shape());
  const AxisView v = axis_view(x.shape(), ax);
  VG_CHECK(v.A > 0, "logsumexp: axis " << axis << " of shape " << x.shape() << " is empty");
  Var<T> out = tape.record("logsumexp", &logsumexp_forward<T>, &logsumexp_backward<T>, {x});
  Node<T>& n = tape.node(out);
  n.iattr[0] = ax;
  n.value.resize(reduced_shape(x.shape(), ax, keepdim));
  logsumexp_forward<T>(tape, n);
  return out;
}

namespace {
template <typename T>
void logsumexp_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const AxisView v = axis_view(x.shape(), static_cast<int>(n.iattr[0]));
  const T* px = x.data();
  T* py = n.value.data();
  for (Index o = 0; o < v.outer; ++o)
    for (Index i = 0; i < v.inner; ++i) {
      T m = -std::numeric_limits<T>::infinity();
      for (Index a = 0; a < v.A; ++a) m = std::max(m, px[(o * v.A + a) * v.inner + i]);
      T s = 0;
      if (std::isfinite(m)) {
        for (Index a = 0; a < v.A; ++a) s += std::exp(px[(o * v.A + a) * v.inner + i] - m);
        py[o * v.inner + i] = m + std::log(s);
      } else {
        py[o * v.inner + i] = m;
      }
    }
}
}  // namespace

#define VG_INSTANTIATE(T)                            \
  template Var<T> sum<T>(const Var<T>&);             \
  template Var<T> mean<T>(const Var<T>&);            \
  template Var<T> sum<T>(const Var<T>&, int, bool);  \
  template Var<T> mean<T>(const Var<T>&, int, bool); \
  template Var<T> logsumexp<T>(const Var<T>&, int, bool);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp
