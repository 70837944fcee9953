#include "train/batch.h"

#include <algorithm>

#include "core/error.h"

namespace voxgrasp {

Tensor<float> gather_rows(const Tensor<float>& x, const std::vector<std::int64_t>& rows) {
  VG_CHECK(x.ndim() == 2, "gather_rows: input has shape " << x.shape() << ", expected [N, F]");
  const Index n = x.dim(0), f = x.dim(1);
  Tensor<float> out(Shape{static_cast<Index>(rows.size()), f});
  for (size_t i = 0; i < rows.size(); ++i) {
    VG_CHECK(rows[i] >= 0 && rows[i] < n, "gather_rows: row " << rows[i] << " outside [0, " << n << ")");
    std::copy(x.data() + rows[i] * f, x.data() + (rows[i] + 1) * f, out.data() + static_cast<Index>(i) * f);
  }
  return out;
}

Tensor<float> gather_rows(const std::vector<float>& x, int width, const std::vector<std::int64_t>& rows) {
  const Index n = static_cast<Index>(x.size()) / width;
  Tensor<float> out(Shape{static_cast<Index>(rows.size()), width});
  for (size_t i = 0; i < rows.size(); ++i) {
    VG_CHECK(rows[i] >= 0 && rows[i] < n, "gather_rows: row " << rows[i] << " outside [0, " << n << ")");
    std::copy(x.data() + rows[i] * width, x.data() + (rows[i] + 1) * width, out.data() + static_cast<Index>(i) * width);
  }
  return out;
}

Tensor<float> gather_labels(const std::vector<std::uint8_t>& x, const std::vector<std::int64_t>& rows) {
  Tensor<float> out(Shape{static_cast<Index>(rows.size()), 1});
  for (size_t i = 0; i < rows.size(); ++i) {
    VG_CHECK(rows[i] >= 0 && rows[i] < static_cast<Index>(x.size()),
             "gather_labels: row " << rows[i] << " outside [0, " << x.size() << ")");
    out[static_cast<Index>(i)] = x[static_cast<size_t>(rows[i])] ? 1.0f : 0.0f;
  }
  return out;
}

Tensor<float> gather_grids(const std::vector<std::uint8_t>& voxels, int grid, const std::vector<std::int64_t>& rows) {
  const Index cells = static_cast<Index>(grid) * grid * grid;
  const Index n = static_cast<Index>(voxels.size()) / cells;
  Tensor<float> out(Shape{static_cast<Index>(rows.size()), 1, grid, grid, grid});
  for (size_t i = 0; i < rows.size(); ++i) {
    VG_CHECK(rows[i] >= 0 && rows[i] < n, "gather_grids: row " << rows[i] << " outside [0, " << n << ")");
    const std::uint8_t* src = voxels.data() + rows[i] * cells;
    float* dst = out.data() + static_cast<Index>(i) * cells;
    for (Index c = 0; c < cells; ++c) dst[c] = src[c] ? 1.0f : 0.0f;
  }
  return out;
}

}  // namespace voxgrasp
