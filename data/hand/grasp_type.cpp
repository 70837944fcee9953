// Grasp type names.
#include "data/hand/grasp_type.h"

#include "core/enum_names.h"

namespace voxgrasp {

namespace {

constexpr EnumName<GraspType> kGraspTypeNames[] = {{GraspType::kSide, "side"}, {GraspType::kOverhead, "overhead"}};

}  // namespace

const char* grasp_type_name(GraspType type) { return enum_name(type, kGraspTypeNames); }

GraspType grasp_type_from_string(const std::string& name, const char* what) {
  return enum_from_name(name, kGraspTypeNames, what);
}

}  // namespace voxgrasp
