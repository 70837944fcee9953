// The object frame of a segmented object on a table (DESIGN.md "Object frame"), from its points
// and the table plane alone: Eigen only, so tests and the planner can use it without PCL.
//
// Definition (all in the frame the points are given in, usually the camera frame, metres):
//   z      = the table normal, pointing up (away from the table, towards the camera).
//   x      = the first principal axis of the points projected onto the table plane (the in-plane
//            direction of larger variance). The projected points are first reduced to one per
//            `footprint_cell` square, so that the axes follow the object's footprint and not the
//            view-dependent sampling density (a side face seen head-on projects onto a line of
//            many points that would otherwise tilt the axes by several degrees). Its sign is chosen so that x points
//            away from the camera (x · horizontal(centroid) > 0, the camera being at the origin); when the camera looks
//            straight down, so that the horizontal direction is undefined, x · (camera x axis projected onto the plane)
//            > 0 instead.
//   y      = z × x (right-handed).
//   size   = extent of the points along x, y and z, ignoring the `extent_trim` fraction of points at
//            each end of each axis (stray depth-edge pixels would otherwise inflate it). Along z the extent runs from
//            the table plane (height 0) to the highest point when the object rests on the table (its lowest point
//            within `resting_tolerance` of the plane): the hidden bottom is known to be the table.
//            Otherwise (an object held above the table) from the lowest to the highest point.
//   origin = the CENTRE OF THAT BOX (not the plain centroid of the points). DESIGN.md says "centroid
//            of the segmented points"; we keep the centroid for the principal axes but move the
//            origin to the box centre because voxelize_points / voxelize_mesh_solid map the origin
//            to the grid centre and fit the box [-size/2, size/2] into the central 26³ voxels.
//            With this origin the partial view and the full-mesh target (voxelized in the same
//            frame and size) fill the same box and line up; with the centroid of a one-sided view
//            (biased towards the camera) the box would be cut off at the hidden side.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "data/geometry/plane.h"

namespace voxgrasp {

struct ObjectFrameOptions {
  // An object whose lowest point is at most this high above the table rests on it (metres): its
  // z extent starts at the table plane.
  double resting_tolerance = 0.01;
  // Each extent is at least this (metres), so that a flat or single-sided view keeps a finite box.
  double min_extent = 0.002;
  // Square cell (metres) that de-duplicates the projected points before the principal axes are
  // computed; 0 = plain PCA of all points.
  double footprint_cell = 0.003;
  // Fraction of points ignored at each end of each axis when measuring the extents, in [0, 0.1).
  double extent_trim = 0.002;

  bool IsValid(std::string* why) const;
};

struct ObjectFrame {
  // Pose of the object frame in the points' frame (camera frame for perception), metres.
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
  // Extent along the object's x, y, z (metres); the box [-size/2, size/2] holds the points.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  // Centroid of the points (same frame as the points).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  // Variances of the projected points along x and y (m²), x's ≥ y's.
  Eigen::Vector2d principal_variances = Eigen::Vector2d::Zero();
  // True when the z extent was taken from the table plane (the object rests on the table).
  bool resting = false;
};

// The object frame of `points` (at least 3, same frame as `table`). Throws voxgrasp::Error for too
// few points, a non-unit table normal or invalid options.
ObjectFrame compute_object_frame(const std::vector<Eigen::Vector3d>& points, const TablePlane& table,
                                 const ObjectFrameOptions& options = {});

// `transform` applied to every point (e.g. object_from_camera to get points in the object frame).
std::vector<Eigen::Vector3d> transform_points(const Eigen::Isometry3d& transform,
                                              const std::vector<Eigen::Vector3d>& points);

}  // namespace voxgrasp
