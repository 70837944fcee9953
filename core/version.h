// The project version, from CMake's project(VERSION).
#pragma once

namespace voxgrasp {
const char* version();
}
