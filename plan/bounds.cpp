// Planning bounds of the grasp vector.
#include "plan/bounds.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

bool BoundsOptions::IsValid(std::string* why) const {
  if (!(position_margin >= 0.0) || !std::isfinite(position_margin)) {
    if (why) *why = "bounds: position_margin is " + std::to_string(position_margin) + ", expected >= 0";
    return false;
  }
  return true;
}

bool GraspBounds::contains(const Eigen::VectorXd& theta, double tol) const {
  if (theta.size() != lower.size()) return false;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    if (!(theta[i] >= lower[i] - tol && theta[i] <= upper[i] + tol)) return false;
  }
  return true;
}

Eigen::VectorXd GraspBounds::clamp(const Eigen::VectorXd& theta) const {
  VG_CHECK(theta.size() == lower.size(), "bounds: theta has " << theta.size() << " values, expected " << lower.size());
  return theta.cwiseMax(lower).cwiseMin(upper);
}

std::string GraspBounds::str() const {
  std::ostringstream os;
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    os << (i ? ", " : "") << "[" << lower[i] << ", " << upper[i] << "]";
  }
  return os.str();
}

GraspBounds planning_bounds(const HandModel& hand, const Eigen::Vector3d& size, const BoundsOptions& options) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  VG_CHECK(size.minCoeff() > 0.0 && size.allFinite(),
           "bounds: object size is [" << size.transpose() << "] m, expected positive extents");
  const int d = hand.grasp_dims();
  GraspBounds b;
  b.lower.resize(d);
  b.upper.resize(d);
  for (int i = 0; i < 3; ++i) {
    b.lower[i] = -0.5 * size[i] - options.position_margin;
    b.upper[i] = 0.5 * size[i] + options.position_margin;
  }
  // The object frame's origin is the centre of the object's box, which stands on the table, so
  // the table top is at z = −size_z/2: a palm origin below it is a collision for any hand.
  if (options.palm_above_table) b.lower[2] = -0.5 * size[2];
  for (int i = 3; i < 6; ++i) {
    b.lower[i] = -M_PI;
    b.upper[i] = M_PI;
  }
  for (int k = 0; k < hand.num_preshape(); ++k) {
    b.lower[6 + k] = hand.preshape()[static_cast<size_t>(k)].lower;
    b.upper[6 + k] = hand.preshape()[static_cast<size_t>(k)].upper;
  }
  return b;
}

GraspBounds box_around(const Eigen::VectorXd& center, double position_delta, double angle_delta) {
  VG_CHECK(center.size() >= 3, "bounds: center has " << center.size() << " values, expected >= 3");
  VG_CHECK(position_delta >= 0.0 && angle_delta >= 0.0,
           "bounds: deltas " << position_delta << ", " << angle_delta << ", expected >= 0");
  GraspBounds b;
  b.lower = center;
  b.upper = center;
  for (Eigen::Index i = 0; i < center.size(); ++i) {
    const double delta = i < 3 ? position_delta : angle_delta;
    b.lower[i] -= delta;
    b.upper[i] += delta;
  }
  return b;
}

GraspBounds intersect(const GraspBounds& a, const GraspBounds& b) {
  VG_CHECK(a.dims() == b.dims(), "bounds: intersecting boxes of " << a.dims() << " and " << b.dims() << " dims");
  GraspBounds r;
  r.lower = a.lower.cwiseMax(b.lower);
  r.upper = a.upper.cwiseMin(b.upper);
  for (int i = 0; i < r.dims(); ++i) {
    if (r.lower[i] > r.upper[i]) {
      const double p = b.lower[i] > a.upper[i] ? a.upper[i] : a.lower[i];
      r.lower[i] = r.upper[i] = p;
    }
  }
  return r;
}

}  // namespace voxgrasp
