// `voxgrasp render` smoke tests: the real binary writes a scene folder; bad input fails with one line.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "tests/tools/cli_runner.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using Result = voxgrasp::test::CliResult;
using voxgrasp::test::run_voxgrasp;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_dir() {
  fs::path p = fs::temp_directory_path() / ("voxgrasp_render_cli_" + std::to_string(::getpid()));
  fs::create_directories(p);
  return p;
}

}  // namespace

TEST(CmdRender, PrimitiveWritesSceneFolder) {
  const fs::path dir = temp_dir();
  const Result r = run_voxgrasp("render --primitive box --seed 4 --out " + (dir / "s").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"depth.png", "depth_preview.png", "camera.yaml", "scene.yaml", "object.obj"})
    EXPECT_GT(fs::file_size(dir / "s" / f), 100u) << f;
  const std::string scene = slurp(dir / "s" / "scene.yaml");
  EXPECT_NE(scene.find("quaternion_xyzw"), std::string::npos) << scene;
  EXPECT_NE(scene.find((dir / "s" / "object.obj").string()), std::string::npos) << scene;
  EXPECT_NE(slurp(dir / "s" / "camera.yaml").find("camera_matrix"), std::string::npos);
  // Same seed, same depth; --no-noise changes it.
  ASSERT_EQ(run_voxgrasp("render --primitive box --seed 4 --out " + (dir / "t").string()).exit_code, 0);
  EXPECT_EQ(slurp(dir / "s" / "depth.png"), slurp(dir / "t" / "depth.png"));
  ASSERT_EQ(run_voxgrasp("render --primitive box --seed 4 --no-noise --out " + (dir / "u").string()).exit_code, 0);
  EXPECT_NE(slurp(dir / "s" / "depth.png"), slurp(dir / "u" / "depth.png"));
  // A mesh file.
  const Result m = run_voxgrasp("render " + (dir / "s" / "object.obj").string() + " --out " + (dir / "m").string());
  EXPECT_EQ(m.exit_code, 0) << m.output;
  EXPECT_TRUE(fs::exists(dir / "m" / "depth.png"));
  fs::remove_all(dir);
}

TEST(CmdRender, BadInputFailsWithOneLine) {
  const fs::path dir = temp_dir();
  Result r = run_voxgrasp("render " + (dir / "missing.ply").string() + " --out " + (dir / "x").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.ply"), std::string::npos) << r.output;
  std::ofstream(dir / "lines.obj") << "v 0 0 0\nv 1 0 0\nl 1 2\n";
  r = run_voxgrasp("render " + (dir / "lines.obj").string() + " --out " + (dir / "x").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("lines.obj"), std::string::npos) << r.output;
  r = run_voxgrasp("render --primitive torus --out " + (dir / "x").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("torus"), std::string::npos) << r.output;
  r = run_voxgrasp("render --out " + (dir / "x").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--primitive"), std::string::npos) << r.output;
  r = run_voxgrasp("render --primitive box --set scene.elevation_min_deg=-3 --out " + (dir / "x").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("elevation"), std::string::npos) << r.output;
  fs::remove_all(dir);
}
