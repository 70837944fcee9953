#include "core/version.h"

#ifndef VOXGRASP_VERSION
#define VOXGRASP_VERSION "unknown"
#endif

namespace voxgrasp {
const char* version() { return VOXGRASP_VERSION; }
}  // namespace voxgrasp
