// Synthetic clutter: 2-5 objects resting on the table (world z = 0, z up), apart from each other,
// seen by one camera looking down at them; rendered with each pixel's object. For tests of
// perception in clutter and `voxgrasp render --objects N`.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

#include "core/random.h"
#include "data/geometry/mesh.h"
#include "data/geometry/primitives.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
#include "data/render/renderer.h"

namespace voxgrasp {

struct ClutterOptions {
  int objects = 3;                                              // 2..5
  PrimitiveOptions primitive{0.05, 0.12, 48, 24};               // hand-sized primitives (metres)
  double gap = 0.03;                                            // metres between the objects' footprint circles
  double table_radius = 0.2;                                    // metres: object centres within it (world origin)
  double camera_distance_min = 0.6, camera_distance_max = 0.9;  // metres, eye to the objects' centre
  double elevation_min_deg = 40.0, elevation_max_deg = 70.0;    // above the table
  CameraIntrinsics intrinsics;
  bool IsValid(std::string* why) const;
};

struct ClutterScene {
  Camera camera;                                     // with its pose (has_pose)
  std::vector<TriangleMesh> meshes;                  // [N] object frames, metres
  std::vector<Eigen::Isometry3d> world_from_object;  // [N] resting poses on the table
};

struct ClutterRender {
  DepthImage depth;                        // metres, 0 = no reading (noise-free; add noise after)
  std::vector<std::uint8_t> object;        // [H*W] 0 = table or nothing, i + 1 = object i
  std::vector<Eigen::Vector3f> normals;    // [H*W] camera frame, for sensor noise
  std::vector<int> object_pixels() const;  // [N] pixels of each object
};

// Primitives cycling through the kinds (kind (first + i) % 5), each in its most probable resting
// pose at a random yaw, placed by rejection sampling so that footprint circles stay `gap` apart.
// Throws when the objects do not fit on the table in 1000 tries.
ClutterScene sample_clutter_scene(Rng& rng, const ClutterOptions& options = {});

// The scene with the table (infinite plane z = 0) from its camera: the depth of all meshes, and
// the object each pixel sees (a pixel's object is the one whose own render meets that depth).
ClutterRender render_clutter(const ClutterScene& scene, const RenderOptions& options = {});

// 8-bit PNG of ClutterRender::object (0 = table or nothing, i + 1 = object i). Throws naming the
// path if it cannot be written.
void write_object_labels_png(const ClutterRender& render, const std::string& path);

// objects.yaml: `objects: [{mesh: PATH, position: [x, y, z], quaternion_xyzw: [qx, qy, qz, qw]}]`
// (world_from_object, metres), in the order of the label values; mesh_paths[i] names object i.
void save_objects_yaml(const ClutterScene& scene, const std::vector<std::string>& mesh_paths, const std::string& path);

}  // namespace voxgrasp
