#include "core/tensor.h"

#include <omp.h>

#include <algorithm>
#include <ostream>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

Shape::Shape(std::initializer_list<Index> dims) {
  VG_CHECK(dims.size() <= static_cast<size_t>(kMaxDims),
           "Shape: " << dims.size() << " dims, at most " << kMaxDims << " supported");
  for (Index d : dims) dims_[static_cast<size_t>(ndim_++)] = d;
}

Shape::Shape(const std::vector<Index>& dims) {
  VG_CHECK(dims.size() <= static_cast<size_t>(kMaxDims),
           "Shape: " << dims.size() << " dims, at most " << kMaxDims << " supported");
  for (Index d : dims) dims_[static_cast<size_t>(ndim_++)] = d;
}

Index Shape::operator[](int i) const {
  if (i < 0) i += ndim_;
  VG_CHECK(i >= 0 && i < ndim_, "Shape" << str() << ": dim index " << i << " out of range");
  return dims_[static_cast<size_t>(i)];
}

Index& Shape::operator[](int i) {
  if (i < 0) i += ndim_;
  VG_CHECK(i >= 0 && i < ndim_, "Shape" << str() << ": dim index " << i << " out of range");
  return dims_[static_cast<size_t>(i)];
}

Index Shape::numel() const { return prod(0, ndim_); }

Index Shape::prod(int begin, int end) const {
  Index p = 1;
  for (int i = std::max(begin, 0); i < std::min(end, ndim_); ++i) p *= dims_[static_cast<size_t>(i)];
  return p;
}

bool Shape::operator==(const Shape& o) const {
  if (ndim_ != o.ndim_) return false;
  for (int i = 0; i < ndim_; ++i)
    if (dims_[static_cast<size_t>(i)] != o.dims_[static_cast<size_t>(i)]) return false;
  return true;
}

std::string Shape::str() const {
  std::ostringstream os;
  os << '[';
  for (int i = 0; i < ndim_; ++i) os << (i ? "," : "") << dims_[static_cast<size_t>(i)];
  os << ']';
  return os.str();
}

std::ostream& operator<<(std::ostream& os, const Shape& s) { return os << s.str(); }

namespace {
void check_dims(const Shape& s) {
  for (int i = 0; i < s.ndim(); ++i) VG_CHECK(s[i] >= 0, "Tensor: negative dimension in shape " << s);
}
}  // namespace

template <typename T>
Tensor<T>::Tensor() : shape_({0}) {}

template <typename T>
Tensor<T>::Tensor(const Shape& shape) : shape_(shape) {
  check_dims(shape);
  data_.assign(static_cast<size_t>(shape.numel()), T(0));
}

template <typename T>
Tensor<T>::Tensor(const Shape& shape, T fill) : shape_(shape) {
  check_dims(shape);
  data_.assign(static_cast<size_t>(shape.numel()), fill);
}

template <typename T>
Tensor<T>::Tensor(const Shape& shape, const std::vector<T>& values)
    : shape_(shape), data_(values.begin(), values.end()) {
  check_dims(shape);
  VG_CHECK(static_cast<Index>(values.size()) == shape.numel(),
           "Tensor: " << values.size() << " values for shape " << shape << " (" << shape.numel() << " elements)");
}

template <typename T>
Tensor<T> Tensor<T>::scalar(T v) {
  return Tensor(Shape{}, v);
}

template <typename T>
Tensor<T> Tensor<T>::from_matrix(const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& m) {
  Tensor t(Shape{m.rows(), m.cols()});
  t.matrix() = m;
  return t;
}

template <typename T>
T& Tensor<T>::at(std::initializer_list<Index> idx) {
  return const_cast<T&>(static_cast<const Tensor&>(*this).at(idx));
}

template <typename T>
const T& Tensor<T>::at(std::initializer_list<Index> idx) const {
  VG_CHECK(static_cast<int>(idx.size()) == ndim(), "Tensor::at: " << idx.size() << " indices for shape " << shape_);
  Index flat = 0;
  int k = 0;
  for (Index i : idx) {
    VG_CHECK(i >= 0 && i < shape_[k], "Tensor::at: index " << i << " out of range for dim " << k << " of " << shape_);
    flat = flat * shape_[k] + i;
    ++k;
  }
  return data_[static_cast<size_t>(flat)];
}

template <typename T>
T Tensor<T>::item() const {
  VG_CHECK(size() == 1, "Tensor::item: tensor has shape " << shape_ << ", expected one element");
  return data_[0];
}

template <typename T>
void Tensor<T>::resize(const Shape& shape) {
  if (shape == shape_) return;  // the common case in a reused tape: nothing to do
  check_dims(shape);
  shape_ = shape;
  data_.resize(static_cast<size_t>(shape.numel()));
}

template <typename T>
void Tensor<T>::reshape(const Shape& shape) {
  Shape s = shape;
  int infer = -1;
  Index known = 1;
  for (int i = 0; i < s.ndim(); ++i) {
    if (s[i] == -1) {
      VG_CHECK(infer < 0, "Tensor::reshape: more than one -1 in " << shape);
      infer = i;
    } else {
      known *= s[i];
    }
  }
  if (infer >= 0) {
    VG_CHECK(known > 0 && size() % known == 0, "Tensor::reshape: cannot reshape " << shape_ << " to " << shape);
    s[infer] = size() / known;
  }
  VG_CHECK(s.numel() == size(),
           "Tensor::reshape: cannot reshape " << shape_ << " (" << size() << " elements) to " << shape);
  shape_ = s;
}

namespace {
// Fills large buffers with OpenMP threads (the backward sweep zeroes every activation gradient;
// single-threaded, those memsets were the largest serial part of a 2-thread training step).
template <typename T>
void fill_buffer(T* p, Index n, T v) {
  constexpr Index kChunk = Index(1) << 16;  // 64 Ki elements: a multiple of the 64-byte alignment
  if (n < 4 * kChunk || omp_get_max_threads() < 2 || omp_in_parallel()) {
    std::fill(p, p + n, v);
    return;
  }
  const Index chunks = (n + kChunk - 1) / kChunk;
#pragma omp parallel for schedule(static)
  for (Index c = 0; c < chunks; ++c) std::fill(p + c * kChunk, p + std::min(n, (c + 1) * kChunk), v);
}
}  // namespace

template <typename T>
void Tensor<T>::set_zero() {
  fill_buffer(data(), size(), T(0));
}

template <typename T>
void Tensor<T>::fill(T v) {
  fill_buffer(data(), size(), v);
}

template <typename T>
void Tensor<T>::add_(const Tensor& other) {
  VG_CHECK(other.size() == size(), "Tensor::add_: shapes " << shape_ << " and " << other.shape_ << " differ in size");
  vec() += other.vec();
}

template <typename T>
typename Tensor<T>::MatrixMap Tensor<T>::matrix(Index rows, Index cols) {
  VG_CHECK(rows * cols == size(), "Tensor::matrix: [" << rows << "," << cols << "] view of shape " << shape_);
  return MatrixMap(data(), rows, cols);
}

template <typename T>
typename Tensor<T>::ConstMatrixMap Tensor<T>::matrix(Index rows, Index cols) const {
  VG_CHECK(rows * cols == size(), "Tensor::matrix: [" << rows << "," << cols << "] view of shape " << shape_);
  return ConstMatrixMap(data(), rows, cols);
}

template <typename T>
typename Tensor<T>::MatrixMap Tensor<T>::matrix() {
  VG_CHECK(ndim() == 1 || ndim() == 2, "Tensor::matrix: shape " << shape_ << " is not 1-D or 2-D");
  return ndim() == 2 ? MatrixMap(data(), dim(0), dim(1)) : MatrixMap(data(), 1, dim(0));
}

template <typename T>
typename Tensor<T>::ConstMatrixMap Tensor<T>::matrix() const {
  VG_CHECK(ndim() == 1 || ndim() == 2, "Tensor::matrix: shape " << shape_ << " is not 1-D or 2-D");
  return ndim() == 2 ? ConstMatrixMap(data(), dim(0), dim(1)) : ConstMatrixMap(data(), 1, dim(0));
}

template class Tensor<float>;
template class Tensor<double>;

}  // namespace voxgrasp
