// Fuzzes the depth image reader (read_depth, data/render/depth_image.h: 16-bit PNG, float TIFF or
// EXR, told apart by OpenCV from the bytes). voxgrasp::Error is the expected rejection; anything
// else escaping, a crash or a sanitizer report is a finding. An accepted image must pass
// validate_depth.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "data/render/depth_image.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = voxgrasp::fuzz::write_temp_file(data, size, ".img");
  voxgrasp::DepthImage image;
  try {
    image = voxgrasp::read_depth(path);
  } catch (const voxgrasp::Error&) {
    return 0;
  }
  voxgrasp::validate_depth(image, "accepted depth image");  // throws (a finding) when invalid
  return 0;
}
