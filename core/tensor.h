// Tensors: contiguous, row-major arrays of up to 5 dimensions ([B, C, D, H, W] for volumes,
// [N, F] for feature matrices, [] for a scalar). The scalar type is a template parameter; float
// (training, planning) and double (gradient checks) are instantiated in tensor.cpp.
//
// A tensor owns its buffer (a std::vector with a 64-byte aligned allocator, so vectorised ops give
// the same bits wherever the buffer lives); resize() keeps the capacity, so a tensor reused step
// after step (the tape's node values, workspaces) stops allocating once it has seen its largest size.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/aligned_allocator.h"

namespace voxgrasp {

using Index = std::int64_t;

// A shape of 0 to 5 dimensions. A 0-dim shape is a scalar (one element).
class Shape {
 public:
  static constexpr int kMaxDims = 5;

  Shape() = default;
  Shape(std::initializer_list<Index> dims);
  explicit Shape(const std::vector<Index>& dims);

  int ndim() const { return ndim_; }
  // Size of dimension i; negative i counts from the end (-1 = last).
  Index operator[](int i) const;
  Index& operator[](int i);
  // Number of elements (1 for a scalar).
  Index numel() const;
  // Product of dims [begin, end).
  Index prod(int begin, int end) const;
  std::vector<Index> dims() const { return std::vector<Index>(dims_.begin(), dims_.begin() + ndim_); }

  bool operator==(const Shape& o) const;
  bool operator!=(const Shape& o) const { return !(*this == o); }
  // "[64,1,32,32,32]"
  std::string str() const;

 private:
  std::array<Index, kMaxDims> dims_{};
  int ndim_ = 0;
};

std::ostream& operator<<(std::ostream& os, const Shape& s);

template <typename T>
class Tensor {
 public:
  using Scalar = T;
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;
  using VectorMap = Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>;
  using ConstVectorMap = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>;

  // An empty 0-element tensor with shape [0].
  Tensor();
  // Zero-filled tensor of the given shape.
  explicit Tensor(const Shape& shape);
  Tensor(const Shape& shape, T fill);
  // Shape and row-major values; values.size() must equal shape.numel().
  Tensor(const Shape& shape, const std::vector<T>& values);

  static Tensor zeros(const Shape& shape) { return Tensor(shape, T(0)); }
  static Tensor ones(const Shape& shape) { return Tensor(shape, T(1)); }
  static Tensor full(const Shape& shape, T v) { return Tensor(shape, v); }
  static Tensor scalar(T v);
  // An [rows, cols] tensor copied from an Eigen matrix.
  static Tensor from_matrix(const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& m);

  const Shape& shape() const { return shape_; }
  int ndim() const { return shape_.ndim(); }
  Index dim(int i) const { return shape_[i]; }
  Index size() const { return static_cast<Index>(data_.size()); }
  bool empty() const { return data_.empty(); }

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  T& operator[](Index i) { return data_[static_cast<size_t>(i)]; }
  const T& operator[](Index i) const { return data_[static_cast<size_t>(i)]; }
  // Multi-index access (row-major); the number of indices must equal ndim() (checked in debug).
  T& at(std::initializer_list<Index> idx);
  const T& at(std::initializer_list<Index> idx) const;
  // The only element of a one-element tensor (throws otherwise).
  T item() const;

  // Changes the shape; keeps the values' storage capacity (contents are unspecified unless the
  // size is unchanged). Use set_zero()/fill() afterwards when needed.
  void resize(const Shape& shape);
  // Same elements, new shape (numel must match; one dim may be -1).
  void reshape(const Shape& shape);
  void set_zero();
  void fill(T v);
  // this += other (same number of elements).
  void add_(const Tensor& other);

  // The tensor viewed as a row-major [rows, cols] matrix (rows * cols must equal size()).
  MatrixMap matrix(Index rows, Index cols);
  ConstMatrixMap matrix(Index rows, Index cols) const;
  // A 2-D tensor as a matrix; a 1-D tensor as a [1, n] row.
  MatrixMap matrix();
  ConstMatrixMap matrix() const;
  VectorMap vec() { return VectorMap(data(), size()); }
  ConstVectorMap vec() const { return ConstVectorMap(data(), size()); }

  // Element type conversion (e.g. float <-> double for gradient checks).
  template <typename U>
  Tensor<U> cast() const {
    Tensor<U> out(shape_);
    for (Index i = 0; i < size(); ++i) out[i] = static_cast<U>(data_[static_cast<size_t>(i)]);
    return out;
  }

  // The buffer: a std::vector with a 64-byte aligned allocator (data() is 64-byte aligned).
  using Storage = std::vector<T, AlignedAllocator<T>>;
  Storage& storage() { return data_; }
  const Storage& storage() const { return data_; }

 private:
  Shape shape_;
  Storage data_;
};

extern template class Tensor<float>;
extern template class Tensor<double>;

using TensorF = Tensor<float>;
using TensorD = Tensor<double>;

}  // namespace voxgrasp
