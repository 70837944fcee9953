// CLI smoke tests of `voxgrasp simulate`: a rendered primitive scene, a grasp JSON, the verdict
// and the picture; a 13-value grasp JSON fails with one clear line.
#include <gtest/gtest.h>

#include "tests/tools/cli_runner.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "data/io/grasp_dataset.h"

namespace {

namespace fs = std::filesystem;

using CliRun = voxgrasp::test::CliResult;
CliRun run(const std::string& args) { return voxgrasp::test::run_voxgrasp(args); }

TEST(CliSimulate, SimulatesAGraspOnARenderedScene) {
  fs::path dir = fs::path(::testing::TempDir()) / "vg_cli_simulate";
  fs::remove_all(dir);
  CliRun render = run("render --primitive cylinder --seed 1 --no-noise --out " + dir.string());
  ASSERT_EQ(render.exit_code, 0) << render.output;
  // Overhead grasp above the object frame's origin (palm normal down: pitch = pi/2).
  fs::path grasp = dir / "grasp.json";
  std::ofstream(grasp) << R"({"hand": "allegro_right", "type": 1,
      "config": [-0.03, 0, 0.3, 0, 1.5707963, 0, 0, 0, 0, 0, 0, 0, 1.2, 0.2]})";
  CliRun sim = run("simulate --grasp " + grasp.string() + " --scene " + dir.string() + " --frame mesh");
  EXPECT_EQ(sim.exit_code, 0) << sim.output;
  // Both judges by default.
  EXPECT_NE(sim.output.find("quasi_static: "), std::string::npos) << sim.output;
  EXPECT_NE(sim.output.find("mujoco: "), std::string::npos) << sim.output;
  EXPECT_TRUE(fs::exists(dir / "simulate.png")) << sim.output;
  CliRun mujoco = run("simulate --judge mujoco --grasp " + grasp.string() + " --scene " + dir.string() +
                      " --frame mesh --write-mjcf " + (dir / "model.xml").string());
  EXPECT_EQ(mujoco.exit_code, 0) << mujoco.output;
  EXPECT_EQ(mujoco.output.find("quasi_static: "), std::string::npos) << mujoco.output;
  EXPECT_TRUE(fs::exists(dir / "model.xml")) << mujoco.output;
  // A physics YAML with an unknown key, or a negative timestep: one clear error each.
  std::ofstream(dir / "typo.yaml") << "protocol:\n  lift_hieght: 0.2\n";
  CliRun typo = run("simulate --judge mujoco --grasp " + grasp.string() + " --scene " + dir.string() +
                    " --physics-config " + (dir / "typo.yaml").string());
  EXPECT_NE(typo.exit_code, 0);
  EXPECT_NE(typo.output.find("lift_hieght"), std::string::npos) << typo.output;
  std::ofstream(dir / "negative.yaml") << "world:\n  timestep: -0.001\n";
  CliRun negative = run("simulate --judge mujoco --grasp " + grasp.string() + " --scene " + dir.string() +
                        " --physics-config " + (dir / "negative.yaml").string());
  EXPECT_NE(negative.exit_code, 0);
  EXPECT_NE(negative.output.find("timestep"), std::string::npos) << negative.output;
  CliRun judge = run("simulate --judge physics --grasp " + grasp.string() + " --scene " + dir.string());
  EXPECT_NE(judge.exit_code, 0);
  EXPECT_NE(judge.output.find("expected quasi_static, mujoco or both"), std::string::npos) << judge.output;

  std::ofstream(dir / "bad.json") << R"({"config": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]})";
  CliRun bad = run("simulate --grasp " + (dir / "bad.json").string() + " --scene " + dir.string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("config has 13 values, expected 14"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}

}  // namespace

namespace {

TEST(CliDatagenGrasps, WritesAGraspSet) {
  fs::path dir = fs::path(::testing::TempDir()) / "vg_cli_datagen_grasps";
  fs::remove_all(dir);
  CliRun r = run("datagen grasps --out " + (dir / "grasps.h5").string() +
                 " --set views_per_object=1 --set grasps_per_view=4 --set objects.primitives=2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("datagen grasps: 8 grasps"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "grasps.h5"));
  // The shipped simulator settings, as the file records them (configs/sim/simulator.yaml).
  const std::string sim = voxgrasp::read_grasp_set_meta((dir / "grasps.h5").string()).simulator_yaml;
  EXPECT_NE(sim.find("friction: 0.59999999999999998\n"), std::string::npos) << sim;  // 0.6, 17 digits
  EXPECT_NE(sim.find("squeeze_slip: true\n"), std::string::npos) << sim;
  CliRun bad = run("datagen grasps --out " + (dir / "g2.h5").string() + " --set grasps_per_vew=4");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("grasps_per_vew"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}

}  // namespace
