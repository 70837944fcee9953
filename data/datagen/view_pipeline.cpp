// Scene → depth → noise → perception → partial grid; see view_pipeline.h.
#include "data/datagen/view_pipeline.h"

#include <chrono>

#include "core/error.h"

namespace voxgrasp {

View make_view(const SceneObject& object, const SensorNoiseOptions& noise, const PerceptionOptions& perception,
               Rng& rng) {
  View v;
  v.scene = object.sampler->sample(rng);
  v.render = object.renderer->render_full(v.scene.camera, v.scene.world_from_object);
  apply_sensor_noise(v.render.depth, v.scene.camera.intrinsics, noise, rng, &v.render.normals);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    v.partial = perceive_and_voxelize(v.render.depth, v.scene.camera, perception, &v.perception);
  } catch (const Error& e) {
    v.skip_reason = e.what();
    return v;
  }
  v.perception_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  v.perceived = true;
  return v;
}

bool view_options_valid(const SceneSamplerOptions& scene, const SensorNoiseOptions& noise, const RenderOptions& render,
                        const PerceptionOptions& perception, std::string* why) {
  std::string sub;
  const char* part = nullptr;  // the options that failed
  if (!scene.IsValid(&sub)) part = "scene: ";
  else if (!noise.IsValid(&sub)) part = "noise: ";
  else if (!render.IsValid(&sub)) part = "render: ";
  else if (!perception.IsValid(&sub)) part = "perception: ";
  if (part && why) *why = part + sub;
  return part == nullptr;
}

}  // namespace voxgrasp
