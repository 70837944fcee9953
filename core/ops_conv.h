// 3-D convolution and transposed convolution with forward and backward: vol2col into a reused
// per-thread workspace + one Eigen GEMM per slab of output depth slices, OpenMP over the batch
// (the conv3d forward over (sample, slab) pairs, so a batch of one uses every thread); col2vol
// for input gradients.
// No gradient is computed for an input that needs none (e.g. the first layer's data).
#pragma once

#include "core/tape.h"

namespace voxgrasp {

// Padding of a convolution (the same in D, H and W):
//  - Valid: none; out = floor((in − k) / stride) + 1.
//  - Same: TensorFlow's rule: out = ceil(in / stride), total pad max((out−1)·stride + k − in, 0),
//    split with the extra element at the end (30³ → 15³ and 13³ → 7³ with k 3, stride 2).
//  - Explicit: `pad` zeros on each side; out = floor((in + 2·pad − k) / stride) + 1.
enum class PadMode { Valid, Same, Explicit };

struct Conv3dOptions {
  int stride = 1;
  PadMode padding = PadMode::Valid;
  int pad = 0;  // per side, PadMode::Explicit only
};

// Output size and leading pad of one spatial dimension.
struct ConvDim {
  Index out = 0;
  Index pad_before = 0;
};
ConvDim conv_output_dim(Index in, Index kernel, const Conv3dOptions& opt);

// x [B, Cin, D, H, W], weight [Cout, Cin, kd, kh, kw] -> [B, Cout, D', H', W'].
template <typename T>
Var<T> conv3d(const Var<T>& x, const Var<T>& weight, const Conv3dOptions& opt = {});
// Same plus bias [Cout].
template <typename T>
Var<T> conv3d(const Var<T>& x, const Var<T>& weight, const Var<T>& bias, const Conv3dOptions& opt = {});

struct ConvTranspose3dOptions {
  int stride = 1;
  int pad = 0;  // cropped from each side of the full output; 0 = "valid"
};

// The adjoint of conv3d: x [B, Cin, D, H, W], weight [Cin, Cout, kd, kh, kw] (PyTorch layout)
// -> [B, Cout, (D−1)·stride + kd − 2·pad, ...]. Valid: 7³ → 15³ (k 3, s 2), 15³ → 32³ (k 4, s 2).
template <typename T>
Var<T> conv_transpose3d(const Var<T>& x, const Var<T>& weight, const ConvTranspose3dOptions& opt = {});
// Same plus bias [Cout].
template <typename T>
Var<T> conv_transpose3d(const Var<T>& x, const Var<T>& weight, const Var<T>& bias,
                        const ConvTranspose3dOptions& opt = {});

}  // namespace voxgrasp
