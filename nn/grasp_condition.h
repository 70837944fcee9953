// The object input that follows the encoder features in the grasp success net and the MDN (their
// forward_features' `size` argument): the object's extent (metres, size_dim of 3 values, or none
// with size_dim 0), then, from grasp vector version 2 on, the grasp type (0 side, 1 overhead),
// because version 2's angles are relative to the type's canonical palm rotation (nn/model_config.h).
//
//   Tensor<float> c = grasp_condition<float>(size, 1, cfg.size_dim, cfg.grasp_vector_version);  // [1, 4]
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/tensor.h"

namespace voxgrasp {

// One object: size (x, y, z) metres, type 0 or 1 -> [1, size_dim + (version >= 2)].
template <typename T>
Tensor<T> grasp_condition(const Eigen::Vector3d& size, int type, int size_dim, int grasp_vector_version);

// Rows of a data set: sizes [N * 3] (row-major), types [N] -> [B, size_dim + (version >= 2)] for
// `rows` (indices into N).
Tensor<float> gather_grasp_condition(const std::vector<float>& sizes, const std::vector<std::int32_t>& types,
                                     const std::vector<std::int64_t>& rows, int size_dim, int grasp_vector_version);

}  // namespace voxgrasp
