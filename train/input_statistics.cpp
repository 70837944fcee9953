#include "train/input_statistics.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "nn/grasp_condition.h"

namespace voxgrasp {

ColumnStatistics column_statistics(const float* data, std::int64_t n, int width,
                                   const std::vector<std::int64_t>& rows) {
  VG_CHECK(!rows.empty(), "column statistics: no rows");
  VG_CHECK(width > 0, "column statistics: width " << width << ", expected > 0");
  std::vector<double> sum(static_cast<size_t>(width), 0.0), sum_sq(static_cast<size_t>(width), 0.0);
  // Shifted by the first row's values so that the variance does not cancel for large means.
  VG_CHECK(rows[0] >= 0 && rows[0] < n, "column statistics: row " << rows[0] << " of " << n);
  const float* first = data + rows[0] * width;
  for (std::int64_t r : rows) {
    VG_CHECK(r >= 0 && r < n, "column statistics: row " << r << " of " << n);
    const float* row = data + r * width;
    for (int c = 0; c < width; ++c) {
      const double d = static_cast<double>(row[c]) - first[c];
      sum[static_cast<size_t>(c)] += d;
      sum_sq[static_cast<size_t>(c)] += d * d;
    }
  }
  const double count = static_cast<double>(rows.size());
  ColumnStatistics s{Tensor<float>(Shape{width}), Tensor<float>(Shape{width})};
  for (int c = 0; c < width; ++c) {
    const double mean_d = sum[static_cast<size_t>(c)] / count;
    const double var = std::max(0.0, sum_sq[static_cast<size_t>(c)] / count - mean_d * mean_d);
    s.mean[c] = static_cast<float>(first[c] + mean_d);
    s.std[c] = static_cast<float>(std::sqrt(var));
  }
  return s;
}

ColumnStatistics concat_statistics(const ColumnStatistics& a, const ColumnStatistics& b) {
  const Index wa = a.mean.size(), wb = b.mean.size();
  ColumnStatistics s{Tensor<float>(Shape{wa + wb}), Tensor<float>(Shape{wa + wb})};
  for (Index i = 0; i < wa; ++i) {
    s.mean[i] = a.mean[i];
    s.std[i] = a.std[i];
  }
  for (Index i = 0; i < wb; ++i) {
    s.mean[wa + i] = b.mean[i];
    s.std[wa + i] = b.std[i];
  }
  return s;
}

GraspInputStatistics grasp_input_statistics(const Tensor<float>& features, const GraspSet& set, int size_dim,
                                            int grasp_vector_version, const std::vector<std::int64_t>& rows) {
  VG_CHECK(features.ndim() == 2 && features.dim(0) == set.rows,
           "input statistics: features " << features.shape() << " for " << set.rows << " rows");
  GraspInputStatistics s;
  s.object = column_statistics(features.data(), set.rows, static_cast<int>(features.dim(1)), rows);
  const Tensor<float> condition = gather_grasp_condition(set.size, set.type, rows, size_dim, grasp_vector_version);
  if (condition.dim(1) > 0) {
    std::vector<std::int64_t> all(rows.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::int64_t>(i);
    s.object = concat_statistics(
        s.object, column_statistics(condition.data(), condition.dim(0), static_cast<int>(condition.dim(1)), all));
  }
  s.theta = column_statistics(set.config.data(), set.rows, kGraspConfigDim, rows);
  return s;
}

}  // namespace voxgrasp
