// Object frame from segmented points and the table plane; see object_frame.h for the definition.
#include "data/perception/object_frame.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_set>

#include "core/error.h"

namespace voxgrasp {

bool ObjectFrameOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(resting_tolerance >= 0.0)) os << "resting_tolerance must be >= 0 (got " << resting_tolerance << ")";
  else if (!(min_extent > 0.0)) os << "min_extent must be > 0 (got " << min_extent << ")";
  else if (!(footprint_cell >= 0.0)) os << "footprint_cell must be >= 0 (got " << footprint_cell << ")";
  else if (!(extent_trim >= 0.0 && extent_trim < 0.1))
    os << "extent_trim must be in [0, 0.1) (got " << extent_trim << ")";
  if (why) *why = os.str();
  return os.str().empty();
}

namespace {

// A unit vector in the plane with normal n (|n| = 1), near `preferred` when that is not parallel.
Eigen::Vector3d in_plane(const Eigen::Vector3d& n, const Eigen::Vector3d& preferred) {
  Eigen::Vector3d v = preferred - preferred.dot(n) * n;
  if (v.norm() < 1e-6) {
    // Fall back to the camera axis least aligned with n.
    Eigen::Vector3d a = n.cwiseAbs();
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    Eigen::Index i;
    a.minCoeff(&i);
    e[i] = 1.0;
    v = e - e.dot(n) * n;
  }
  return v.normalized();
}

}  // namespace

ObjectFrame compute_object_frame(const std::vector<Eigen::Vector3d>& points, const TablePlane& table,
                                 const ObjectFrameOptions& options) {
  std::string why;
  VG_CHECK(options.IsValid(&why), "object frame: invalid options: " << why);
  VG_CHECK(points.size() >= 3, "object frame: " << points.size() << " points, need at least 3 to find principal axes");
  VG_CHECK(std::abs(table.normal.norm() - 1.0) < 1e-6,
           "object frame: table normal has length " << table.normal.norm() << ", expected 1");

  const Eigen::Vector3d z = table.normal;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());

  // In-plane basis (u, v); projected points, one per footprint cell.
  const Eigen::Vector3d u = in_plane(z, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d v = z.cross(u);
  std::vector<Eigen::Vector2d> footprint;
  footprint.reserve(points.size());
  if (options.footprint_cell > 0.0) {
    const double inv = 1.0 / options.footprint_cell;
    std::unordered_set<std::uint64_t> seen;
    seen.reserve(points.size());
    for (const auto& p : points) {
      const Eigen::Vector3d d = p - centroid;
      const Eigen::Vector2d q(d.dot(u), d.dot(v));
      const auto cell = [&](double c) {
        return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(c * inv)) + (1ll << 31)) & 0xFFFFFFFFull;
      };
      if (seen.insert((cell(q.x()) << 32) | cell(q.y())).second) footprint.push_back(q);
    }
  } else {
    for (const auto& p : points) {
      const Eigen::Vector3d d = p - centroid;
      footprint.emplace_back(d.dot(u), d.dot(v));
    }
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : footprint) mean += q;
  mean /= static_cast<double>(footprint.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& q : footprint) cov += (q - mean) * (q - mean).transpose();
  cov /= static_cast<double>(footprint.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig;
  eig.computeDirect(cov);
  // Eigenvalues ascending: column 1 is the larger variance.
  const Eigen::Vector2d e1 = eig.eigenvectors().col(1);
  Eigen::Vector3d x = (e1.x() * u + e1.y() * v).normalized();

  // Sign: x points away from the camera (the camera is the origin of the points' frame).
  Eigen::Vector3d away = centroid - centroid.dot(z) * z;
  if (away.norm() < 1e-3 * std::max(1.0, centroid.norm())) away = in_plane(z, Eigen::Vector3d::UnitX());
  if (x.dot(away) < 0.0) x = -x;
  const Eigen::Vector3d y = z.cross(x);

  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;

  // Trimmed extents in the frame (x, y, z) anchored at the centroid; along z the coordinate is
  // the height above the table minus the centroid's height.
  const size_t n = points.size();
  std::vector<double> coord[3];
  for (auto& c : coord) c.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = R.transpose() * (points[i] - centroid);
    for (int k = 0; k < 3; ++k) coord[k][i] = a[k];
  }
  const size_t trim = static_cast<size_t>(std::floor(options.extent_trim * static_cast<double>(n)));
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    auto& c = coord[k];
    std::nth_element(c.begin(), c.begin() + trim, c.end());
    lo[k] = c[trim];
    std::nth_element(c.begin(), c.begin() + (n - 1 - trim), c.end());
    hi[k] = c[n - 1 - trim];
  }
  const double min_height = lo.z() + table.height(centroid);  // of the trimmed points
  ObjectFrame frame;
  frame.resting = min_height <= options.resting_tolerance;
  if (frame.resting) lo.z() = -table.height(centroid);  // the bottom is the table plane

  Eigen::Vector3d size = hi - lo;
  Eigen::Vector3d mid = 0.5 * (hi + lo);
  for (int k = 0; k < 3; ++k) {
    if (size[k] < options.min_extent) size[k] = options.min_extent;
  }

  frame.camera_from_object.linear() = R;
  frame.camera_from_object.translation() = centroid + R * mid;
  frame.size = size;
  frame.centroid = centroid;
  frame.principal_variances = Eigen::Vector2d(eig.eigenvalues()[1], eig.eigenvalues()[0]);
  return frame;
}

std::vector<Eigen::Vector3d> transform_points(const Eigen::Isometry3d& transform,
                                              const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(transform * p);
  return out;
}

}  // namespace voxgrasp
