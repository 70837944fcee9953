// Files that the fuzz harnesses (tests/fuzz, scripts/fuzz.sh) found to crash a loader, kept under
// tests/data/fuzz/: each must now give one voxgrasp::Error naming the file and what is wrong.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "data/io/grasp_dataset.h"
#include "tests/expect_error.h"

using namespace voxgrasp;

namespace {

std::string fuzz_input(const std::string& name) {
  return std::string(VOXGRASP_SOURCE_DIR) + "/tests/data/fuzz/" + name;
}

// fuzz_grasps: a grasps.h5 whose `object_names` claims 553,648,130 strings in 31 KB; reading its
// attributes allocated 4.4 GB first (out of memory). It is in HDF5's old format, without metadata
// checksums, which the layer now refuses before HDF5 parses anything (core/hdf5_format.h); the
// shape check that first caught it is Hdf5Io.ShapesThatTheFileCannotHoldAreRejected.
TEST(LoaderRegressions, GraspSetWhoseNamesClaimHalfABillionStrings) {
  const std::string path = fuzz_input("grasps_claims_553648130_names.h5");
  for (const auto& read : {std::function<void()>([&] { read_grasp_set_meta(path); }),
                           std::function<void()>([&] { read_grasp_set(path); })}) {
    const std::string msg = test::error_message_of(read);
    EXPECT_NE(msg.find(path + ": written without metadata checksums (HDF5 superblock version 0)"), std::string::npos)
        << msg;
  }
}

}  // namespace
