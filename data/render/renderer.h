// Noise-free depth rendering of one object on a table with Embree 3.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"

namespace voxgrasp {

struct RenderOptions {
  bool table = true;               // render the table plane z = 0 (world frame)
  double table_half_extent = 0.0;  // metres: square [-e, e]^2 around the world origin; <= 0: infinite plane
  double max_depth = 10.0;         // metres: hits farther than this are "no reading"
  bool ray_packets = true;         // trace 8-ray packets (rtcIntersect8) instead of single rays
  bool IsValid(std::string* why) const;
};

// Per-pixel labels of a render.
enum class PixelLabel : std::uint8_t { kNone = 0, kTable = 1, kObject = 2 };

// A render with optional extras.
struct RenderOutput {
  DepthImage depth;                  // z-depth, metres, 0 = no hit
  std::vector<std::uint8_t> labels;  // [H*W] PixelLabel values
  std::vector<Eigen::Vector3f>
      normals;  // [H*W] unit surface normals in the camera frame, facing the camera (0 where no hit)
};

// Holds the object's BVH (built once in the object frame) and renders it for any camera and
// object pose: each primary ray is moved into the object frame, so one renderer serves any number
// of poses and render() is const and safe to call from several threads at once. The table is
// intersected analytically. Rows are parallelised with OpenMP; only pixels inside the projected
// bounding box of the object are traced against the BVH.
class DepthRenderer {
 public:
  explicit DepthRenderer(const TriangleMesh& mesh_in_object_frame, const RenderOptions& options = {});
  ~DepthRenderer();
  DepthRenderer(DepthRenderer&&) noexcept;
  DepthRenderer& operator=(DepthRenderer&&) noexcept;
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  // z-depth image of table + object (mesh at world_from_object) seen by camera (needs
  // camera.world_from_camera; has_pose is not required). Size = camera.intrinsics.
  DepthImage render(const Camera& camera, const Eigen::Isometry3d& world_from_object) const;
  // Same, plus labels and camera-frame normals (for sensor noise and masks).
  RenderOutput render_full(const Camera& camera, const Eigen::Isometry3d& world_from_object) const;

  const RenderOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxgrasp
