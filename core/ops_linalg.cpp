// Matrix products on Eigen GEMM.

// GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 intrinsics (hundreds per
// file); silence them for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "core/ops_linalg.h"

#include "core/op_util.h"

namespace voxgrasp {
namespace {

template <typename T>
void matmul_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& a = tape.node(n.in[0]).val();
  const Tensor<T>& b = tape.node(n.in[1]).val();
  auto G = n.grad.matrix();
  if (Tensor<T>* ga = detail::grad_if_needed(tape, n, 0)) ga->matrix().noalias() += G * b.matrix().transpose();
  if (Tensor<T>* gb = detail::grad_if_needed(tape, n, 1)) gb->matrix().noalias() += a.matrix().transpose() * G;
}

// inputs: x [N,in], w [out,in], optional bias [out].
template <typename T>
void linear_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& w = tape.node(n.in[1]).val();
  auto G = n.grad.matrix();
  if (Tensor<T>* gx = detail::grad_if_needed(tape, n, 0)) gx->matrix().noalias() += G * w.matrix();
  if (Tensor<T>* gw = detail::grad_if_needed(tape, n, 1)) gw->matrix().noalias() += G.transpose() * x.matrix();
  if (Tensor<T>* gb = detail::grad_if_needed(tape, n, 2)) gb->matrix() += G.colwise().sum();
}

template <typename T>
Var<T> linear_impl(const Var<T>& x, const Var<T>& w, const Var<T>* b) {
  Tape<T>& tape = detail::same_tape("linear", x, w);
  VG_CHECK(x.ndim() == 2, "linear: input has shape " << x.shape() << ", expected [N, in]");
  VG_CHECK(w.ndim() == 2 && w.dim(1) == x.dim(1),
           "linear: weight has shape " << w.shape() << ", expected [out, " << x.dim(1)
                                       << "] for input " << x.shape());
  if (b) {
    detail::same_tape("linear", x, *b);
    VG_CHECK(b->ndim() == 1 && b->dim(0) == w.dim(0),
             "linear: bias has shape " << b->shape() << ", expected [" << w.dim(0) << "]");
  }
  Var<T> out = b ? tape.record("linear", &linear_backward<T>, {x, w, *b})
                 : tape.record("linear", &linear_backward<T>, {x, w});
  Node<T>& n = tape.node(out);
  n.value.resize(Shape{x.dim(0), w.dim(0)});
  auto Y = n.value.matrix();
  Y.noalias() = x.value().matrix() * w.value().matrix().transpose();
  if (b) Y.rowwise() += Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>(b->value().data(), w.dim(0));
  return out;
}

}  // namespace

template <typename T>
Var<T> matmul(const Var<T>& a, const Var<T>& b) {
  Tape<T>& tape = detail::same_tape("matmul", a, b);
  VG_CHECK(a.ndim() == 2 && b.ndim() == 2 && a.dim(1) == b.dim(0),
           "matmul: shapes " << a.shape() << " and " << b.shape() << " do not multiply ([M,K] x [K,N])");
  Var<T> out = tape.record("matmul", &matmul_backward<T>, {a, b});
  Node<T>& n = tape.node(out);
  n.value.resize(Shape{a.dim(0), b.dim(1)});
  n.value.matrix().noalias() = a.value().matrix() * b.value().matrix();
  return out;
}

template <typename T>
Var<T> linear(const Var<T>& x, const Var<T>& weight) {
  return linear_impl(x, weight, static_cast<const Var<T>*>(nullptr));
}
template <typename T>
Var<T> linear(const Var<T>& x, const Var<T>& weight, const Var<T>& bias) {
  return linear_impl(x, weight, &bias);
}

#define VG_INSTANTIATE(T)                                                  \
  template Var<T> matmul<T>(const Var<T>&, const Var<T>&);                 \
  template Var<T> linear<T>(const Var<T>&, const Var<T>&);                 \
  template Var<T> linear<T>(const Var<T>&, const Var<T>&, const Var<T>&);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp
