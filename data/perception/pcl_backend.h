// PCL's implementations of the perception steps (table plane, Euclidean clusters, statistical
// outlier removal) behind Eigen types. data/perception/pcl_backend.cpp is the only file of the project that
// includes PCL headers; perception.cpp picks these or our own (data/perception/point_clusters.h, its RANSAC)
// by PerceptionOptions::plane_method / cluster_method.
//
// Points are converted to float (pcl::PointXYZ); distances are compared in float, as PCL does.
// Every function refuses (voxgrasp::Error) in a build whose Eigen alignment differs from Debian's
// PCL (EIGEN_MAX_ALIGN_BYTES > 16): mixing the two corrupts the heap (see CMakeLists.txt).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace voxgrasp::pcl_backend {

// pcl::SACSegmentation with SAC_RANSAC and setOptimizeCoefficients(true): SACMODEL_PLANE, or
// SACMODEL_PERPENDICULAR_PLANE with the normal within `eps_angle_rad` of `*up` when `up` is given.
// `distance` is the inlier threshold (metres), `max_iterations` RANSAC's limit. Writes the unit
// normal and offset (n·p + d = 0, same frame as the points) and returns the inlier count (0 when
// PCL found no model).
int fit_plane(const std::vector<Eigen::Vector3d>& points, double distance, int max_iterations,
              const Eigen::Vector3d* up, double eps_angle_rad, Eigen::Vector3d* normal, double* offset);

// pcl::EuclideanClusterExtraction over a pcl::search::KdTree (FLANN, exact): clusters of points
// linked by distances below `tolerance` (metres), keeping those with min_size..max_size points.
// Returned in the order of voxgrasp::euclidean_clusters (largest first, ties: lowest first index;
// indices ascending), so the two are interchangeable.
std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector3d>& points, double tolerance,
                                                 int min_size, int max_size);

// pcl::StatisticalOutlierRemoval (mean distance to the k nearest neighbours; limit mean +
// stddev_mul·σ): indices (ascending) of the points it keeps. Fewer than k + 1 points: all are kept
// (PCL would read past its neighbour lists there), as voxgrasp::statistical_inliers does.
std::vector<int> statistical_inliers(const std::vector<Eigen::Vector3d>& points, int k, double stddev_mul);

}  // namespace voxgrasp::pcl_backend
