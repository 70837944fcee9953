// Perception of a scene with several objects, from a real sensor or a synthetic clutter render:
// depth filters (depth_filters.h) → the supporting plane (supporting_plane.h) → objects on it →
// a verdict per object (graspable, or why not) → the choice of one → its points, frame and
// partial grid as perceive() makes them (perception.h, the same steps 6-7).
//
// Objects: pixels higher than above_threshold(z) = perception.above_table_margin +
// plane.quantisation · z² and lower than perception.max_object_height above the plane are linked
// to the pixels within link_radius (in the image) whose points lie within link_distance +
// plane.quantisation · z² (metres; neighbours on one surface differ by a depth step):
// image-space Euclidean clustering, which bridges holes of link_radius − 1 pixels. Regions of at
// least min_object_pixels are objects, numbered by size (id 0 = most pixels).
//
// Verdicts, the first that applies:
//   not on the plane     its lowest point is more than graspable.max_gap above the plane and
//                        higher than half its highest point (a camera looking down misses at
//                        most the lower half of a round object resting on the plane);
//   touching the border  its pixels come within graspable.border_margin of the edge of the
//                        sensor's field (the bounding box of the image's readings; only part of
//                        the object is seen);
//   out of reach         its box centre is farther than graspable.max_distance from the camera;
//   too large            its largest extent exceeds graspable.max_extent, or the smaller of its
//                        two horizontal extents exceeds graspable.max_width (the hand's opening);
//   too small            its largest extent is below graspable.min_extent;
//   graspable            otherwise.
// Default choice: the graspable object whose box centre projects nearest the image centre
// (cx, cy). None → Error "no graspable object ...", counting the verdicts.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "data/perception/depth_filters.h"
#include "data/perception/perception.h"
#include "data/perception/supporting_plane.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"

namespace voxgrasp {

enum class ObjectVerdict { kGraspable, kNotOnPlane, kTouchesBorder, kOutOfReach, kTooLarge, kTooSmall };
const char* object_verdict_name(ObjectVerdict v);  // "graspable", "not on the plane", ...

struct GraspableOptions {
  double max_extent = 0.30;   // metres: largest extent the hand can hold
  double max_width = 0.25;    // metres: smaller horizontal extent, the hand's opening
  double min_extent = 0.02;   // metres: largest extent below this is too small
  double max_distance = 1.5;  // metres: camera to the object's box centre (the arm's reach)
  int border_margin = 4;      // pixels from the edge of the sensor's field
  double max_gap = 0.10;      // metres: lowest point above the plane for an object standing on it
  bool IsValid(std::string* why) const;
};

struct SceneOptions {
  PerceptionOptions perception;  // depth range, above_table_margin, max_object_height, steps 6-7, frame
  DepthFilterOptions filters;
  SupportingPlaneOptions plane;
  GraspableOptions graspable;
  double link_distance = 0.015;  // metres between linked object points
  int link_radius = 1;           // pixels
  int min_object_pixels = 80;
  bool IsValid(std::string* why) const;
  void validate() const;  // throws "scene options: ..."
};

struct PlaneObject {
  int id = 0;
  int pixels = 0;                                          // full-resolution pixels
  int u_min = 0, v_min = 0, u_max = 0, v_max = 0;          // pixel bounding box (inclusive)
  Eigen::Vector2d centre_pixel = Eigen::Vector2d::Zero();  // projection of the box centre
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();        // box centre, camera frame, metres
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          // extents along the object frame x, y, z (metres)
  double distance = 0.0;                                   // metres, camera to centre
  double lowest = 0.0;                                     // metres, lowest point above the plane
  ObjectVerdict verdict = ObjectVerdict::kGraspable;
  std::string reason;  // the verdict with its numbers ("too large for the hand (0.33 m > 0.25 m)")
  bool graspable() const { return verdict == ObjectVerdict::kGraspable; }
};

// What perceive_scene() found. Pixel labels: object id >= 0, kPlanePixel, or kNoObject.
struct ScenePerception {
  static constexpr int kNoObject = -1, kPlanePixel = -2;
  DepthImage depth;  // the filtered depth (metres)
  CameraIntrinsics intrinsics;
  SupportingPlane support;                      // candidates and the chosen plane, camera frame
  std::vector<int> labels;                      // [H*W]
  std::vector<PlaneObject> objects;             // by id
  std::vector<std::vector<int>> object_pixels;  // [objects][pixels] pixel indices v * W + u
  DepthFilterStats filtered;
  int valid_pixels = 0, above_pixels = 0;
  double seconds = 0.0;
  const TablePlane& plane() const { return support.plane; }
  std::string str() const;    // one line for logs
  std::string table() const;  // the objects, one line each, with a header
};

// Throws voxgrasp::Error for bad input (size mismatch, NaN/negative, all-zero depth) and
// "perception: no supporting plane (...)".
ScenePerception perceive_scene(const DepthView& depth, const Camera& camera, const SceneOptions& options = {});

// Which object to take.
struct ObjectQuery {
  enum class Kind { kDefault, kId, kPixel, kRoi } kind = Kind::kDefault;
  int id = -1;
  int u = 0, v = 0;                // kPixel
  int x = 0, y = 0, w = 0, h = 0;  // kRoi, pixels
};

// The chosen object's id. Throws one clear error: no graspable object (default), an unknown id,
// a pixel outside the image / on the plane / on no object (an object pixel within 5 px counts),
// an ROI outside the image or holding no object pixel.
int choose_object(const ScenePerception& scene, const ObjectQuery& query);

// The object's points after perceive()'s steps 6-7 (downsampling, statistical outlier removal,
// full-resolution points, object frame), with the supporting plane as the table.
PerceptionResult object_perception(const ScenePerception& scene, int id, const SceneOptions& options);

}  // namespace voxgrasp
