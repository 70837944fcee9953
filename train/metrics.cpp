#include "train/metrics.h"

#include <algorithm>
#include <cstdio>

namespace voxgrasp {

namespace metrics_detail {

void check_sizes(const char* op, std::size_t scores, std::size_t labels) {
  VG_CHECK(scores == labels, op << ": " << scores << " scores but " << labels << " labels, expected equal sizes");
}

bool label_value(const char* op, double label, std::size_t index) {
  VG_CHECK(label == 0.0 || label == 1.0, op << ": label " << index << " is " << label << ", expected 0 or 1");
  return label == 1.0;
}

void check_score(const char* op, double score, std::size_t index) {
  VG_CHECK(std::isfinite(score), op << ": score " << index << " is " << score << ", expected finite");
}

void check_probability(const char* op, double p, std::size_t index) {
  VG_CHECK(p >= 0.0 && p <= 1.0, op << ": probability " << index << " is " << p << ", expected in [0, 1]");
}

}  // namespace metrics_detail

namespace {
// zero_division = 0: a ratio with an empty denominator is 0 (the caller flags it).
double ratio(std::int64_t num, std::int64_t den) {
  return den == 0 ? 0.0 : static_cast<double>(num) / static_cast<double>(den);
}
}  // namespace

BinaryMetrics binary_metrics(const BinaryCounts& c) {
  VG_CHECK(c.tp >= 0 && c.fp >= 0 && c.tn >= 0 && c.fn >= 0,
           "binary_metrics: negative counts tp " << c.tp << " fp " << c.fp << " tn " << c.tn << " fn " << c.fn);
  VG_CHECK(c.total() > 0, "binary_metrics: no samples (empty input)");
  BinaryMetrics m;
  m.count = c.total();
  m.positives = c.positives();
  m.accuracy = ratio(c.tp + c.tn, m.count);
  m.precision = ratio(c.tp, c.tp + c.fp);
  m.recall = ratio(c.tp, c.tp + c.fn);
  m.f1 = ratio(2 * c.tp, 2 * c.tp + c.fp + c.fn);
  m.iou = ratio(c.tp, c.tp + c.fp + c.fn);
  m.precision_undefined = c.tp + c.fp == 0;
  m.recall_undefined = c.tp + c.fn == 0;
  m.f1_undefined = 2 * c.tp + c.fp + c.fn == 0;
  return m;
}

std::string BinaryMetrics::str() const {
  char buf[192];
  std::snprintf(buf, sizeof buf, "acc %.4f prec %.4f%s rec %.4f%s f1 %.4f%s (n %lld, pos %lld)", accuracy, precision,
                precision_undefined ? "*" : "", recall, recall_undefined ? "*" : "", f1, f1_undefined ? "*" : "",
                static_cast<long long>(count), static_cast<long long>(positives));
  return buf;
}

// ---- calibration ----

CalibrationAccumulator::CalibrationAccumulator(int bins, CalibrationMode mode) : mode_(mode) {
  VG_CHECK(bins >= 1, "calibration: " << bins << " bins, expected >= 1");
  count_.assign(static_cast<std::size_t>(bins), 0);
  confidence_sum_.assign(static_cast<std::size_t>(bins), 0.0);
  hit_sum_.assign(static_cast<std::size_t>(bins), 0.0);
}

void CalibrationAccumulator::add(double p, bool label) {
  metrics_detail::check_probability("calibration", p, 0);
  double confidence = p;
  bool hit = label;
  if (mode_ == CalibrationMode::kConfidence) {
    const bool predicted = p >= 0.5;
    confidence = predicted ? p : 1.0 - p;
    hit = predicted == label;
  }
  const int bins = static_cast<int>(count_.size());
  const int b = std::min(bins - 1, static_cast<int>(std::floor(confidence * bins)));
  count_[static_cast<std::size_t>(b)] += 1;
  confidence_sum_[static_cast<std::size_t>(b)] += confidence;
  hit_sum_[static_cast<std::size_t>(b)] += hit ? 1.0 : 0.0;
}

Calibration CalibrationAccumulator::result() const {
  Calibration cal;
  cal.mode = mode_;
  const std::size_t bins = count_.size();
  for (std::size_t b = 0; b < bins; ++b) cal.count += count_[b];
  VG_CHECK(cal.count > 0, "calibration: no samples (empty input)");
  cal.bins.resize(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    ReliabilityBin& bin = cal.bins[b];
    bin.lower = static_cast<double>(b) / static_cast<double>(bins);
    bin.upper = static_cast<double>(b + 1) / static_cast<double>(bins);
    bin.count = count_[b];
    if (bin.count == 0) continue;
    bin.mean_confidence = confidence_sum_[b] / static_cast<double>(bin.count);
    bin.accuracy = hit_sum_[b] / static_cast<double>(bin.count);
    const double gap = std::abs(bin.accuracy - bin.mean_confidence);
    cal.ece += static_cast<double>(bin.count) / static_cast<double>(cal.count) * gap;
    cal.mce = std::max(cal.mce, gap);
  }
  return cal;
}

// ---- voxel grids ----

namespace metrics_detail {

VoxelMetrics finish_voxel_metrics(const std::vector<BinaryCounts>& per_grid) {
  VG_CHECK(!per_grid.empty(), "voxel_metrics: no grids (empty input)");
  VoxelMetrics v;
  BinaryCounts pooled;
  for (const BinaryCounts& c : per_grid) {
    pooled += c;
    const BinaryMetrics m = binary_metrics(c);
    v.mean_iou += m.iou;
    v.mean_f1 += m.f1;
  }
  v.grids = static_cast<std::int64_t>(per_grid.size());
  v.mean_iou /= static_cast<double>(v.grids);
  v.mean_f1 /= static_cast<double>(v.grids);
  v.pooled = binary_metrics(pooled);
  return v;
}

}  // namespace metrics_detail
}  // namespace voxgrasp
