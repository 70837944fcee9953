// Column statistics of training rows (the classifier's Standardize layers).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "train/input_statistics.h"

namespace voxgrasp {
namespace {

TEST(InputStatistics, MeanAndStdOverTheChosenRowsOnly) {
  // [4, 2] row-major; rows 0, 1 and 3 are used, row 2 would spoil both columns.
  const std::vector<float> x{1, 1000, 2, 1000, 1e6f, -1e6f, 3, 1006};
  const ColumnStatistics s = column_statistics(x.data(), 4, 2, {0, 1, 3});
  ASSERT_EQ(s.mean.shape(), Shape({2}));
  EXPECT_NEAR(s.mean[0], 2.0, 1e-6);
  EXPECT_NEAR(s.std[0], std::sqrt(2.0 / 3.0), 1e-6);
  EXPECT_NEAR(s.mean[1], 1002.0, 1e-3);
  EXPECT_NEAR(s.std[1], std::sqrt(8.0), 1e-4);
}

TEST(InputStatistics, ConcatKeepsTheOrder) {
  const std::vector<float> a{1, 3}, b{5, 5, 7, 9};
  const ColumnStatistics s =
      concat_statistics(column_statistics(a.data(), 2, 1, {0, 1}), column_statistics(b.data(), 2, 2, {0, 1}));
  ASSERT_EQ(s.mean.shape(), Shape({3}));
  EXPECT_FLOAT_EQ(s.mean[0], 2);
  EXPECT_FLOAT_EQ(s.mean[1], 6);
  EXPECT_FLOAT_EQ(s.mean[2], 7);
  EXPECT_FLOAT_EQ(s.std[0], 1);
  EXPECT_FLOAT_EQ(s.std[1], 1);
  EXPECT_FLOAT_EQ(s.std[2], 2);
}

// [features ‖ size ‖ type] in that order (the type from grasp vector version 2 on), θ
// separately; size_dim 0 leaves the size out.
TEST(InputStatistics, GraspInputsAreFeaturesThenSizeThenType) {
  GraspSet set;
  set.rows = 3;
  set.size = {1, 2, 3, 3, 2, 1, 100, 100, 100};  // row 2 is not used
  set.type = {0, 1, 0};
  set.config.assign(3 * kGraspConfigDim, 0.0f);
  for (int j = 0; j < kGraspConfigDim; ++j) {
    set.config[static_cast<size_t>(j)] = static_cast<float>(j);
    set.config[static_cast<size_t>(kGraspConfigDim + j)] = static_cast<float>(j + 2);
  }
  const Tensor<float> features(Shape{3, 2}, {10, 20, 30, 40, 0, 0});
  const GraspInputStatistics s = grasp_input_statistics(features, set, 3, 2, {0, 1});
  ASSERT_EQ(s.object.mean.shape(), Shape({6}));
  const std::vector<float> mean{20, 30, 2, 2, 2, 0.5}, stddev{10, 10, 1, 0, 1, 0.5};
  for (int i = 0; i < 6; ++i) {
    EXPECT_FLOAT_EQ(s.object.mean[i], mean[static_cast<size_t>(i)]) << i;
    EXPECT_FLOAT_EQ(s.object.std[i], stddev[static_cast<size_t>(i)]) << i;
  }
  ASSERT_EQ(s.theta.mean.shape(), Shape({kGraspConfigDim}));
  for (int j = 0; j < kGraspConfigDim; ++j) {
    EXPECT_FLOAT_EQ(s.theta.mean[j], j + 1.0f) << j;
    EXPECT_FLOAT_EQ(s.theta.std[j], 1.0f) << j;
  }
  EXPECT_EQ(grasp_input_statistics(features, set, 3, 1, {0, 1}).object.mean.shape(), Shape({5}));  // no type
  EXPECT_EQ(grasp_input_statistics(features, set, 0, 2, {0, 1}).object.mean.shape(), Shape({3}));  // type only
  EXPECT_EQ(grasp_input_statistics(features, set, 0, 1, {0, 1}).object.mean.shape(), Shape({2}));
  EXPECT_THROW(grasp_input_statistics(features, set, 2, 2, {0, 1}), Error);
  EXPECT_THROW(grasp_input_statistics(Tensor<float>(Shape{2, 2}), set, 3, 2, {0, 1}), Error);
}

TEST(InputStatistics, NoRowsOrARowOutsideTheArrayIsAnError) {
  const std::vector<float> x{1, 2};
  EXPECT_THROW(column_statistics(x.data(), 2, 1, {}), Error);
  EXPECT_THROW(column_statistics(x.data(), 2, 1, {0, 2}), Error);
  EXPECT_THROW(column_statistics(x.data(), 2, 1, {-1}), Error);
}

}  // namespace
}  // namespace voxgrasp
