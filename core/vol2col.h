// vol2col / col2vol for 3-D convolutions (internal to core's conv ops, usable by tests).
//
// A volume [C, D, H, W] and a convolution with kernel (kd, kh, kw), one stride for all three
// dims, leading pads (pd, ph, pw) and output size (Do, Ho, Wo) give the column matrix
// [C·kd·kh·kw, Do·Ho·Wo] (row-major): row ((c·kd + a)·kh + b)·kw + e, column (od·Ho + oh)·Wo + ow
// holds vol[c, od·s − pd + a, oh·s − ph + b, ow·s − pw + e] (0 outside the volume).
#pragma once

#include "core/tensor.h"

namespace voxgrasp::detail {

struct ConvGeometry {
  Index C = 0, D = 0, H = 0, W = 0;  // volume
  Index kd = 0, kh = 0, kw = 0;      // kernel
  Index stride = 1;
  Index pd = 0, ph = 0, pw = 0;  // leading pads
  Index Do = 0, Ho = 0, Wo = 0;  // output
  Index rows() const { return C * kd * kh * kw; }
  Index cols() const { return Do * Ho * Wo; }
  Index volume() const { return C * D * H * W; }
};

// col = vol2col(vol) for the output depth slices [od_begin, od_end): col is
// [rows(), (od_end − od_begin)·Ho·Wo] (row-major). Whole output: od_begin 0, od_end Do.
template <typename T>
void vol2col(const ConvGeometry& g, const T* vol, T* col, Index od_begin, Index od_end);
template <typename T>
void vol2col(const ConvGeometry& g, const T* vol, T* col) {
  vol2col(g, vol, col, 0, g.Do);
}
// vol += col2vol(col): the adjoint of vol2col (accumulates), same slab convention.
template <typename T>
void col2vol(const ConvGeometry& g, const T* col, T* vol, Index od_begin, Index od_end);
template <typename T>
void col2vol(const ConvGeometry& g, const T* col, T* vol) {
  col2vol(g, col, vol, 0, g.Do);
}

}  // namespace voxgrasp::detail
