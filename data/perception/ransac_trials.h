// How many trials a three-point plane RANSAC still needs: with `inliers` of `n` points on the best
// plane so far, the trials after which a sample of three inliers has been drawn with 99%
// confidence, log(0.01) / log(1 - w³) with w = inliers / n (0 when every point is an inlier).
#pragma once

#include <algorithm>
#include <cmath>

namespace voxgrasp {

inline double ransac_trials_needed(int inliers, int n) {
  const double w = static_cast<double>(inliers) / n;
  const double p_good = w * w * w;
  return p_good >= 1.0 ? 0.0 : std::log(0.01) / std::log(std::max(1e-12, 1.0 - p_good));
}

}  // namespace voxgrasp
