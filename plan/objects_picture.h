// The objects of a scene drawn over its depth image (PNG), for `plan --list-objects`. OpenCV
// stays in the .cpp.
#pragma once

#include <string>

#include "data/perception/scene_perception.h"

namespace voxgrasp {

// Writes an 8-bit colour PNG: the filtered depth as a grey ramp (black = no reading), the
// supporting plane tinted blue, graspable objects green, the others red, each with its id at its
// box centre and a box around its pixels (yellow for `chosen`, -1 = none). Throws naming the path
// if it cannot be written.
void write_objects_png(const std::string& path, const ScenePerception& scene, int chosen = -1);

}  // namespace voxgrasp
