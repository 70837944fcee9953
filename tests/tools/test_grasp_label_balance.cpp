// Label balance of the grasp data: the heuristic planner on the built-in primitives, through the
// very command that makes the grasp data (`voxgrasp datagen grasps --config
// configs/datagen/grasps.yaml`: generated hand-sized primitives, noisy renders, perception, the
// simulator on the true mesh), must hold in 15–45% of the attempts of each grasp type, and no
// failure reason may make up more than 70% of a type's failures.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "data/datagen/grasp_set_summary.h"
#include "data/io/grasp_dataset.h"
#include "tests/tools/cli_runner.h"

namespace fs = std::filesystem;

namespace voxgrasp {
namespace {

TEST(GraspLabelBalance, DefaultGraspJobIsBalancedPerType) {
  const fs::path dir = fs::temp_directory_path() / ("voxgrasp_test_balance_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "grasps.h5").string();
  // The default config as shipped (20 primitives x 5 views x 20 attempts).
  test::CliResult r = test::run_voxgrasp("datagen grasps --config configs/datagen/grasps.yaml --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const GraspSetSummary s = summarize_grasp_set(read_grasp_labels(out));
  std::printf("%s", s.table().c_str());
  EXPECT_GE(s.rows(), 1900);  // a few views may be skipped by perception, not many
  for (int type = 0; type < 2; ++type) {
    SCOPED_TRACE(type == 0 ? "side" : "overhead");
    const double rows = static_cast<double>(s.rows(type));
    ASSERT_GT(rows, 0);
    const double held = s.held(type) / rows;
    EXPECT_GE(held, 0.15) << s.table();
    EXPECT_LE(held, 0.45) << s.table();
    const double failures = rows - s.held(type);
    for (GraspOutcome o : {GraspOutcome::kCollision, GraspOutcome::kNoContact, GraspOutcome::kSlipped})
      EXPECT_LE(s.outcome(o, type), 0.7 * failures) << grasp_outcome_name(o) << "\n" << s.table();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace voxgrasp
