// Fuzzes the reader of grasps.h5 (data/io/grasp_dataset.h): the whole set, the set without grids,
// the labels, the attributes and the grid reader. HDF5 takes a path, so the bytes go through a
// temporary file. voxgrasp::Error is the expected rejection; anything else escaping, a crash or a
// sanitizer report is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "data/io/grasp_dataset.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = voxgrasp::fuzz::write_temp_file(data, size, ".h5");
  voxgrasp::fuzz::expect_only_errors([&] { voxgrasp::read_grasp_set(path); });
  voxgrasp::fuzz::expect_only_errors([&] { voxgrasp::read_grasp_set_without_grids(path); });
  voxgrasp::fuzz::expect_only_errors([&] { voxgrasp::read_grasp_labels(path); });
  voxgrasp::fuzz::expect_only_errors([&] { voxgrasp::read_grasp_set_meta(path); });
  voxgrasp::fuzz::expect_only_errors([&] {
    voxgrasp::GraspGridReader grids(path);
    const std::int64_t count = std::min<std::int64_t>(grids.rows(), 2);
    std::vector<std::uint8_t> out(static_cast<size_t>(count) * grids.grid() * grids.grid() * grids.grid());
    grids.read(0, count, out.data());
  });
  return 0;
}
