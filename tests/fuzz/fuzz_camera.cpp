// Fuzzes the camera YAML in the ROS camera_info layout (load_camera_yaml, data/render/camera.h).
// voxgrasp::Error is the expected rejection; anything else escaping, a crash or a sanitizer report
// is a finding. An accepted camera must be valid.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "data/render/camera.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = voxgrasp::fuzz::write_temp_file(data, size, ".yaml");
  try {
    const voxgrasp::Camera camera = voxgrasp::load_camera_yaml(path);
    if (!camera.intrinsics.IsValid(nullptr)) std::abort();  // accepted, yet invalid
  } catch (const voxgrasp::Error&) {
  }
  return 0;
}
