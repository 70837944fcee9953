// Perception of one object on a table from one depth image: back-projection, RANSAC table plane,
// points above it, Euclidean clusters, statistical outlier removal, the object cluster, its frame
// (data/perception/object_frame.h) and its 32³ partial voxel grid. The very same code serves training-data
// generation (datagen) and planning from a user's real depth image. PCL is called through
// data/perception/pcl_backend.h (the only .cpp with PCL headers).
//
// Which code runs by default, and why (docs/perception.md has the numbers and commands):
//   - table plane: PCL's SACSegmentation (plane_method kPcl). It passed the perception tests and
//     an ASan+UBSan run with 300 parallel calls on 2 threads and 200 on 4 threads on varied noisy
//     renders (clean), gives bitwise the same results serial and parallel, and costs what our
//     RANSAC costs (BM_PerceiveMethods: 6.1-8.3 vs 5.8-8.0 ms CPU per image, shared machine);
//   - clusters and outlier removal: ours (cluster_method kGrid, data/perception/point_clusters.h, a hash
//     grid with PCL's semantics). PCL's EuclideanClusterExtraction + StatisticalOutlierRemoval
//     (exactly kGrid's points on every test scene) pass ASan too, but their FLANN kd-tree makes a
//     call take 26-33 ms instead of 6-9 ms (target 10 ms).
//
// Steps of perceive():
//   1. validate: depth size = camera size, no NaN/inf/negative values, at least one reading;
//   2. back-project the pixels with min_depth <= z <= max_depth (camera frame, metres);
//   3. table: RANSAC plane on every plane_stride-th pixel in u and v, with least-squares
//      refinement on the inliers. When the camera pose is known (camera.has_pose) and
//      use_camera_pose is set, the normal is constrained to within table_max_tilt_deg of world z
//      (PCL's SACMODEL_PERPENDICULAR_PLANE). The normal is flipped to point up, towards the camera.
//      plane_method kPcl (default) calls PCL's SACSegmentation (fixed seed 12345, one
//      least-squares refinement); kRansac is our implementation of PCL's model (fixed seed,
//      adaptive 99% stopping, two refinements). PCL needs our Eigen alignment to match Debian's
//      PCL (16 bytes; the build sets EIGEN_MAX_ALIGN_BYTES=16, see CMakeLists.txt — a build that
//      does not refuses every 'pcl' method with an Error);
//   4. the points higher than above_table_margin and lower than max_object_height above it,
//      optionally within workspace_radius (horizontally) of where the optical axis meets the table;
//   5. voxel-grid downsampling (voxel_leaf) of those, exact Euclidean clustering (cluster_tolerance,
//      min/max_cluster_size, counted in downsampled points), choice of the object cluster:
//      kLargest = most points, kNearestCenter = centroid projecting nearest the image centre;
//   6. statistical outlier removal (outlier_mean_k neighbours, outlier_stddev; PCL's rule) on that
//      cluster; steps 5 and 6 by cluster_method (kGrid default, kPcl);
//   7. the object's points: every full-resolution point above the table whose downsampling leaf is
//      in the cleaned cluster (so the partial grid keeps the sensor's full density); its frame.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

#include "data/geometry/voxel_grid.h"
#include "data/perception/object_frame.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"

namespace voxgrasp {

enum class PlaneMethod { kRansac, kPcl };
const char* plane_method_name(PlaneMethod m);                   // "ransac", "pcl"
PlaneMethod plane_method_from_string(const std::string& name);  // throws listing the names

// Who clusters and removes outliers (steps 5 and 6): kGrid = ours (data/perception/point_clusters.h, hash
// grid), kPcl = pcl::EuclideanClusterExtraction + pcl::StatisticalOutlierRemoval (kd-tree).
enum class ClusterMethod { kGrid, kPcl };
const char* cluster_method_name(ClusterMethod m);                   // "grid", "pcl"
ClusterMethod cluster_method_from_string(const std::string& name);  // throws listing the names

enum class ClusterChoice { kLargest, kNearestCenter };
const char* cluster_choice_name(ClusterChoice c);                   // "largest", "nearest_center"
ClusterChoice cluster_choice_from_string(const std::string& name);  // throws listing the names

struct PerceptionOptions {
  double min_depth = 0.2;  // metres: nearer readings are ignored
  double max_depth = 3.0;  // metres: farther readings are ignored
  // Table plane (RANSAC).
  PlaneMethod plane_method = PlaneMethod::kPcl;  // PCL's SACSegmentation (see the top comment)
  int plane_stride = 4;                          // every n-th pixel in u and v feeds the plane fit
  double ransac_distance = 0.006;                // metres: inlier distance to the plane
  int ransac_iterations = 500;                   // at most (RANSAC stops earlier at 99% confidence)
  double min_table_fraction = 0.1;               // of the sampled points must be plane inliers
  bool use_camera_pose = true;                   // constrain the normal to world z when the pose is known
  double table_max_tilt_deg = 15.0;              // with a known pose: allowed angle of the normal to world z
  // Points above the table.
  double above_table_margin = 0.006;  // metres: points lower than this count as table
  double max_object_height = 0.6;     // metres: points higher than this are ignored
  double workspace_radius = 0.0;      // metres, horizontal, around the optical axis' table point; 0 = unlimited
  // Clustering.
  double voxel_leaf = 0.004;                            // metres: downsampling leaf before clustering; 0 = none
  double cluster_tolerance = 0.015;                     // metres: Euclidean clustering distance
  int min_cluster_size = 30;                            // downsampled points
  int max_cluster_size = 1000000;                       // downsampled points
  ClusterMethod cluster_method = ClusterMethod::kGrid;  // and outlier removal; PCL's: ~20 ms slower
  ClusterChoice choice = ClusterChoice::kLargest;
  // Statistical outlier removal on the chosen cluster; outlier_mean_k = 0 switches it off.
  int outlier_mean_k = 16;
  double outlier_stddev = 2.5;
  ObjectFrameOptions frame;

  bool IsValid(std::string* why) const;
  void validate() const;  // throws voxgrasp::Error "perception options: ..."
};

// What perceive() found. Points and poses are in the camera frame (OpenCV axes), metres.
struct PerceptionResult {
  TablePlane table;                            // camera frame, normal up (towards the camera)
  std::vector<Eigen::Vector3d> object_points;  // full-resolution object points, camera frame
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // extent along object x, y, z (metres)
  ObjectFrame frame;                               // frame details (centroid, variances, resting)
  // Diagnostics (counts of points).
  int valid_pixels = 0;      // readings within [min_depth, max_depth]
  int plane_samples = 0;     // points given to RANSAC
  int table_inliers = 0;     // of plane_samples
  int above_table = 0;       // full-resolution points above the table (within the workspace)
  int downsampled = 0;       // after the voxel grid
  int clusters = 0;          // clusters of at least min_cluster_size
  int cluster_points = 0;    // downsampled points in the chosen cluster
  int outliers_removed = 0;  // of those, removed as statistical outliers
  double seconds = 0.0;      // wall time of perceive()

  // Object pose in the world frame (needs the camera pose).
  Eigen::Isometry3d world_from_object(const Camera& camera) const {
    return camera.world_from_camera * camera_from_object;
  }
  // The table plane in the object frame (normal up).
  TablePlane table_in_object_frame() const;
  std::string str() const;  // one line for logs
};

// Perceives the object; throws voxgrasp::Error for bad input ("perception: depth image is
// 640x480 but the camera is 512x424", NaN depth, no readings), when no table plane is found, and
// "perception: no object above the table (N points above plane, min cluster size M)".
PerceptionResult perceive(const DepthView& depth, const Camera& camera, const PerceptionOptions& options = {});

// The checks every perception of a depth image starts with: the camera's intrinsics valid, the
// image of the camera's size, finite non-negative depths, at least one reading. Throws
// "perception: ..." naming what is wrong.
void validate_depth_and_camera(const DepthView& depth, const Camera& camera);

// Steps 5 (downsampling only), 6 and 7 for one cluster found elsewhere (scene_perception.h): the
// cluster's full-resolution points above `table` (camera frame, metres) → voxel_leaf leaves →
// statistical outlier removal → the points whose leaf survives → the object frame. The counts
// about the table and clusters are left 0. Throws when fewer than 3 points remain.
PerceptionResult perceive_cluster(const std::vector<Eigen::Vector3d>& points, const TablePlane& table,
                                  const PerceptionOptions& options = {});

// The object's points in its own frame (metres): object_from_camera * object_points.
std::vector<Eigen::Vector3d> object_points_in_object_frame(const PerceptionResult& result);

// The planner-facing path: perceive(), then the partial 32³ grid of the object's points in its
// frame (voxelize_points with the perceived size). `result` (optional) receives the perception.
VoxelGrid perceive_and_voxelize(const DepthView& depth, const Camera& camera, const PerceptionOptions& options = {},
                                PerceptionResult* result = nullptr);

}  // namespace voxgrasp
