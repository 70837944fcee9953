// Flying-pixel and speckle filters of real depth images; see depth_filters.h.
#include "data/perception/depth_filters.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace voxgrasp {

bool DepthFilterOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(flying_pixel_ratio >= 0.0)) os << "flying_pixel_ratio must be >= 0 (got " << flying_pixel_ratio << ")";
  else if (speckle_max_pixels < 0) os << "speckle_max_pixels must be >= 0 (got " << speckle_max_pixels << ")";
  else if (!(speckle_step_ratio > 0.0)) os << "speckle_step_ratio must be > 0 (got " << speckle_step_ratio << ")";
  if (why) *why = os.str();
  return os.str().empty();
}

namespace {

// True when z differs from both a and b (readings) by more than t.
inline bool off_both(float z, float a, float b, float t) {
  return a > 0.0f && b > 0.0f && std::abs(z - a) > t && std::abs(z - b) > t;
}

}  // namespace

DepthFilterStats filter_depth(const DepthView& in, DepthImage& out, const DepthFilterOptions& o) {
  std::string why;
  VG_CHECK(o.IsValid(&why), "depth filters: " << why);
  const int w = in.width, h = in.height;
  out = DepthImage(w, h);
  DepthFilterStats stats;
  // Flying pixels, judged on the input (so that removing one does not expose its neighbour).
  const float ratio = static_cast<float>(o.flying_pixel_ratio);
  int flying = 0;
#pragma omp parallel for schedule(static) reduction(+ : flying)
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float z = in.at(u, v);
      if (!(z > 0.0f)) continue;
      if (ratio > 0.0f && u > 0 && v > 0 && u + 1 < w && v + 1 < h) {
        const float t = ratio * z;
        if (off_both(z, in.at(u - 1, v), in.at(u + 1, v), t) || off_both(z, in.at(u, v - 1), in.at(u, v + 1), t)) {
          ++flying;
          continue;
        }
      }
      out.at(u, v) = z;
    }
  }
  stats.flying_pixels = flying;
  if (o.speckle_max_pixels == 0) return stats;
  // Speckle: flood fill of 4-connected regions; small ones are cleared.
  thread_local std::vector<char> seen;  // kept between calls (page faults)
  thread_local std::vector<int> stack, members;
  seen.assign(static_cast<size_t>(w) * h, 0);
  const float step = static_cast<float>(o.speckle_step_ratio);
  for (int start = 0; start < w * h; ++start) {
    if (seen[static_cast<size_t>(start)] || !(out.depth[static_cast<size_t>(start)] > 0.0f)) continue;
    members.clear();
    stack.assign(1, start);
    seen[static_cast<size_t>(start)] = 1;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      members.push_back(p);
      const int u = p % w, v = p / w;
      const float z = out.depth[static_cast<size_t>(p)];
      const float t = step * z;
      const int nb[4] = {u > 0 ? p - 1 : -1, u + 1 < w ? p + 1 : -1, v > 0 ? p - w : -1, v + 1 < h ? p + w : -1};
      for (int q : nb) {
        if (q < 0 || seen[static_cast<size_t>(q)]) continue;
        const float zq = out.depth[static_cast<size_t>(q)];
        if (zq > 0.0f && std::abs(zq - z) <= t) {
          seen[static_cast<size_t>(q)] = 1;
          stack.push_back(q);
        }
      }
    }
    if (static_cast<int>(members.size()) <= o.speckle_max_pixels) {
      for (int p : members) out.depth[static_cast<size_t>(p)] = 0.0f;
      stats.speckle_pixels += static_cast<int>(members.size());
    }
  }
  return stats;
}

}  // namespace voxgrasp
