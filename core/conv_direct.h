// Direct (no vol2col) stride-1 3-D convolution kernels for layers with one output channel (the
// decoder's last layer 8 → 1), forward and input gradient. There the GEMM is a matrix-vector
// product and vol2col / col2vol cost more than the arithmetic; these kernels accumulate whole rows
// (W <= kConvDirectMaxW) in a small buffer instead (measured, 1 thread, [64,8,32³] → [64,1,32³]:
// forward 97 → 89 ms, backward 245 → 198 ms). The weight gradient stays a GEMM over vol2col
// columns (as short direct dot products it measured 5–8× slower). Internal to core's conv ops;
// one sample per call, geometry as in core/vol2col.h (the volume is the convolution's input).
#pragma once

#include "core/vol2col.h"

namespace voxgrasp::detail {

constexpr Index kConvDirectMaxW = 128;

// Whether the direct kernels handle this convolution (stride 1, Cout == 1, rows short enough for
// the row accumulator).
bool conv_direct_applies(const ConvGeometry& g, Index Cout);

// y[co, Do, Ho, Wo] = Σ_c w[co, c, ·] ⋆ vol[c] for co in [co_begin, co_end) (overwrites);
// vol [C, D, H, W], w [Cout, C, kd, kh, kw], y [Cout, Do, Ho, Wo] (the whole sample's output).
template <typename T>
void conv_direct_forward(const ConvGeometry& g, Index Cout, const T* w, const T* vol, T* y, Index co_begin,
                         Index co_end);

// gvol[C, D, H, W] += the adjoint of the forward applied to gout [Cout, Do, Ho, Wo] (one sample).
template <typename T>
void conv_direct_input_grad(const ConvGeometry& g, Index Cout, const T* w, const T* gout, T* gvol);

}  // namespace voxgrasp::detail
