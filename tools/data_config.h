// Fills the data/ Options structs (perception, sensor noise, scenes, rendering, primitives) from
// a Config, one key per field under a prefix, with the struct's in-class defaults as fallbacks.
// Shared by every subcommand that renders or perceives (datagen, plan, ...) so a key means the
// same thing everywhere; configs/datagen/reconstruction.yaml lists and explains the keys.
#pragma once

#include <string>
#include <vector>

#include "data/geometry/primitives.h"
#include "data/perception/perception.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/render/sensor_noise.h"
#include "tools/config.h"

namespace voxgrasp::tools {

// `defaults` gives the fallback for every key that is absent.
PerceptionOptions read_perception_options(Config& config, const std::string& prefix = "perception",
                                          const PerceptionOptions& defaults = {});
SensorNoiseOptions read_noise_options(Config& config, const std::string& prefix = "noise",
                                      const SensorNoiseOptions& defaults = {});
// Includes the camera intrinsics under `<prefix>.camera` (width, height, fx, fy, cx, cy).
SceneSamplerOptions read_scene_options(Config& config, const std::string& prefix = "scene",
                                       const SceneSamplerOptions& defaults = {});
RenderOptions read_render_options(Config& config, const std::string& prefix = "render",
                                  const RenderOptions& defaults = {});
// Includes `<prefix>.kinds` (read_primitive_kinds) when present.
PrimitiveOptions read_primitive_options(Config& config, const std::string& prefix,
                                        const PrimitiveOptions& defaults = {});
// The primitive kinds at `key`: a list of kind names ([box, mug, ...]) or the word all
// (primitives.h); throws naming the key for anything else or an unknown kind.
std::vector<PrimitiveKind> read_primitive_kinds(Config& config, const std::string& key);

}  // namespace voxgrasp::tools
