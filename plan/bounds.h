// Box bounds of the grasp vector θ for MAP inference (DESIGN.md "Inference"): the preshape joints
// within the hand YAML's preshape ranges, the palm's roll, pitch, yaw within [−π, π], and the palm
// position (object frame, metres) within the object's box [−size/2, size/2] grown by a margin, and
// not below the table top.
//
//   GraspBounds b = planning_bounds(hand, size, BoundsOptions{});
//   GraspBounds u = intersect(b, box_around(theta0, 0.05, 0.05 * M_PI));   // uniform prior
//   Eigen::VectorXd inside = b.clamp(theta);
#pragma once

#include <Eigen/Core>
#include <string>

#include "data/hand/hand_model.h"

namespace voxgrasp {

struct BoundsOptions {
  // Metres added on each side of the object's half extent for the palm position (the palm link
  // origin sits behind the palm surface and stands off the object).
  double position_margin = 0.12;
  // Keep the palm origin at or above the table top (z >= −size_z/2 in the object frame).
  bool palm_above_table = true;
  bool IsValid(std::string* why) const;
};

// lower <= θ <= upper, both [D].
struct GraspBounds {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;

  int dims() const { return static_cast<int>(lower.size()); }
  // Whether every entry lies within [lower − tol, upper + tol].
  bool contains(const Eigen::VectorXd& theta, double tol = 0.0) const;
  // θ projected into the box.
  Eigen::VectorXd clamp(const Eigen::VectorXd& theta) const;
  // "x in [a, b], ..." for messages.
  std::string str() const;
};

// The planning box for an object of extent `size` (metres, object frame). Throws for a
// non-positive size entry or invalid options.
GraspBounds planning_bounds(const HandModel& hand, const Eigen::Vector3d& size, const BoundsOptions& options = {});
// center ± position_delta on θ[0..2] (metres), ± angle_delta on every other entry (radians).
GraspBounds box_around(const Eigen::VectorXd& center, double position_delta, double angle_delta);
// Entrywise intersection; an empty intersection on an entry collapses to the point of `a` nearest
// to `b` (so the result is always a valid box).
GraspBounds intersect(const GraspBounds& a, const GraspBounds& b);

}  // namespace voxgrasp
