// A plane in 3-D, the supporting table's in perception, collision and planning (Eigen only).
#pragma once

#include <Eigen/Core>

namespace voxgrasp {

// A plane {p : normal · p + offset = 0}; `normal` is a unit vector pointing up, out of the table,
// to the side of the camera (in the camera frame: offset > 0, the camera origin lies above it).
struct TablePlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  // Signed height of p above the plane (metres; negative below).
  double height(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
};

}  // namespace voxgrasp
