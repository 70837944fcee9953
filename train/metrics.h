// Metrics for training and evaluation: binary confusion counts and the metrics derived from them,
// calibration (expected calibration error with the per-bin data of a reliability diagram), and
// occupancy metrics of voxel grids.
//
// Degenerate cases follow scikit-learn's zero_division=0 convention: a ratio whose denominator is
// zero is reported as 0 and flagged as undefined —
//   precision = tp / (tp + fp)       0 when nothing is predicted positive
//   recall    = tp / (tp + fn)       0 when there are no positives
//   f1        = 2tp / (2tp + fp + fn) 0 when there are no positives and none predicted
//   iou       = tp / (tp + fp + fn)  0 likewise
// An empty input is an error (voxgrasp::Error), not a zero.
//
// Inputs are any indexable containers with size() (std::vector, Eigen vectors, ...). Scores are
// predicted positive when score >= threshold: probabilities with threshold 0.5, or logits with
// threshold 0. Labels are 0 or 1 (any arithmetic type; bool, uint8 and float labels all work).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"

namespace voxgrasp {

struct BinaryCounts {
  std::int64_t tp = 0, fp = 0, tn = 0, fn = 0;

  std::int64_t total() const { return tp + fp + tn + fn; }
  std::int64_t positives() const { return tp + fn; }  // actual positives
  std::int64_t predicted_positives() const { return tp + fp; }
  void add(bool predicted, bool actual) {
    if (predicted) (actual ? tp : fp) += 1;
    else (actual ? fn : tn) += 1;
  }
  BinaryCounts& operator+=(const BinaryCounts& o) {
    tp += o.tp, fp += o.fp, tn += o.tn, fn += o.fn;
    return *this;
  }
  bool operator==(const BinaryCounts& o) const { return tp == o.tp && fp == o.fp && tn == o.tn && fn == o.fn; }
};

namespace metrics_detail {
void check_sizes(const char* op, std::size_t scores, std::size_t labels);
bool label_value(const char* op, double label, std::size_t index);    // throws unless 0 or 1
void check_score(const char* op, double score, std::size_t index);    // throws unless finite
void check_probability(const char* op, double p, std::size_t index);  // throws unless in [0, 1]
}  // namespace metrics_detail

// Confusion counts of scores against labels at a threshold (predicted positive: score >= threshold).
template <class Scores, class Labels>
BinaryCounts count_binary(const Scores& scores, const Labels& labels, double threshold = 0.5) {
  const std::size_t n = static_cast<std::size_t>(scores.size());
  metrics_detail::check_sizes("count_binary", n, static_cast<std::size_t>(labels.size()));
  BinaryCounts c;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(scores[i]);
    metrics_detail::check_score("count_binary", s, i);
    c.add(s >= threshold, metrics_detail::label_value("count_binary", static_cast<double>(labels[i]), i));
  }
  return c;
}

struct BinaryMetrics {
  double accuracy = 0.0;   // (tp + tn) / count
  double precision = 0.0;  // 0 when undefined (see the file comment)
  double recall = 0.0;
  double f1 = 0.0;
  double iou = 0.0;  // tp / (tp + fp + fn), the Jaccard index of the positive class
  std::int64_t count = 0;
  std::int64_t positives = 0;        // actual positives (tp + fn)
  bool precision_undefined = false;  // no predicted positives
  bool recall_undefined = false;     // no actual positives
  bool f1_undefined = false;         // neither
  std::string str() const;           // "acc 0.912 prec 0.850 rec 0.790 f1 0.819 (n 1000, pos 300)"
};

// Throws when counts.total() == 0.
BinaryMetrics binary_metrics(const BinaryCounts& counts);

template <class Scores, class Labels>
BinaryMetrics binary_metrics(const Scores& scores, const Labels& labels, double threshold = 0.5) {
  return binary_metrics(count_binary(scores, labels, threshold));
}

// ---- calibration ----

enum class CalibrationMode {
  // Top-label confidence (Guo et al. 2017): confidence = max(p, 1 − p), "accuracy" = fraction of
  // correct predictions at threshold 0.5. Bins below 0.5 stay empty.
  kConfidence,
  // Binary reliability curve (scikit-learn's calibration_curve): bins of the predicted p, and
  // "accuracy" = fraction of positives in the bin.
  kPositiveClass,
};

struct ReliabilityBin {
  double lower = 0.0, upper = 0.0;  // [lower, upper); the last bin includes 1
  std::int64_t count = 0;
  double mean_confidence = 0.0;  // mean confidence (or p) of the samples in the bin; 0 if empty
  double accuracy = 0.0;         // fraction correct (or positive) in the bin; 0 if empty
};

struct Calibration {
  CalibrationMode mode = CalibrationMode::kConfidence;
  std::vector<ReliabilityBin> bins;  // equal width over [0, 1]
  double ece = 0.0;                  // Σ_b (count_b / N) · |accuracy_b − mean_confidence_b|
  double mce = 0.0;                  // max over non-empty bins of |accuracy_b − mean_confidence_b|
  std::int64_t count = 0;
};

// Probabilities must lie in [0, 1]; labels 0 or 1; bins >= 1. Throws on empty input.
template <class Probabilities, class Labels>
Calibration calibration(const Probabilities& probabilities, const Labels& labels, int bins = 10,
                        CalibrationMode mode = CalibrationMode::kConfidence);

// Accumulates the bins sample by sample (for streaming evaluation); calibration() uses it.
class CalibrationAccumulator {
 public:
  explicit CalibrationAccumulator(int bins = 10, CalibrationMode mode = CalibrationMode::kConfidence);
  void add(double probability, bool label);
  Calibration result() const;  // throws when nothing was added

 private:
  CalibrationMode mode_;
  std::vector<std::int64_t> count_;
  std::vector<double> confidence_sum_, hit_sum_;
};

template <class Probabilities, class Labels>
Calibration calibration(const Probabilities& probabilities, const Labels& labels, int bins, CalibrationMode mode) {
  const std::size_t n = static_cast<std::size_t>(probabilities.size());
  metrics_detail::check_sizes("calibration", n, static_cast<std::size_t>(labels.size()));
  CalibrationAccumulator acc(bins, mode);
  for (std::size_t i = 0; i < n; ++i) {
    const double p = static_cast<double>(probabilities[i]);
    metrics_detail::check_probability("calibration", p, i);
    acc.add(p, metrics_detail::label_value("calibration", static_cast<double>(labels[i]), i));
  }
  return acc.result();
}

// ---- voxel grids ----

struct VoxelMetrics {
  BinaryMetrics pooled;   // over every voxel of every grid
  double mean_iou = 0.0;  // mean over grids of the per-grid IoU (0 for a grid empty in both)
  double mean_f1 = 0.0;   // mean over grids of the per-grid F1
  std::int64_t grids = 0;
};

// Occupancy metrics of predicted voxel grids against targets, both flattened [N, D, H, W] with
// `voxels_per_grid` = D·H·W values per grid. Predicted occupied: score >= threshold (0.5 for
// probabilities, 0 for logits). Targets are 0 or 1.
template <class Scores, class Targets>
VoxelMetrics voxel_metrics(const Scores& scores, const Targets& targets, std::int64_t voxels_per_grid,
                           double threshold = 0.5);

namespace metrics_detail {
VoxelMetrics finish_voxel_metrics(const std::vector<BinaryCounts>& per_grid);
}

template <class Scores, class Targets>
VoxelMetrics voxel_metrics(const Scores& scores, const Targets& targets, std::int64_t voxels_per_grid,
                           double threshold) {
  const std::size_t n = static_cast<std::size_t>(scores.size());
  metrics_detail::check_sizes("voxel_metrics", n, static_cast<std::size_t>(targets.size()));
  VG_CHECK(voxels_per_grid > 0 && n % static_cast<std::size_t>(voxels_per_grid) == 0,
           "voxel_metrics: " << n << " values do not split into grids of " << voxels_per_grid << " voxels");
  const std::size_t per = static_cast<std::size_t>(voxels_per_grid);
  std::vector<BinaryCounts> grids(n / per);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(scores[i]);
    metrics_detail::check_score("voxel_metrics", s, i);
    grids[i / per].add(s >= threshold,
                       metrics_detail::label_value("voxel_metrics", static_cast<double>(targets[i]), i));
  }
  return metrics_detail::finish_voxel_metrics(grids);
}

}  // namespace voxgrasp
