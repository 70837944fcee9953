// Organized point clouds (PCD files, as PCL's grabbers and ROS write them) as a depth image and
// the pinhole intrinsics fitted to the points, for planning from a cloud instead of a depth image.
// Own reader and writer of PCD v0.7 (ascii and binary data; binary_compressed is refused naming a
// conversion), Eigen only.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "data/render/camera.h"
#include "data/render/depth_image.h"

namespace voxgrasp {

struct OrganizedCloud {
  DepthImage depth;             // z of each point (metres), 0 where the point is NaN / z <= 0
  CameraIntrinsics intrinsics;  // fitted (fit_intrinsics) to the points
  double rms_px = 0.0;          // reprojection error of the fit, pixels
  int points = 0;               // finite points with z > 0
};

// Reads an organized PCD (fields x, y, z in metres, camera frame with OpenCV axes; NaN = no
// reading; height = image rows, width = columns; other fields are skipped) and fits the
// intrinsics. Throws one line naming the path: missing or malformed file, a cloud that is not
// organized (height 1), fewer than 100 finite points.
OrganizedCloud read_organized_pcd(const std::string& path);

// Pinhole intrinsics of a width x height grid from points (camera frame, z > 0) and their pixel
// indices v * width + u, by least squares on u = fx·x/z + cx and v = fy·y/z + cy. `rms_px`
// (optional) receives the reprojection error. Throws when the points do not determine fx or fy
// (fewer than 2 distinct columns or rows).
CameraIntrinsics fit_intrinsics(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& pixels, int width,
                                int height, double* rms_px = nullptr);

// Writes the depth image's points (backproject with `intrinsics`; NaN where there is no reading)
// as an organized binary PCD, fields x y z. Throws naming the path if it cannot be written.
void write_organized_pcd(const DepthImage& depth, const CameraIntrinsics& intrinsics, const std::string& path);

}  // namespace voxgrasp
