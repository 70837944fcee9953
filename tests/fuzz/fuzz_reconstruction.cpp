// Fuzzes the reader of reconstruction.h5 (data/io/reconstruction_dataset.h): opening, one row and
// a batch of rows. HDF5 takes a path, so the bytes go through a temporary file. voxgrasp::Error is
// the expected rejection; anything else escaping, a crash or a sanitizer report is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "data/io/reconstruction_dataset.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = voxgrasp::fuzz::write_temp_file(data, size, ".h5");
  try {
    voxgrasp::ReconstructionReader reader(path);
    if (reader.size() > 0) reader.read(reader.size() - 1);
    std::vector<std::uint8_t> partial, full;
    std::vector<float> extent;
    std::vector<std::int32_t> object;
    reader.read_batch(0, std::min<std::int64_t>(reader.size(), 2), &partial, &full, &extent, &object);
  } catch (const voxgrasp::Error&) {
  }
  return 0;
}
