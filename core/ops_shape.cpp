// Shape ops: reshape, flatten, concat, slice. Values are copied (contiguous row-major results).
#include "core/ops_shape.h"

#include <algorithm>

#include "core/op_util.h"

namespace voxgrasp {
namespace {

template <typename T>
void reshape_backward(Tape<T>& tape, Node<T>& n) {
  if (Tensor<T>* gx = detail::grad_if_needed(tape, n, 0)) gx->vec() += n.grad.vec();
}

// Each input k viewed as [outer, A_k, inner]; the output as [outer, ΣA_k, inner]. iattr[0] = axis.
template <typename T>
void concat_backward(Tape<T>& tape, Node<T>& n) {
  const int ax = static_cast<int>(n.iattr[0]);
  const Shape& os = n.value.shape();
  const Index outer = os.prod(0, ax), inner = os.prod(ax + 1, os.ndim()), total = os[ax];
  Index offset = 0;
  for (size_t k = 0; k < n.in.size(); ++k) {
    const Index A = tape.node(n.in[k]).val().shape()[ax];
    if (Tensor<T>* gx = detail::grad_if_needed(tape, n, k)) {
      T* px = gx->data();
      const T* g = n.grad.data();
      for (Index o = 0; o < outer; ++o)
        for (Index j = 0; j < A * inner; ++j) px[o * A * inner + j] += g[(o * total + offset) * inner + j];
    }
    offset += A;
  }
}

// iattr: axis, start.
template <typename T>
void slice_backward(Tape<T>& tape, Node<T>& n) {
  Tensor<T>* gx = detail::grad_if_needed(tape, n, 0);
  if (!gx) return;
  const int ax = static_cast<int>(n.iattr[0]);
  const Index start = n.iattr[1];
  const Shape& xs = gx->shape();
  const Index outer = xs.prod(0, ax), inner = xs.prod(ax + 1, xs.ndim()), A = xs[ax];
  const Index L = n.value.shape()[ax];
  T* px = gx->data();
  const T* g = n.grad.data();
  for (Index o = 0; o < outer; ++o)
    for (Index j = 0; j < L * inner; ++j) px[(o * A + start) * inner + j] += g[o * L * inner + j];
}

template <typename T>
void reshape_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  std::copy(x.data(), x.data() + x.size(), n.value.data());
}

// iattr[0] = axis.
template <typename T>
void concat_forward(Tape<T>& tape, Node<T>& n) {
  const int ax = static_cast<int>(n.iattr[0]);
  const Shape& os = n.value.shape();
  const Index outer = os.prod(0, ax), inner = os.prod(ax + 1, os.ndim()), total = os[ax];
  Index offset = 0;
  T* py = n.value.data();
  for (int id : n.in) {
    const Tensor<T>& x = tape.node(id).val();
    const Index A = x.shape()[ax];
    const T* px = x.data();
    for (Index o = 0; o < outer; ++o)
      std::copy(px + o * A * inner, px + (o + 1) * A * inner, py + (o * total + offset) * inner);
    offset += A;
  }
}

// iattr: axis, start.
template <typename T>
void slice_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const int ax = static_cast<int>(n.iattr[0]);
  const Index start = n.iattr[1];
  const Shape& xs = x.shape();
  const Index outer = xs.prod(0, ax), inner = xs.prod(ax + 1, xs.ndim()), A = xs[ax];
  const Index length = n.value.shape()[ax];
  const T* px = x.data();
  T* py = n.value.data();
  for (Index o = 0; o < outer; ++o)
    std::copy(px + (o * A + start) * inner, px + (o * A + start + length) * inner, py + o * length * inner);
}

}  // namespace

template <typename T>
Var<T> reshape(const Var<T>& x, const Shape& shape) {
  Tape<T>& tape = detail::tape_of("reshape", x);
  Shape s = shape;
  {
    int infer = -1;
    Index known = 1;
    for (int i = 0; i < s.ndim(); ++i) {
      if (s[i] == -1) {
        VG_CHECK(infer < 0, "reshape: more than one -1 in " << shape);
        infer = i;
      } else {
        known *= s[i];
      }
    }
    if (infer >= 0) {
      VG_CHECK(known > 0 && x.size() % known == 0, "reshape: cannot reshape " << x.shape() << " to " << shape);
      s[infer] = x.size() / known;
    }
    VG_CHECK(s.numel() == x.size(),
             "reshape: cannot reshape " << x.shape() << " (" << x.size() << " elements) to " << shape);
  }
  Var<T> out = tape.record("reshape", &reshape_forward<T>, &reshape_backward<T>, {x});
  Node<T>& n = tape.node(out);
  n.value.resize(s);
  reshape_forward<T>(tape, n);
  return out;
}

template <typename T>
Var<T> flatten(const Var<T>& x) {
  VG_CHECK(x.valid() && x.ndim() >= 1, "flatten: input must have at least 1 dim");
  return reshape(x, Shape{x.dim(0), x.shape().prod(1, x.ndim())});
}

template <typename T>
Var<T> concat(const std::vector<Var<T>>& xs, int axis) {
  VG_CHECK(!xs.empty(), "concat: no inputs");
  Tape<T>& tape = detail::tape_of("concat", xs[0]);
  const Shape& s0 = xs[0].shape();
  const int ax = detail::norm_axis("concat", axis, s0.ndim(), s0);
  Index total = 0;
  for (const Var<T>& v : xs) {
    detail::same_tape("concat", xs[0], v);
    const Shape& s = v.shape();
    bool ok = s.ndim() == s0.ndim();
    for (int i = 0; ok && i < s.ndim(); ++i) ok = (i == ax) || s[i] == s0[i];
    VG_CHECK(ok, "concat: shapes " << s0 << " and " << s << " differ outside axis " << ax);
    total += s[ax];
  }
  Shape os = s0;
  os[ax] = total;
  Var<T> out = tape.record("concat", &concat_forward<T>, &concat_backward<T>, xs);
  Node<T>& n = tape.node(out);
  n.iattr[0] = ax;
  n.value.resize(os);
  concat_forward<T>(tape, n);
  return out;
}

template <typename T>
Var<T> slice(const Var<T>& x, int axis, Index start, Index length) {
  Tape<T>& tape = detail::tape_of("slice", x);
  const Shape& xs = x.shape();
  const int ax = detail::norm_axis("slice", axis, xs.ndim(), xs);
  VG_CHECK(start >= 0 && length >= 0 && start + length <= xs[ax],
           "slice: [" << start << ", " << start + length << ") out of range for axis " << ax << " of shape " << xs);
  Shape os = xs;
  os[ax] = length;
  Var<T> out = tape.record("slice", &slice_forward<T>, &slice_backward<T>, {x});
  Node<T>& n = tape.node(out);
  n.iattr[0] = ax;
  n.iattr[1] = start;
  n.value.resize(os);
  slice_forward<T>(tape, n);
  return out;
}

#define VG_INSTANTIATE(T)                                     \
  template Var<T> reshape<T>(const Var<T>&, const Shape&);    \
  template Var<T> flatten<T>(const Var<T>&);                  \
  template Var<T> concat<T>(const std::vector<Var<T>>&, int); \
  template Var<T> slice<T>(const Var<T>&, int, Index, Index);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp
