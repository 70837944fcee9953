// Converting a grasp file (grasps.h5) from version 1 of the grasp vector (absolute x-y-z Euler
// angles, files written before the version was recorded) to the hand's version 2 (angles relative
// to each grasp type's canonical palm rotation, DESIGN.md). Every row keeps its palm pose: only
// the config's angles change (data/hand/grasp_config.h convert_grasp_vector). The rest of the
// file (grids, labels, identities, attributes) is copied as it is.
//
//   std::int64_t rows = convert_grasp_file_version("run/grasps.h5", "run/grasps.h5.v2", *hand);
#pragma once

#include <cstdint>
#include <string>

#include "data/hand/hand_model.h"

namespace voxgrasp {

// Whether `path` is a grasp set (its `format` attribute) of grasp vector version 1.
bool is_version_1_grasp_file(const std::string& path);

// Writes `in` (version 1) with version-2 configs to `out`: first as `out + ".part"`, renamed once
// whole. Returns the rows copied. Throws naming the file when `in` is not a grasp set, is not of
// version 1, or was written for another hand than `hand`, or when `hand` is not of version 2.
std::int64_t convert_grasp_file_version(const std::string& in, const std::string& out, const HandModel& hand);

}  // namespace voxgrasp
