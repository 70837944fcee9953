// Random synthetic scenes: an object resting on the table (z = 0, world z up) seen by a camera
// looking down at it from a random distance, elevation and azimuth.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/random.h"
#include "data/geometry/mesh.h"
#include "data/render/camera.h"

namespace voxgrasp {

// A stable resting pose of a rigid object on a horizontal plane: the object lies on one face of
// its convex hull (merged coplanar hull triangles) whose polygon contains the projection of the
// centre of mass.
struct RestingPose {
  Eigen::Isometry3d table_from_object;  // puts the face on z = 0, outward face normal = -z, COM at x = y = 0
  Eigen::Vector3d face_normal_object;   // outward unit normal of the face, object frame
  double probability =
      0.0;  // quasi-static: solid angle of the face seen from the COM / 4 pi, renormalised over stable faces
  double margin = 0.0;  // metres: distance from the COM projection to the face polygon's boundary
};

// Stable resting poses, most probable first. Computes the convex hull of the vertices (own
// incremental hull), merges hull triangles whose normals agree within `merge_angle_deg` and
// whose planes agree within 1 mm, and keeps the faces whose polygon contains the COM projection
// with at least `min_margin` metres to spare. Never empty for a mesh with volume: if no face
// qualifies (numerically), the face with the largest margin is returned.
std::vector<RestingPose> compute_resting_poses(const TriangleMesh& mesh, double merge_angle_deg = 3.0,
                                               double min_margin = 0.0);

struct Scene {
  Camera camera;  // intrinsics + world_from_camera (has_pose = true)
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();  // true mesh pose, metres
  int resting_pose = -1;  // index into SceneSampler::resting_poses(), -1 = random orientation
};

struct SceneSamplerOptions {
  CameraIntrinsics intrinsics;
  double camera_distance_min = 0.55, camera_distance_max = 0.9;  // metres, eye to look-at point
  double elevation_min_deg = 30.0, elevation_max_deg = 75.0;     // above the table plane
  double azimuth_min_deg = -180.0, azimuth_max_deg = 180.0;      // about world z
  double look_at_jitter = 0.02;  // metres, uniform per axis, added to the object's centre
  double object_yaw_min_deg = -180.0, object_yaw_max_deg = 180.0;
  double table_x_min = -0.1, table_x_max = 0.1;  // metres, object position on the table
  double table_y_min = -0.1, table_y_max = 0.1;
  // Reconstruction data: a uniformly random orientation instead of a stable resting pose; the
  // object is then lowered until its lowest vertex touches the table.
  bool random_orientation = false;
  bool IsValid(std::string* why) const;
  void validate() const;
};

// Samples scenes for one mesh (resting poses computed once in the constructor).
class SceneSampler {
 public:
  explicit SceneSampler(const TriangleMesh& mesh, const SceneSamplerOptions& options = {});
  Scene sample(Rng& rng) const;
  const std::vector<RestingPose>& resting_poses() const { return poses_; }
  const SceneSamplerOptions& options() const { return options_; }

 private:
  SceneSamplerOptions options_;
  std::vector<Eigen::Vector3d> vertices_;  // mesh vertices (object frame) for lowering
  Eigen::Vector3d com_;
  std::vector<RestingPose> poses_;
  std::vector<double> cumulative_;
};

// Writes / reads scene.yaml: mesh path, world_from_object {position: [x,y,z],
// quaternion_xyzw: [qx,qy,qz,qw]}, resting_pose, seed. Camera goes to camera.yaml separately.
struct SceneFile {
  std::string mesh;  // mesh path (or "primitive:<kind>" with a seed)
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  int resting_pose = -1;
  long long seed = 0;
};
void save_scene_yaml(const SceneFile& scene, const std::string& path);
SceneFile load_scene_yaml(const std::string& path);  // throws naming a missing key

}  // namespace voxgrasp
