// CLI smoke tests of `voxgrasp datagen reconstruction`: a tiny run, a resumed run, and bad input
// giving one error line and a non-zero exit.
#include <gtest/gtest.h>

#include "tests/tools/cli_runner.h"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using Result = voxgrasp::test::CliResult;
using voxgrasp::test::run_voxgrasp;

class DatagenCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("voxgrasp_test_cli_datagen_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

const std::string kSmall = " --set objects.primitives=2 --set views_per_object=2";

}  // namespace

TEST_F(DatagenCli, ReconstructionWritesAndResumes) {
  Result r = run_voxgrasp("datagen reconstruction" + kSmall + " --max-items 1 --out " + out("r.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 rows written"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("incomplete: run again to resume"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "primitives")) << "default objects are generated next to the output";
  r = run_voxgrasp("datagen reconstruction" + kSmall + " --out " + out("r.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("items 4/4 (complete)"), std::string::npos) << r.output;
}

TEST_F(DatagenCli, PrintConfigShowsTheEffectiveKeys) {
  const Result r = run_voxgrasp("datagen reconstruction --print-config --set perception.choice=nearest_center");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("nearest_center"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ransac_distance"), std::string::npos) << r.output;
}

TEST_F(DatagenCli, BadInputGivesOneErrorLine) {
  const auto expect_one_line_error = [](const Result& r, const std::string& needle) {
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("voxgrasp: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  };
  expect_one_line_error(
      run_voxgrasp("datagen reconstruction --set perception.cluster_tolerance=-1 --out " + out("a.h5")),
      "cluster_tolerance must be > 0");
  expect_one_line_error(run_voxgrasp("datagen reconstruction --set perception.no_such_key=1 --out " + out("a.h5")),
                        "no_such_key");
  expect_one_line_error(run_voxgrasp("datagen reconstruction --meshes " + out("nowhere") + " --out " + out("a.h5")),
                        "is not a folder");
  std::ofstream(out("bad.h5")) << "not hdf5";
  expect_one_line_error(run_voxgrasp("datagen reconstruction" + kSmall + " --out " + out("bad.h5")),
                        "not an HDF5 file");
  EXPECT_NE(run_voxgrasp("datagen").exit_code, 0);  // a kind is required
}

// objects.sources: generated primitives and a folder of meshes at its own scale in one job, each
// object's identity recorded with its scale; bad sources give one error line each.
TEST_F(DatagenCli, MixedObjectSourcesAndTheirErrors) {
  const Result prims = run_voxgrasp("datagen reconstruction --set objects.primitives=2 --out " + out("p/r.h5"));
  ASSERT_EQ(prims.exit_code, 0) << prims.output;
  fs::create_directories(dir_ / "scans");
  fs::copy_file(dir_ / "p" / "primitives" / "prim_000_box.obj", dir_ / "scans" / "box_mm.obj");
  const std::string sources = " --set 'objects.sources=[{primitives: 2}, {meshes: " + out("scans") + ", scale: 0.5}]'";
  Result r = run_voxgrasp("datagen reconstruction --set views_per_object=2" + sources + " --out " + out("m/r.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 objects x 2 views"), std::string::npos) << r.output;
  std::ifstream csv(out("m/r.h5") + ".objects.csv");
  std::string line, last;
  int rows = 0;
  while (std::getline(csv, line)) rows += !line.empty(), last = line;
  EXPECT_EQ(rows, 4);  // the header and three objects
  EXPECT_NE(last.find(",0.5,scans," + out("scans") + "/box_mm.obj"), std::string::npos) << last;

  fs::create_directories(dir_ / "empty");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"[{primitives: 2, colour: red}]", "objects.sources[0]: unknown key 'colour'"},
      {"[{meshes: " + out("scans") + ", scale: 0}]", "objects.sources[0]: scale must be > 0 (got 0)"},
      {"[{meshes: " + out("empty") + "}]", "no mesh files"},
      {"[{primitives: 2, meshes: " + out("scans") + "}]", "needs exactly one of 'primitives' and 'meshes'"},
      {"[]", "objects.sources must be a non-empty list"},
      {"[{primitives: 2, kinds: [box, teapot]}]",
       "objects.sources[0]: kinds: unknown primitive kind 'teapot' (expected box, cylinder, sphere"},
      {"[{meshes: " + out("scans") + ", kinds: all}]", "objects.sources[0]: 'kinds' applies to primitives only"},
  };
  for (const auto& [value, needle] : bad) {
    r = run_voxgrasp("datagen reconstruction --set 'objects.sources=" + value + "' --out " + out("bad/r.h5"));
    EXPECT_NE(r.exit_code, 0) << value << "\n" << r.output;
    EXPECT_NE(r.output.find("voxgrasp: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << value << "\n" << r.output;
    EXPECT_EQ(r.output.find("error"), r.output.rfind("error")) << "one error line:\n" << r.output;
  }
}

// The primitives source's kinds: household kinds cycled in the order given, one file each.
TEST_F(DatagenCli, PrimitivesSourceTakesItsKinds) {
  const Result r = run_voxgrasp(
      "datagen reconstruction --set views_per_object=1 --set 'objects.sources=[{primitives: 3, kinds: [mug, "
      "banana]}]' --out " +
      out("k/r.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 objects x 1 views"), std::string::npos) << r.output;
  for (const char* f : {"prim_000_mug.obj", "prim_001_banana.obj", "prim_002_mug.obj"})
    EXPECT_TRUE(fs::exists(dir_ / "k" / "primitives" / f)) << f;
  const Result twice =
      run_voxgrasp("datagen reconstruction --set 'objects.primitive.kinds=[cup, cup]' --out " + out("t/r.h5"));
  EXPECT_NE(twice.exit_code, 0);
  EXPECT_NE(twice.output.find("objects.primitive.kinds: kind 'cup' is named twice"), std::string::npos) << twice.output;
}
