// CLI tests of `voxgrasp agreement` (both judges on heuristic attempts) and of labelling grasp
// data with the MuJoCo judge (`datagen grasps --set simulator.judge=mujoco`).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "data/io/grasp_dataset.h"
#include "tests/tools/cli_runner.h"

namespace {

namespace fs = std::filesystem;

using CliRun = voxgrasp::test::CliResult;
CliRun run(const std::string& args) { return voxgrasp::test::run_voxgrasp(args); }

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(CliAgreement, ReportsTheConfusionMatrixKappaAndCauses) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vg_cli_agreement";
  fs::remove_all(dir);
  CliRun r = run("agreement --out " + dir.string() +
                 " --set objects.primitives=3 --set objects.meshes= --set views_per_object=1 --set grasps_per_view=4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* needle : {"confusion (rows quasi-static, columns MuJoCo)", "all: 12 grasps: agreement ", "kappa",
                             "outcome pairs", "disagreements by cause", "time per grasp"})
    EXPECT_NE(r.output.find(needle), std::string::npos) << needle << "\n" << r.output;
  EXPECT_EQ(read(dir / "agreement.txt").find("agreement study: 12 heuristic attempts"), 0u);
  const std::string csv = read(dir / "attempts.csv");
  EXPECT_EQ(csv.find("object,source,view,type,quasi_static,mujoco,agree,"), 0u) << csv.substr(0, 200);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
  EXPECT_TRUE(fs::is_directory(dir / "physics_cache"));
  // A missing scans folder is a note, not an error; no objects at all is an error.
  CliRun none = run("agreement --out " + (dir / "none").string() +
                    " --set objects.primitives=0 --set objects.meshes=" + (dir / "no_such_folder").string());
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.output.find("no folder"), std::string::npos) << none.output;
  EXPECT_NE(none.output.find("agreement: no objects"), std::string::npos) << none.output;
  fs::remove_all(dir);
}

TEST(CliDatagenGrasps, LabelsWithTheMujocoJudge) {
  const fs::path dir = fs::path(::testing::TempDir()) / "vg_cli_datagen_mujoco";
  fs::remove_all(dir);
  CliRun r = run("datagen grasps --out " + (dir / "grasps.h5").string() +
                 " --set views_per_object=1 --set grasps_per_view=4 --set objects.primitives=2"
                 " --set simulator.judge=mujoco");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const voxgrasp::GraspSet set = voxgrasp::read_grasp_set((dir / "grasps.h5").string());
  EXPECT_EQ(set.rows, 8);
  EXPECT_TRUE(set.outcome.empty());  // the quasi-static outcome codes are not written
  const voxgrasp::GraspSetMeta meta = voxgrasp::read_grasp_set_meta((dir / "grasps.h5").string());
  EXPECT_EQ(meta.simulator_yaml.find("judge: mujoco"), 0u) << meta.simulator_yaml;
  CliRun both = run("datagen grasps --out " + (dir / "g2.h5").string() + " --set simulator.judge=both");
  EXPECT_NE(both.exit_code, 0);
  EXPECT_NE(both.output.find("voxgrasp agreement"), std::string::npos) << both.output;
  fs::remove_all(dir);
}

}  // namespace
