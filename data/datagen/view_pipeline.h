// One view of a scene object, made the same way by both data-generation jobs and the planning
// benchmark: a random scene (SceneSampler: camera and the object's true pose on the table) →
// depth render (Embree) → sensor noise → perception (table, object frame, size) → the partial 32³
// grid of the perceived points in the perceived object frame. The planners therefore see what
// training saw.
//
// Randomness: the scene, then the noise, are drawn from the caller's stream, in that order; the
// caller may go on drawing from it (datagen grasps samples its preshapes after the view).
//
//   Rng rng = Rng::stream(seed, g);
//   const View view = make_view(objects[i], o.noise, o.perception, rng);
//   if (!view) skip(view.skip_reason);  else use(view.perceived, view.partial);
#pragma once

#include <string>

#include "core/random.h"
#include "data/datagen/scene_objects.h"
#include "data/geometry/voxel_grid.h"
#include "data/perception/perception.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/render/sensor_noise.h"

namespace voxgrasp {

struct View {
  Scene scene;             // camera (world_from_camera) and the true mesh pose world_from_object
  RenderOutput render;     // the noisy depth (metres, 0 = no reading) and the normals it used
  bool perceived = false;  // false: perception threw, skip_reason says why (nothing below is set)
  std::string skip_reason;
  PerceptionResult perception;      // camera frame: table, object points, camera_from_object, size (metres)
  VoxelGrid partial;                // 32³ occupancy of the object's points, perceived object frame
  double perception_seconds = 0.0;  // wall time of perception and voxelization

  explicit operator bool() const { return perceived; }
  // The perceived object frame in the world: world_from_camera · camera_from_object.
  Eigen::Isometry3d world_from_perceived() const { return perception.world_from_object(scene.camera); }
};

// Samples the scene from `rng`, renders `object` (its renderer and sampler: the render and scene
// options are the ones it was loaded with), applies `noise` from `rng`, then perceives and
// voxelizes. A perception failure (voxgrasp::Error) is returned as !view with its message; any
// other error propagates.
View make_view(const SceneObject& object, const SensorNoiseOptions& noise, const PerceptionOptions& perception,
               Rng& rng);

// Checks the options of the view pipeline in the order the jobs report them: "scene: ...",
// "noise: ...", "render: ...", "perception: ..." (the first that fails goes to *why).
bool view_options_valid(const SceneSamplerOptions& scene, const SensorNoiseOptions& noise, const RenderOptions& render,
                        const PerceptionOptions& perception, std::string* why);

}  // namespace voxgrasp
