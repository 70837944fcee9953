// Files that the fuzz harnesses (tests/fuzz, scripts/fuzz.sh) found to crash a loader, kept under
// tests/data/fuzz/: each must now give one voxgrasp::Error naming the file and what is wrong.
#include <gtest/gtest.h>

#include <string>

#include "data/io/grasp_dataset.h"
#include "tests/expect_error.h"

using namespace voxgrasp;

namespace {

std::string fuzz_input(const std::string& name) {
  return std::string(VOXGRASP_SOURCE_DIR) + "/tests/data/fuzz/" + name;
}

// fuzz_grasps: a grasps.h5 whose `object_names` claims 553,648,130 strings in 31 KB; reading its
// attributes allocated 4.4 GB first (out of memory). Its other damage (a B-tree) fails the rows.
TEST(LoaderRegressions, GraspSetWhoseNamesClaimHalfABillionStrings) {
  const std::string path = fuzz_input("grasps_claims_553648130_names.h5");
  std::string msg = test::error_message_of([&] { read_grasp_set_meta(path); });
  EXPECT_NE(msg.find(path + ": dataset 'object_names' has shape [553648130]"), std::string::npos) << msg;
  msg = test::error_message_of([&] { read_grasp_set(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

}  // namespace
