// The planned hand drawn over the depth image from the camera's view (PNG). OpenCV stays in the .cpp.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "data/hand/hand_model.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"

namespace voxgrasp {

// Writes an 8-bit colour PNG: the depth image as a grey ramp (black = no reading), the object's
// points (camera frame, metres) in green, and every hand collision shape at camera_from_palm with
// joints [J] (boxes as filled projected hulls, spheres as discs), outlined, with `title` in the
// corner. Throws naming the path if it cannot be written.
void write_plan_png(const std::string& path, const DepthImage& depth, const CameraIntrinsics& intrinsics,
                    const HandModel& hand, const Eigen::Isometry3d& camera_from_palm, const Eigen::VectorXd& joints,
                    const std::vector<Eigen::Vector3d>& object_points, const std::string& title = "");

// One tile of a plan montage: a plan drawn as write_plan_png draws it.
struct PlanTile {
  DepthImage depth;  // metres, 0 = no reading
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d camera_from_palm = Eigen::Isometry3d::Identity();
  Eigen::VectorXd joints;                      // [J]
  std::vector<Eigen::Vector3d> object_points;  // camera frame, metres
  std::string label;                           // under the tile: "box_0003 pose 1: held"
  bool held = false;                           // the frame: green when held, red otherwise
};

// Writes one PNG of `tiles` in rows of `columns`, each scaled to `tile_width` pixels wide and
// framed by its outcome, with `title` above them and a legend of the frame colours. Throws naming
// the path if it cannot be written, or when there are no tiles.
void write_plan_montage_png(const std::string& path, const HandModel& hand, const std::vector<PlanTile>& tiles,
                            const std::string& title, int columns = 5, int tile_width = 256);

}  // namespace voxgrasp
