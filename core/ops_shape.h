// Shape ops with forward and backward: reshape, flatten, concat, slice.
#pragma once

#include <vector>

#include "core/tape.h"

namespace voxgrasp {

// Same elements in a new shape; one dim may be -1 (inferred). Throws if the counts differ.
template <typename T>
Var<T> reshape(const Var<T>& x, const Shape& shape);
// [N, ...] -> [N, prod(...)].
template <typename T>
Var<T> flatten(const Var<T>& x);
// Concatenation along `axis` (default 1, the feature axis); other dims must match.
template <typename T>
Var<T> concat(const std::vector<Var<T>>& xs, int axis = 1);
// Elements [start, start + length) along `axis`.
template <typename T>
Var<T> slice(const Var<T>& x, int axis, Index start, Index length);
// Columns [start, start + length) of an [N, F] (or [N, F, ...]) value: slice along axis 1.
template <typename T>
Var<T> slice_cols(const Var<T>& x, Index start, Index length) {
  return slice(x, 1, start, length);
}

}  // namespace voxgrasp
