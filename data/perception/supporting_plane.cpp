// Sequential RANSAC candidates and the supporting-plane rule; see supporting_plane.h.
#include "data/perception/supporting_plane.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/random.h"
#include "data/perception/ransac_trials.h"

namespace voxgrasp {

bool SupportingPlaneOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (stride < 1) os << "stride must be >= 1 (got " << stride << ")";
  else if (max_planes < 1) os << "max_planes must be >= 1 (got " << max_planes << ")";
  else if (!(min_fraction > 0.0 && min_fraction <= 1.0))
    os << "min_fraction must be in (0, 1] (got " << min_fraction << ")";
  else if (iterations < 1) os << "iterations must be >= 1 (got " << iterations << ")";
  else if (!(inlier_distance > 0.0)) os << "inlier_distance must be > 0 (got " << inlier_distance << ")";
  else if (!(quantisation >= 0.0)) os << "quantisation must be >= 0 (got " << quantisation << ")";
  else if (!(min_upness > -1.0 && min_upness < 1.0)) os << "min_upness must be in (-1, 1) (got " << min_upness << ")";
  else if (!(max_tilt_deg > 0.0 && max_tilt_deg < 90.0))
    os << "max_tilt_deg must be in (0, 90) (got " << max_tilt_deg << ")";
  else if (!(max_distance > 0.0)) os << "max_distance must be > 0 (got " << max_distance << ")";
  else if (!(parallel_deg >= 0.0 && parallel_deg < 90.0))
    os << "parallel_deg must be in [0, 90) (got " << parallel_deg << ")";
  if (why) *why = os.str();
  return os.str().empty();
}

namespace {

struct Sample {
  Eigen::Vector3d p;
  double threshold;
};

bool inlier(const Eigen::Vector3d& n, double d, const Sample& s) { return std::abs(n.dot(s.p) + d) <= s.threshold; }

// Least-squares plane (smallest principal axis) of the inliers of (n, d); false when < 3.
bool refine(const std::vector<Sample>& pts, const std::vector<int>& active, Eigen::Vector3d* n, double* d) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int count = 0;
  for (int i : active)
    if (inlier(*n, *d, pts[static_cast<size_t>(i)])) mean += pts[static_cast<size_t>(i)].p, ++count;
  if (count < 3) return false;
  mean /= count;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : active) {
    const Sample& s = pts[static_cast<size_t>(i)];
    if (inlier(*n, *d, s)) cov += (s.p - mean) * (s.p - mean).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  Eigen::Vector3d m = eig.eigenvectors().col(0).normalized();
  if (m.dot(*n) < 0) m = -m;
  *n = m;
  *d = -m.dot(mean);
  return true;
}

// Best plane among `active` (indices into pts); returns its inlier count.
int ransac(const std::vector<Sample>& pts, const std::vector<int>& active, int iterations, Rng& rng,
           Eigen::Vector3d* best_n, double* best_d) {
  const int n = static_cast<int>(active.size());
  if (n < 3) return 0;
  int best = 0;
  double needed = iterations;
  for (int it = 0; it < iterations && it < needed; ++it) {
    const Eigen::Vector3d& a = pts[static_cast<size_t>(active[static_cast<size_t>(rng.integer(0, n - 1))])].p;
    const Eigen::Vector3d& b = pts[static_cast<size_t>(active[static_cast<size_t>(rng.integer(0, n - 1))])].p;
    const Eigen::Vector3d& c = pts[static_cast<size_t>(active[static_cast<size_t>(rng.integer(0, n - 1))])].p;
    Eigen::Vector3d m = (b - a).cross(c - a);
    const double len = m.norm();
    if (len < 1e-9) continue;
    m /= len;
    const double d = -m.dot(a);
    int count = 0;
    for (int i : active) count += inlier(m, d, pts[static_cast<size_t>(i)]);
    if (count > best) {
      best = count;
      *best_n = m;
      *best_d = d;
      needed = ransac_trials_needed(count, n);
    }
  }
  if (best < 3) return best;
  for (int pass = 0; pass < 2; ++pass)
    if (!refine(pts, active, best_n, best_d)) break;
  best = 0;
  for (int i : active) best += inlier(*best_n, *best_d, pts[static_cast<size_t>(i)]);
  return best;
}

}  // namespace

SupportingPlane find_supporting_plane(const std::vector<Eigen::Vector3d>& samples, const Eigen::Vector3d* up,
                                      const SupportingPlaneOptions& o) {
  std::string why;
  VG_CHECK(o.IsValid(&why), "supporting plane options: " << why);
  SupportingPlane out;
  out.samples = static_cast<int>(samples.size());
  VG_CHECK(samples.size() >= 3,
           "perception: only " << samples.size() << " depth readings to fit the supporting plane, need at least 3");
  std::vector<Sample> pts(samples.size());
  std::vector<int> active(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    pts[i] = {samples[i], plane_threshold(o, samples[i].z())};
    active[i] = static_cast<int>(i);
  }
  const int needed = std::max(3, static_cast<int>(std::ceil(o.min_fraction * samples.size())));
  const Eigen::Vector3d image_up(0, -1, 0);
  const Eigen::Vector3d up_dir = up ? up->normalized() : image_up;
  const double min_up = up ? std::cos(o.max_tilt_deg * M_PI / 180.0) : o.min_upness;
  Rng rng(12345);
  for (int k = 0; k < o.max_planes; ++k) {
    Eigen::Vector3d n;
    double d = 0.0;
    const int count = ransac(pts, active, o.iterations, rng, &n, &d);
    if (count < needed) break;
    if (d < 0.0) {  // the camera (origin) on the positive side: normal towards it
      n = -n;
      d = -d;
    }
    PlaneCandidate c;
    c.plane.normal = n;
    c.plane.offset = d;
    c.inliers = count;
    c.upness = n.dot(up_dir);
    std::ostringstream reason;
    reason.precision(3);
    if (c.upness < min_up)
      reason << "not facing up (n·up " << c.upness << " < " << min_up << (up ? ", camera pose" : ", image up") << ")";
    else if (d > o.max_distance) reason << "out of reach (" << d << " m from the camera > " << o.max_distance << ")";
    c.rejected = reason.str();
    out.candidates.push_back(c);
    std::vector<int> rest;
    rest.reserve(active.size());
    for (int i : active)
      if (!inlier(n, d, pts[static_cast<size_t>(i)])) rest.push_back(i);
    active.swap(rest);
  }
  // Rule 3: among the kept, the levels parallel to the most upward one; the nearest of those.
  int most_up = -1;
  for (size_t i = 0; i < out.candidates.size(); ++i)
    if (out.candidates[i].rejected.empty() &&
        (most_up < 0 || out.candidates[i].upness > out.candidates[static_cast<size_t>(most_up)].upness))
      most_up = static_cast<int>(i);
  if (most_up < 0) {
    std::ostringstream os;
    os << "perception: no supporting plane (" << out.candidates.size() << " plane"
       << (out.candidates.size() == 1 ? "" : "s") << " with at least " << needed << " of " << samples.size()
       << " sampled readings";
    for (size_t i = 0; i < out.candidates.size(); ++i)
      os << (i ? "; " : ": ") << "plane " << i << " (" << out.candidates[i].inliers << " inliers) "
         << out.candidates[i].rejected;
    os << ")";
    VG_FAIL(os.str());
  }
  const Eigen::Vector3d n_up = out.candidates[static_cast<size_t>(most_up)].plane.normal;
  const double cos_par = std::cos(o.parallel_deg * M_PI / 180.0);
  int chosen = most_up;
  for (size_t i = 0; i < out.candidates.size(); ++i) {
    const PlaneCandidate& c = out.candidates[i];
    if (!c.rejected.empty() || c.plane.normal.dot(n_up) < cos_par) continue;
    if (c.plane.offset < out.candidates[static_cast<size_t>(chosen)].plane.offset) chosen = static_cast<int>(i);
  }
  out.chosen = chosen;
  out.plane = out.candidates[static_cast<size_t>(chosen)].plane;
  return out;
}

}  // namespace voxgrasp
