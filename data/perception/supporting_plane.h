// The supporting plane of a scene: the plane that objects stand on, not the largest plane (a
// wall, a floor seen beyond a table, a cabinet front can each be larger). Eigen only.
//
// Candidates: sequential RANSAC on every `stride`-th pixel (own code, fixed seed, adaptive stop
// at 99% confidence, two least-squares refinements): the best plane, its inliers removed, the
// next, up to `max_planes`, each with at least `min_fraction` of the samples. A point is an
// inlier within inlier_threshold(z) = inlier_distance + quantisation · z² (metres; the depth
// step of a disparity sensor grows as z²). Normals are turned towards the camera.
//
// Rule (the camera's pose may be unknown):
//   1. facing the camera and upward: "up" is world z in the camera frame when the camera pose
//      is known (and use_camera_pose), otherwise the image's up (camera −y: an upright camera,
//      rolled by less than ~80°, looking level or down). A candidate's up-ness is n · up; walls
//      and cabinet fronts seen by a camera looking down have n · up <= 0, ceilings < 0. Kept:
//      up-ness >= min_upness (known pose: cos(max_tilt_deg)).
//   2. within reach: the camera's distance to the plane (its offset) at most max_distance.
//   3. below the objects: of the kept candidates, those within parallel_deg of the most upward
//      one are parallel levels (a table top above a floor); the nearest to the camera, the
//      highest level, is the one objects stand on.
// None kept → Error "perception: no supporting plane (...)", naming every candidate's reason.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "data/geometry/plane.h"

namespace voxgrasp {

struct SupportingPlaneOptions {
  int stride = 8;                  // every n-th pixel in u and v is a RANSAC sample
  int max_planes = 4;              // candidates found by sequential RANSAC
  double min_fraction = 0.08;      // of the samples, for a candidate
  int iterations = 400;            // RANSAC limit per candidate
  double inlier_distance = 0.008;  // metres at z = 0
  double quantisation = 0.003;     // metres per metre²: inlier threshold grows as z² (Kinect: ~0.003)
  double min_upness = 0.2;         // n · image-up without a camera pose
  double max_tilt_deg = 20.0;      // with a camera pose: normal within this of world z
  double max_distance = 2.0;       // metres: camera-to-plane distance within reach
  double parallel_deg = 15.0;      // candidates this close to the most upward one are levels
  bool IsValid(std::string* why) const;
};

struct PlaneCandidate {
  TablePlane plane;      // camera frame, normal towards the camera
  int inliers = 0;       // of the samples
  double upness = 0.0;   // n · up (see the rule)
  std::string rejected;  // empty = kept by rules 1-2; else why not
};

struct SupportingPlane {
  TablePlane plane;  // camera frame, normal up (towards the camera)
  int chosen = -1;   // index into candidates
  int samples = 0;   // RANSAC samples
  std::vector<PlaneCandidate> candidates;
};

// Inlier threshold at depth z (metres).
inline double plane_threshold(const SupportingPlaneOptions& o, double z) {
  return o.inlier_distance + o.quantisation * z * z;
}

// The candidates and the supporting plane among `samples` (camera-frame points, metres).
// `up` = the camera-frame up direction when the camera pose is known, null otherwise.
SupportingPlane find_supporting_plane(const std::vector<Eigen::Vector3d>& samples, const Eigen::Vector3d* up,
                                      const SupportingPlaneOptions& options);

}  // namespace voxgrasp
