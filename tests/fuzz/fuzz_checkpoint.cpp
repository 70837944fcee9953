// Fuzzes the checkpoint readers (nn/checkpoint.h): the attributes and tensor list, every tensor
// of any kind, and the GMM prior. HDF5 takes a path, so the bytes go through a temporary file.
// voxgrasp::Error is the expected rejection; anything else escaping, a crash or a sanitizer
// report is a finding.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "nn/checkpoint.h"
#include "nn/gmm.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = voxgrasp::fuzz::write_temp_file(data, size, ".h5");
  voxgrasp::fuzz::expect_only_errors([&] { voxgrasp::read_checkpoint_info(path); });
  voxgrasp::fuzz::expect_only_errors([&] { voxgrasp::load_tensors<float>(path, ""); });
  voxgrasp::fuzz::expect_only_errors([&] { voxgrasp::load_gmm(path); });
  return 0;
}
