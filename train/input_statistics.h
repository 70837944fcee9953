// Training-set statistics of network inputs, for nn's Standardize layers.
#pragma once

#include <cstdint>
#include <vector>

#include "core/tensor.h"
#include "data/io/grasp_dataset.h"

namespace voxgrasp {

struct ColumnStatistics {
  Tensor<float> mean;  // [width]
  Tensor<float> std;   // [width], population standard deviation
};

// Mean and std of each column over `rows` of a row-major [N, width] array (accumulated in
// double). Throws for no rows or a row index outside [0, N).
ColumnStatistics column_statistics(const float* data, std::int64_t n, int width, const std::vector<std::int64_t>& rows);

// [a ‖ b] column statistics side by side: widths a + b.
ColumnStatistics concat_statistics(const ColumnStatistics& a, const ColumnStatistics& b);

// What the classifier and the MDN standardise, over `rows` of a grasp set: the object input
// [features ‖ condition] (features [N, latent]; the condition as nn/grasp_condition.h builds it for
// size_dim and the grasp vector version) and θ [14].
struct GraspInputStatistics {
  ColumnStatistics object;  // [latent + condition width]
  ColumnStatistics theta;   // [kGraspConfigDim]
};
GraspInputStatistics grasp_input_statistics(const Tensor<float>& features, const GraspSet& set, int size_dim,
                                            int grasp_vector_version, const std::vector<std::int64_t>& rows);

}  // namespace voxgrasp
