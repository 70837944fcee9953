// Pictures of a grasp: the hand's collision shapes and the object mesh in three orthographic views
// of the world (front x–z, side y–z, top x–y), one row at the preshape and one after closing,
// with the contacts marked. OpenCV stays inside the .cpp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/hand/hand_model.h"
#include "data/sim/grasp_quality.h"

namespace voxgrasp {

struct GraspPictureOptions {
  int view_size = 360;   // pixels per square view
  double margin = 0.03;  // metres around the hand and object
  std::string title;     // drawn in the corner (e.g. the verdict)
};

// Writes a PNG at `path`. world_from_mesh: true mesh pose; world_from_palm: palm pose; joints
// [J] at the preshape and after closing; contacts in the mesh frame. Throws naming the path if
// the file cannot be written.
void write_grasp_png(const std::string& path, const HandModel& hand, const TriangleMesh& mesh,
                     const Eigen::Isometry3d& world_from_mesh, const Eigen::Isometry3d& world_from_palm,
                     const Eigen::VectorXd& preshape_joints, const Eigen::VectorXd& final_joints,
                     const std::vector<GraspContact>& contacts, const GraspPictureOptions& options = {});

}  // namespace voxgrasp
