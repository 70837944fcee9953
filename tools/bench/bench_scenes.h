// Shared fixtures of the benchmarks: the repository root and the standard depth scene (a
// 16 × 10 × 12 cm box at yaw 30° on the table, seen from 0.7 m at 45° elevation, Kinect-style
// noise, 512 × 424).
#pragma once

#include <cmath>
#include <string>

#include "core/random.h"
#include "data/geometry/primitives.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/render/sensor_noise.h"

namespace voxgrasp::bench {

// The repository root (configs/ lives there), set by CMake.
inline std::string source_dir() { return VOXGRASP_SOURCE_DIR; }

struct BoxScene {
  Camera camera;
  DepthImage depth;
  BoxScene() {
    const Eigen::Vector3d size(0.16, 0.10, 0.12);
    DepthRenderer renderer(make_box(size));
    const double e = 45 * M_PI / 180, a = 30 * M_PI / 180;
    const Eigen::Vector3d target(0, 0, 0.06);
    camera.world_from_camera = look_at(
        target + 0.7 * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)), target);
    camera.has_pose = true;
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    world_from_object.linear() = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    world_from_object.translation() = Eigen::Vector3d(0, 0, size.z() / 2);
    RenderOutput out = renderer.render_full(camera, world_from_object);
    Rng rng(1);
    apply_sensor_noise(out.depth, camera.intrinsics, SensorNoiseOptions{}, rng, &out.normals);
    depth = std::move(out.depth);
  }
};

// One scene per process, built on first use.
inline const BoxScene& box_scene() {
  static const BoxScene s;
  return s;
}

}  // namespace voxgrasp::bench
