// Elementwise ops with forward and backward: binary ops with broadcasting, scalar ops, activations.
//
// Broadcasting of a binary op's operands a and b (the result has the broadcast shape):
//  - per-channel / per-feature: a 1-D operand of length other.dim(1) against an operand of >= 2
//    dims broadcasts along axis 1 ([N,F] with [F]; [B,C,D,H,W] with [C]);
//  - otherwise NumPy rules: shapes aligned at the trailing dims, each pair equal or one of them 1
//    ([N,K] with [N,1], [N,F] with [1,F], anything with a one-element tensor).
// Incompatible shapes throw naming the op and both shapes.
#pragma once

#include "core/tape.h"

namespace voxgrasp {

template <typename T>
Var<T> add(const Var<T>& a, const Var<T>& b);
template <typename T>
Var<T> sub(const Var<T>& a, const Var<T>& b);
template <typename T>
Var<T> mul(const Var<T>& a, const Var<T>& b);
// a / b; b must be away from 0.
template <typename T>
Var<T> div(const Var<T>& a, const Var<T>& b);

// ---- scalar ops ----
template <typename T>
Var<T> add_scalar(const Var<T>& x, double s);  // x + s
template <typename T>
Var<T> mul_scalar(const Var<T>& x, double s);  // x * s
// x^p elementwise; x > 0 unless p is an integer.
template <typename T>
Var<T> pow_scalar(const Var<T>& x, double p);
template <typename T>
Var<T> neg(const Var<T>& x);  // -x
template <typename T>
Var<T> square(const Var<T>& x);  // x²

// ---- activations and unary functions ----
template <typename T>
Var<T> relu(const Var<T>& x);
// x for x > 0, alpha·(exp(x) − 1) otherwise.
template <typename T>
Var<T> elu(const Var<T>& x, double alpha = 1.0);
template <typename T>
Var<T> sigmoid(const Var<T>& x);
template <typename T>
Var<T> tanh(const Var<T>& x);
// log(1 + exp(x)), numerically stable for large |x|.
template <typename T>
Var<T> softplus(const Var<T>& x);
template <typename T>
Var<T> exp(const Var<T>& x);
// Natural log; x must be positive.
template <typename T>
Var<T> log(const Var<T>& x);

// ---- operators ----
template <typename T>
Var<T> operator+(const Var<T>& a, const Var<T>& b) {
  return add(a, b);
}
template <typename T>
Var<T> operator-(const Var<T>& a, const Var<T>& b) {
  return sub(a, b);
}
template <typename T>
Var<T> operator*(const Var<T>& a, const Var<T>& b) {
  return mul(a, b);
}
template <typename T>
Var<T> operator/(const Var<T>& a, const Var<T>& b) {
  return div(a, b);
}
template <typename T>
Var<T> operator-(const Var<T>& x) {
  return neg(x);
}
template <typename T>
Var<T> operator+(const Var<T>& x, double s) {
  return add_scalar(x, s);
}
template <typename T>
Var<T> operator+(double s, const Var<T>& x) {
  return add_scalar(x, s);
}
template <typename T>
Var<T> operator-(const Var<T>& x, double s) {
  return add_scalar(x, -s);
}
template <typename T>
Var<T> operator-(double s, const Var<T>& x) {
  return add_scalar(neg(x), s);
}
template <typename T>
Var<T> operator*(const Var<T>& x, double s) {
  return mul_scalar(x, s);
}
template <typename T>
Var<T> operator*(double s, const Var<T>& x) {
  return mul_scalar(x, s);
}
template <typename T>
Var<T> operator/(const Var<T>& x, double s) {
  return mul_scalar(x, 1.0 / s);
}

}  // namespace voxgrasp
