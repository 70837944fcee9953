// Fuzzes the organized PCD reader (read_organized_pcd, data/perception/pcd_input.h: header,
// ascii and binary data, the intrinsics fit). voxgrasp::Error is the expected rejection; anything
// else escaping, a crash or a sanitizer report is a finding. An accepted cloud must be organized,
// have at least 100 points and valid intrinsics.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "data/perception/pcd_input.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = voxgrasp::fuzz::write_temp_file(data, size, ".pcd");
  try {
    const voxgrasp::OrganizedCloud cloud = voxgrasp::read_organized_pcd(path);
    if (cloud.points < 100 || cloud.depth.height < 2 || !cloud.intrinsics.IsValid(nullptr))
      std::abort();  // accepted, yet not what the reader promises
  } catch (const voxgrasp::Error&) {
  }
  return 0;
}
