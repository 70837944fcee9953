// Grasp types (DESIGN.md "Grasp types"): 0 = side (palm facing a side of the object), 1 = overhead
// (palm above the top face). Version 2 of the grasp vector takes the palm's Euler angles relative
// to each type's canonical rotation (HandModel::canonical_rotation), so θ means a pose only
// together with its type.
#pragma once

#include <string>

namespace voxgrasp {

enum class GraspType { kSide = 0, kOverhead = 1 };
constexpr int kNumGraspTypes = 2;

const char* grasp_type_name(GraspType type);  // "side", "overhead"
// "side" or "overhead"; otherwise throws "<what> '<name>' (expected side or overhead)".
GraspType grasp_type_from_string(const std::string& name, const char* what);

}  // namespace voxgrasp
