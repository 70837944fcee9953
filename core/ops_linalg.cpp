// Matrix products on Eigen GEMM.

// GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 intrinsics (hundreds per
// file); silence them for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "core/ops_linalg.h"

#include <omp.h>

#include <algorithm>

#include "core/op_util.h"

namespace voxgrasp {
namespace {

using detail::GemmThreads;

// Y[N, out] = X[N, in] · W[out, in]ᵀ. Eigen never threads a matrix-vector product, so for a few
// rows and a large weight (the encoder's 21952 → 343 at batch 1 streams 30 MB of weights) the
// output columns are split into fixed blocks of weight rows, one GEMV each, in parallel. The block
// size does not depend on the thread count, so neither do the bits.
template <typename T>
void linear_forward_product(typename Tensor<T>::MatrixMap Y, typename Tensor<T>::ConstMatrixMap X,
                            typename Tensor<T>::ConstMatrixMap W) {
  const Index N = X.rows(), in = X.cols(), out = W.rows();
  constexpr Index kGemvRows = 64;  // weight rows per block
  constexpr Index kParallelGemvMacs = Index(1) << 20;
  if (N <= 4 && out > kGemvRows && N * in * out >= kParallelGemvMacs && omp_get_max_threads() > 1 &&
      !omp_in_parallel()) {
    const Index blocks = (out + kGemvRows - 1) / kGemvRows;
#pragma omp parallel for schedule(static)
    for (Index blk = 0; blk < blocks; ++blk) {
      const Index j0 = blk * kGemvRows, len = std::min(kGemvRows, out - j0);
      Y.middleCols(j0, len).noalias() = X * W.middleRows(j0, len).transpose();
    }
    return;
  }
  GemmThreads gt(N, out, in);
  Y.noalias() = X * W.transpose();
}

template <typename T>
void matmul_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& a = tape.node(n.in[0]).val();
  const Tensor<T>& b = tape.node(n.in[1]).val();
  auto G = n.grad.matrix();
  GemmThreads gt(a.dim(0), b.dim(1), a.dim(1));  // each gradient is a product of the same size
  if (Tensor<T>* ga = detail::grad_if_needed(tape, n, 0)) ga->matrix().noalias() += G * b.matrix().transpose();
  if (Tensor<T>* gb = detail::grad_if_needed(tape, n, 1)) gb->matrix().noalias() += a.matrix().transpose() * G;
}

// inputs: x [N,in], w [out,in], optional bias [out].
template <typename T>
void linear_backward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& w = tape.node(n.in[1]).val();
  auto G = n.grad.matrix();
  GemmThreads gt(x.dim(0), w.dim(0), x.dim(1));  // each gradient is a product of the same size
  if (Tensor<T>* gx = detail::grad_if_needed(tape, n, 0)) gx->matrix().noalias() += G * w.matrix();
  if (Tensor<T>* gw = detail::grad_if_needed(tape, n, 1)) gw->matrix().noalias() += G.transpose() * x.matrix();
  if (Tensor<T>* gb = detail::grad_if_needed(tape, n, 2)) gb->matrix() += G.colwise().sum();
}

// Inputs: x [N,in], w [out,in], optional bias [out].
template <typename T>
void linear_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& x = tape.node(n.in[0]).val();
  const Tensor<T>& w = tape.node(n.in[1]).val();
  auto Y = n.value.matrix();
  linear_forward_product<T>(Y, x.matrix(), w.matrix());
  if (n.in.size() > 2)
    Y.rowwise() += Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>(tape.node(n.in[2]).val().data(), w.dim(0));
}

template <typename T>
void matmul_forward(Tape<T>& tape, Node<T>& n) {
  const Tensor<T>& a = tape.node(n.in[0]).val();
  const Tensor<T>& b = tape.node(n.in[1]).val();
  GemmThreads gt(a.dim(0), b.dim(1), a.dim(1));
  n.value.matrix().noalias() = a.matrix() * b.matrix();
}

template <typename T>
Var<T> linear_impl(const Var<T>& x, const Var<T>& w, const Var<T>* b) {
  Tape<T>& tape = detail::same_tape("linear", x, w);
  VG_CHECK(x.ndim() == 2, "linear: input has shape " << x.shape() << ", expected [N, in]");
  VG_CHECK(w.ndim() == 2 && w.dim(1) == x.dim(1),
           "linear: weight has shape " << w.shape() << ", expected [out, " << x.dim(1) << "] for input " << x.shape());
  if (b) {
    detail::same_tape("linear", x, *b);
    VG_CHECK(b->ndim() == 1 && b->dim(0) == w.dim(0),
             "linear: bias has shape " << b->shape() << ", expected [" << w.dim(0) << "]");
  }
  Var<T> out = b ? tape.record("linear", &linear_forward<T>, &linear_backward<T>, {x, w, *b})
                 : tape.record("linear", &linear_forward<T>, &linear_backward<T>, {x, w});
  Node<T>& n = tape.node(out);
  n.value.resize(Shape{x.dim(0), w.dim(0)});
  linear_forward<T>(tape, n);
  return out;
}

}  // namespace

template <typename T>
Var<T> matmul(const Var<T>& a, const Var<T>& b) {
  Tape<T>& tape = detail::same_tape("matmul", a, b);
  VG_CHECK(a.ndim() == 2 && b.ndim() == 2 && a.dim(1) == b.dim(0),
           "matmul: shapes " << a.shape() << " and " << b.shape() << " do not multiply ([M,K] x [K,N])");
  Var<T> out = tape.record("matmul", &matmul_forward<T>, &matmul_backward<T>, {a, b});
  Node<T>& n = tape.node(out);
  n.value.resize(Shape{a.dim(0), b.dim(1)});
  matmul_forward<T>(tape, n);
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

#define VG_INSTANTIATE(T)                                  \
  template Var<T> matmul<T>(const Var<T>&, const Var<T>&); \
  template Var<T> linear<T>(const Var<T>&, const Var<T>&); \
  template Var<T> linear<T>(const Var<T>&, const Var<T>&, const Var<T>&);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp
