// Pinhole depth camera with OpenCV axes (x right, y down, z forward), its optional pose in the
// world, and YAML in the ROS camera_info layout.
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace voxgrasp {

// Intrinsics in pixels. Defaults: a Kinect v2 depth camera (512x424, f ~ 365 px). Pixel (u, v)
// has its centre at integer coordinates (OpenCV convention): u = fx * x / z + cx.
struct CameraIntrinsics {
  int width = 512, height = 424;
  double fx = 365.0, fy = 365.0, cx = 256.0, cy = 212.0;

  bool IsValid(std::string* why) const;
  void validate() const;  // throws voxgrasp::Error with the reason
};

struct Camera {
  CameraIntrinsics intrinsics;
  // Camera pose: maps camera-frame points (metres) to world-frame points (z up, table at z = 0).
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  bool has_pose = false;  // false when the YAML had no world_from_camera
};

// Reads the ROS camera_info layout:
//   image_width: 512
//   image_height: 424
//   camera_matrix: {rows: 3, cols: 3, data: [fx, 0, cx, 0, fy, cy, 0, 0, 1]}
//   distortion_model: plumb_bob                     (optional; distortion is ignored)
//   distortion_coefficients: {rows: 1, cols: 5, data: [...]}   (optional)
//   world_from_camera:                               (optional, voxgrasp extension)
//     position: [x, y, z]                            metres, camera origin in the world
//     quaternion_xyzw: [qx, qy, qz, qw]              rotation world_from_camera
// Throws voxgrasp::Error naming the path and the missing or malformed key.
Camera load_camera_yaml(const std::string& path);
// Writes the same layout (plus rectification_matrix and projection_matrix for ROS tools).
void save_camera_yaml(const Camera& camera, const std::string& path);

// Camera-frame point (metres) of pixel (u, v) at z-depth `depth` (metres, along the optical axis).
Eigen::Vector3d backproject(const CameraIntrinsics& intrinsics, double u, double v, double depth);
// Pixel coordinates (u, v) of a camera-frame point with z > 0.
Eigen::Vector2d project(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& point_camera);

// A camera at `eye` looking at `target` (world, metres) with the image's "up" towards `up`
// (world z by default). Returns world_from_camera with OpenCV axes (z towards target, y down).
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace voxgrasp
