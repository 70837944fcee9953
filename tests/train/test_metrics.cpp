// Binary metrics, calibration and voxel metrics on hand-made data, including the degenerate cases.
#include "train/metrics.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/error.h"

namespace voxgrasp {
namespace {

TEST(BinaryCounts, CountsAHandMadeConfusionMatrix) {
  //                 tp   tp   fp   tn   tn   fn   tn   fp (p = 0.5 counts as positive)
  const std::vector<float> p = {0.9f, 0.6f, 0.7f, 0.1f, 0.4f, 0.3f, 0.0f, 0.5f};
  const std::vector<std::uint8_t> y = {1, 1, 0, 0, 0, 1, 0, 0};
  const BinaryCounts c = count_binary(p, y);
  EXPECT_EQ(c.tp, 2);
  EXPECT_EQ(c.fp, 2);
  EXPECT_EQ(c.tn, 3);
  EXPECT_EQ(c.fn, 1);
  EXPECT_EQ(c.total(), 8);
  EXPECT_EQ(c.positives(), 3);
  // Threshold moves the decision.
  const BinaryCounts hi = count_binary(p, y, 0.65);
  EXPECT_EQ(hi, (BinaryCounts{1, 1, 4, 2}));
  // Logits with threshold 0 give the same decisions as probabilities at 0.5.
  const Eigen::VectorXd logits = (Eigen::VectorXd(3) << 2.0, -0.5, 0.0).finished();
  const Eigen::VectorXd labels = (Eigen::VectorXd(3) << 1.0, 1.0, 0.0).finished();
  EXPECT_EQ(count_binary(logits, labels, 0.0), (BinaryCounts{1, 1, 0, 1}));
}

TEST(BinaryMetrics, FromAConfusionMatrix) {
  const BinaryCounts c{30, 10, 50, 10};
  const BinaryMetrics m = binary_metrics(c);
  EXPECT_DOUBLE_EQ(m.accuracy, 0.8);
  EXPECT_DOUBLE_EQ(m.precision, 0.75);
  EXPECT_DOUBLE_EQ(m.recall, 0.75);
  EXPECT_DOUBLE_EQ(m.f1, 0.75);
  EXPECT_DOUBLE_EQ(m.iou, 0.6);
  EXPECT_EQ(m.count, 100);
  EXPECT_EQ(m.positives, 40);
  EXPECT_FALSE(m.precision_undefined || m.recall_undefined || m.f1_undefined);

  const BinaryMetrics u = binary_metrics(BinaryCounts{8, 2, 5, 6});
  EXPECT_DOUBLE_EQ(u.precision, 0.8);
  EXPECT_DOUBLE_EQ(u.recall, 8.0 / 14.0);
  EXPECT_DOUBLE_EQ(u.f1, 2.0 * 0.8 * (8.0 / 14.0) / (0.8 + 8.0 / 14.0));
  EXPECT_NE(u.str().find("f1 0.6667"), std::string::npos) << u.str();
}

TEST(BinaryMetrics, NoPositivesFollowsZeroDivisionZero) {
  // All labels negative, one false positive: recall undefined → 0, precision 0/1 = 0.
  const std::vector<double> p = {0.8, 0.2, 0.1};
  const std::vector<int> y = {0, 0, 0};
  const BinaryMetrics m = binary_metrics(p, y);
  EXPECT_DOUBLE_EQ(m.accuracy, 2.0 / 3.0);
  EXPECT_EQ(m.recall, 0.0);
  EXPECT_TRUE(m.recall_undefined);
  EXPECT_EQ(m.precision, 0.0);
  EXPECT_FALSE(m.precision_undefined);
  EXPECT_EQ(m.f1, 0.0);
  EXPECT_FALSE(m.f1_undefined);  // 2tp + fp + fn = 1
  EXPECT_EQ(m.positives, 0);
  EXPECT_NE(m.str().find("*"), std::string::npos);  // undefined values are starred
}

TEST(BinaryMetrics, AllPredictedNegative) {
  const std::vector<double> p = {0.1, 0.2, 0.3, 0.4};
  const std::vector<int> y = {1, 0, 1, 0};
  const BinaryMetrics m = binary_metrics(p, y);
  EXPECT_DOUBLE_EQ(m.accuracy, 0.5);
  EXPECT_EQ(m.precision, 0.0);
  EXPECT_TRUE(m.precision_undefined);
  EXPECT_EQ(m.recall, 0.0);
  EXPECT_FALSE(m.recall_undefined);
  EXPECT_EQ(m.f1, 0.0);
  EXPECT_FALSE(m.f1_undefined);
}

TEST(BinaryMetrics, AllCorrect) {
  const std::vector<double> p = {0.9, 0.1, 0.7, 0.2};
  const std::vector<bool> y = {true, false, true, false};
  const BinaryMetrics m = binary_metrics(p, y);
  EXPECT_EQ(m.accuracy, 1.0);
  EXPECT_EQ(m.precision, 1.0);
  EXPECT_EQ(m.recall, 1.0);
  EXPECT_EQ(m.f1, 1.0);
  EXPECT_EQ(m.iou, 1.0);
  // All correct and all negative: precision, recall and F1 are all undefined → 0.
  const BinaryMetrics n = binary_metrics(std::vector<double>{0.1, 0.2}, std::vector<int>{0, 0});
  EXPECT_EQ(n.accuracy, 1.0);
  EXPECT_EQ(n.f1, 0.0);
  EXPECT_TRUE(n.precision_undefined && n.recall_undefined && n.f1_undefined);
}

TEST(BinaryMetrics, RejectsBadInput) {
  const std::vector<double> none;
  EXPECT_THROW(binary_metrics(none, none), Error);
  EXPECT_THROW(binary_metrics(BinaryCounts{}), Error);
  EXPECT_THROW(count_binary(std::vector<double>{0.5, 0.5}, std::vector<int>{1}), Error);
  EXPECT_THROW(count_binary(std::vector<double>{0.5}, std::vector<int>{2}), Error);
  EXPECT_THROW(count_binary(std::vector<double>{std::nan("")}, std::vector<int>{1}), Error);
  try {
    count_binary(std::vector<double>{0.5, 0.5, 0.2}, std::vector<double>{1, 0.5, 0});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("label 1 is 0.5"), std::string::npos) << e.what();
  }
}

TEST(Calibration, PerfectlyCalibratedBinsHaveZeroError) {
  // Positive-class mode: in the bin around 0.25, a quarter are positive; around 0.75, three quarters.
  const std::vector<double> p = {0.25, 0.25, 0.25, 0.25, 0.75, 0.75, 0.75, 0.75};
  const std::vector<int> y = {1, 0, 0, 0, 1, 1, 1, 0};
  const Calibration c = calibration(p, y, 4, CalibrationMode::kPositiveClass);
  ASSERT_EQ(c.bins.size(), 4u);
  EXPECT_EQ(c.count, 8);
  EXPECT_NEAR(c.ece, 0.0, 1e-15);
  EXPECT_EQ(c.bins[1].count, 4);
  EXPECT_DOUBLE_EQ(c.bins[1].mean_confidence, 0.25);
  EXPECT_DOUBLE_EQ(c.bins[1].accuracy, 0.25);
  EXPECT_EQ(c.bins[0].count, 0);
  EXPECT_DOUBLE_EQ(c.bins[3].lower, 0.75);
  EXPECT_DOUBLE_EQ(c.bins[3].upper, 1.0);
}

TEST(Calibration, WeightsBinsByCount) {
  // Top-label mode, 10 bins. Six samples at p = 0.95 (confidence 0.95), five correct → gap 0.95 −
  // 5/6; two samples at p = 0.3 (predicted negative, confidence 0.7), one correct → gap 0.2.
  const std::vector<double> p = {0.95, 0.95, 0.95, 0.95, 0.95, 0.95, 0.3, 0.3};
  const std::vector<int> y = {1, 1, 1, 1, 1, 0, 0, 1};
  const Calibration c = calibration(p, y);
  ASSERT_EQ(c.bins.size(), 10u);
  EXPECT_EQ(c.bins[9].count, 6);
  EXPECT_EQ(c.bins[7].count, 2);
  EXPECT_DOUBLE_EQ(c.bins[7].mean_confidence, 0.7);
  EXPECT_DOUBLE_EQ(c.bins[7].accuracy, 0.5);
  const double gap9 = 0.95 - 5.0 / 6.0, gap7 = 0.2;
  EXPECT_NEAR(c.ece, 6.0 / 8.0 * gap9 + 2.0 / 8.0 * gap7, 1e-12);
  EXPECT_NEAR(c.mce, std::max(gap9, gap7), 1e-12);
  for (int b = 0; b < 5; ++b) EXPECT_EQ(c.bins[b].count, 0);  // confidence is >= 0.5
}

TEST(Calibration, EdgesAndErrors) {
  // p = 1 goes to the last bin, p = 0 to the first; a value on an inner edge to the upper bin.
  const Calibration c =
      calibration(std::vector<double>{0.0, 1.0, 0.5}, std::vector<int>{0, 1, 1}, 2, CalibrationMode::kPositiveClass);
  EXPECT_EQ(c.bins[0].count, 1);
  EXPECT_EQ(c.bins[1].count, 2);
  EXPECT_THROW(calibration(std::vector<double>{}, std::vector<int>{}), Error);
  EXPECT_THROW(calibration(std::vector<double>{1.5}, std::vector<int>{1}), Error);
  EXPECT_THROW(calibration(std::vector<double>{0.5}, std::vector<int>{1}, 0), Error);
  // The streaming accumulator gives the same result as the batch function.
  CalibrationAccumulator acc(2, CalibrationMode::kPositiveClass);
  acc.add(0.0, false);
  acc.add(1.0, true);
  acc.add(0.5, true);
  EXPECT_DOUBLE_EQ(acc.result().ece, c.ece);
}

TEST(VoxelMetrics, PooledAndPerGrid) {
  // Two grids of 4 voxels. Grid 0: prediction exact (2 occupied). Grid 1: one tp, one fp, one fn.
  const std::vector<float> pred = {0.9f, 0.8f, 0.1f, 0.2f, /* grid 1 */ 0.7f, 0.6f, 0.4f, 0.0f};
  const std::vector<std::uint8_t> target = {1, 1, 0, 0, /* grid 1 */ 1, 0, 1, 0};
  const VoxelMetrics v = voxel_metrics(pred, target, 4);
  EXPECT_EQ(v.grids, 2);
  EXPECT_EQ(v.pooled.count, 8);
  EXPECT_DOUBLE_EQ(v.pooled.accuracy, 6.0 / 8.0);
  EXPECT_DOUBLE_EQ(v.pooled.f1, 2.0 * 3 / (2.0 * 3 + 1 + 1));  // tp 3, fp 1, fn 1
  EXPECT_DOUBLE_EQ(v.pooled.iou, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(v.mean_iou, (1.0 + 1.0 / 3.0) / 2.0);
  EXPECT_DOUBLE_EQ(v.mean_f1, (1.0 + 0.5) / 2.0);
  EXPECT_THROW(voxel_metrics(pred, target, 3), Error);  // 8 voxels do not split into grids of 3
  EXPECT_THROW(voxel_metrics(std::vector<float>{}, std::vector<std::uint8_t>{}, 4), Error);
}

TEST(VoxelMetrics, FullSizeGridsFromLogits) {
  // A 32³ grid: target is a centred 10³ cube; prediction (logits) is the same cube shifted by one
  // voxel along x, so 9·10·10 voxels overlap.
  const int n = 32, per = n * n * n;
  std::vector<float> logits(per, -3.0f);
  std::vector<std::uint8_t> target(per, 0);
  for (int i = 11; i < 21; ++i)
    for (int j = 11; j < 21; ++j)
      for (int k = 11; k < 21; ++k) {
        target[(i * n + j) * n + k] = 1;
        logits[((i + 1) * n + j) * n + k] = 3.0f;
      }
  const VoxelMetrics v = voxel_metrics(logits, target, per, 0.0);
  EXPECT_DOUBLE_EQ(v.pooled.iou, 900.0 / 1100.0);
  EXPECT_DOUBLE_EQ(v.pooled.f1, 2.0 * 900 / (2.0 * 900 + 100 + 100));
  EXPECT_DOUBLE_EQ(v.pooled.accuracy, 1.0 - 200.0 / per);
}

}  // namespace
}  // namespace voxgrasp
