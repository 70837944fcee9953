// Gathering mini-batches from in-memory data sets: rows picked by index into [B, ...] tensors.
#pragma once

#include <cstdint>
#include <vector>

#include "core/tensor.h"

namespace voxgrasp {

// Rows of a [N, F] tensor -> [B, F].
Tensor<float> gather_rows(const Tensor<float>& x, const std::vector<std::int64_t>& rows);
// Rows of a flat row-major [N, width] array -> [B, width].
Tensor<float> gather_rows(const std::vector<float>& x, int width, const std::vector<std::int64_t>& rows);
// Rows of a flat [N] uint8 array -> [B, 1] floats (labels).
Tensor<float> gather_labels(const std::vector<std::uint8_t>& x, const std::vector<std::int64_t>& rows);
// Grids of a flat [N, G, G, G] uint8 occupancy array -> [B, 1, G, G, G] floats in {0, 1}.
Tensor<float> gather_grids(const std::vector<std::uint8_t>& voxels, int grid, const std::vector<std::int64_t>& rows);

// rows[begin, end) as a vector.
inline std::vector<std::int64_t> slice(const std::vector<std::int64_t>& rows, std::size_t begin, std::size_t end) {
  return std::vector<std::int64_t>(rows.begin() + static_cast<std::ptrdiff_t>(begin),
                                   rows.begin() + static_cast<std::ptrdiff_t>(end));
}

}  // namespace voxgrasp
