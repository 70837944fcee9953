// `voxgrasp plan` object choice: --list-objects on real captures (tests/data/real_depth) and
// clutter renders (`render --objects N`), the default object, --object / --pixel / --roi /
// --all-objects, and one clear error for no graspable object and bad flags.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "data/perception/pcd_input.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
#include "tests/plan/random_models.h"
#include "tests/tools/cli_runner.h"

namespace fs = std::filesystem;
using voxgrasp::test::CliResult;
using voxgrasp::test::run_voxgrasp;

namespace {

const std::string kReal = std::string(VOXGRASP_SOURCE_DIR) + "/tests/data/real_depth/";

std::string capture(const std::string& name) {
  return "--depth " + kReal + name + "_depth.png --camera " + kReal + name + "_camera.yaml";
}

// The output line that starts with `prefix` ("" when none).
std::string line_starting(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) return line;
  return "";
}

int count_lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

class CmdPlanObjects : public voxgrasp::test::TempFolderTest {
 protected:
  CmdPlanObjects() : TempFolderTest("voxgrasp_plan_objects") {}
};

}  // namespace

TEST_F(CmdPlanObjects, ListObjectsOnTheLaptopCaptureMarksTheLaptopTooLargeAndTheBoxDefault) {
  const CliResult r = run_voxgrasp("plan " + capture("laptop_box_floor") + " --list-objects --out " + path("o"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_regular_file(path("o/objects.png")));
  // Object 0 (most pixels) is the laptop; the box is the default.
  EXPECT_NE(line_starting(r.output, "  0 ").find("too large for the hand"), std::string::npos) << r.output;
  const std::string chosen = line_starting(r.output, "default object: ");
  ASSERT_FALSE(chosen.empty()) << r.output;
  const std::string id = chosen.substr(16, chosen.find(' ', 16) - 16);
  const std::string row = line_starting(r.output, "  " + id + " ");
  EXPECT_NE(row.find("graspable"), std::string::npos) << r.output;
  EXPECT_NE(line_starting(r.output, "plane 0: ").find("supporting plane"), std::string::npos) << r.output;
}

TEST_F(CmdPlanObjects, PlansOnTheBoxByDefaultAndFailsClearlyInTheOfficeRoom) {
  voxgrasp::test::write_random_plan_models(path("models"));
  const std::string models = " --models " + path("models") + " --starts 2";
  const CliResult r = run_voxgrasp("plan " + capture("laptop_box_floor") + models + " --out " + path("p"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_regular_file(path("p/plan.json")));
  EXPECT_TRUE(fs::is_regular_file(path("p/objects.png")));
  // The box (about 25 x 17 x 9 cm, 0.97 m away) and graspable.
  const std::string object = line_starting(r.output, "object ");
  EXPECT_NE(object.find("m away: graspable"), std::string::npos) << r.output;
  EXPECT_NE(object.find("0.09"), std::string::npos) << r.output;

  const CliResult office = run_voxgrasp("plan " + capture("office_room") + models + " --out " + path("q"));
  EXPECT_NE(office.exit_code, 0);
  EXPECT_EQ(count_lines(office.output), 1) << office.output;
  EXPECT_EQ(office.output.rfind("voxgrasp: error: no graspable object: ", 0), 0u) << office.output;
  EXPECT_NE(office.output.find("out of reach"), std::string::npos) << office.output;
  EXPECT_FALSE(fs::exists(path("q/plan.json")));
}

TEST_F(CmdPlanObjects, ClutterRenderPixelRoiObjectAndAllObjects) {
  const CliResult rendered = run_voxgrasp("render --objects 3 --seed 11 --out " + path("s"));
  ASSERT_EQ(rendered.exit_code, 0) << rendered.output;
  for (const char* f : {"depth.png", "camera.yaml", "labels.png", "objects.yaml", "object_3.obj"})
    EXPECT_TRUE(fs::is_regular_file(path(std::string("s/") + f))) << f;
  std::ifstream yaml(path("s/objects.yaml"));
  std::stringstream text;
  text << yaml.rdbuf();
  EXPECT_NE(text.str().find("label: 3"), std::string::npos) << text.str();
  const std::string scene = " --depth " + path("s/depth.png") + " --camera " + path("s/camera.yaml");
  const CliResult list = run_voxgrasp("plan" + scene + " --list-objects --out " + path("l"));
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_NE(line_starting(list.output, "  2 ").find("graspable"), std::string::npos) << list.output;

  voxgrasp::test::write_random_plan_models(path("models"));
  const std::string models = " --models " + path("models") + " --starts 2";
  const CliResult by_id = run_voxgrasp("plan" + scene + models + " --object 1 --out " + path("a"));
  ASSERT_EQ(by_id.exit_code, 0) << by_id.output;
  EXPECT_EQ(line_starting(by_id.output, "object ").rfind("object 1: ", 0), 0u) << by_id.output;
  const CliResult all = run_voxgrasp("plan" + scene + models + " --all-objects --out " + path("b"));
  ASSERT_EQ(all.exit_code, 0) << all.output;
  for (int id = 0; id < 3; ++id) EXPECT_TRUE(fs::is_regular_file(path("b/plan_" + std::to_string(id) + ".json"))) << id;
}

TEST_F(CmdPlanObjects, BadFlagsGiveOneClearError) {
  const std::string base = "plan " + capture("laptop_box_floor") + " --models " + path("none") + " --out " + path("x");
  const auto fails_with = [&](const std::string& flags, const std::string& needle) {
    const CliResult r = run_voxgrasp(base + " " + flags);
    EXPECT_NE(r.exit_code, 0) << flags;
    EXPECT_EQ(count_lines(r.output), 1) << flags << ": " << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << flags << ": " << r.output;
  };
  fails_with("--pixel 10", "plan: --pixel expects U,V (integers, pixels), got '10'");
  fails_with("--pixel 700,20", "pixel (700, 20) is outside the 640x480 image");
  fails_with("--pixel 320,420", "pixel (320, 420) is on the supporting plane, not on an object");
  fails_with("--roi 600,400,100,100", "ROI 600,400,100,100 (x, y, width, height) is not inside the 640x480 image");
  fails_with("--roi a,b,c,d", "plan: --roi expects X,Y,W,H");
  fails_with("--object 99", "object 99 does not exist");
  fails_with("--object 1 --pixel 3,4", "plan: give at most one of --object, --pixel, --roi and --all-objects");
  fails_with("--depth-scale 0", "depth scale 0 (values per metre) must be > 0");
}

TEST_F(CmdPlanObjects, OrganizedCloudPlansWithFittedIntrinsics) {
  // The laptop capture as an organized PCD (NaN = no reading), without a camera YAML.
  const voxgrasp::Camera cam = voxgrasp::load_camera_yaml(kReal + "laptop_box_floor_camera.yaml");
  voxgrasp::write_organized_pcd(voxgrasp::read_depth(kReal + "laptop_box_floor_depth.png"), cam.intrinsics,
                                path("scene.pcd"));
  const CliResult r = run_voxgrasp("plan --cloud " + path("scene.pcd") + " --list-objects --out " + path("o"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fx 525.00, fy 525.00, cx 320.00, cy 240.00"), std::string::npos) << r.output;
  const CliResult png = run_voxgrasp("plan " + capture("laptop_box_floor") + " --list-objects --out " + path("p"));
  EXPECT_EQ(line_starting(r.output, "default object: "), line_starting(png.output, "default object: "));
  // Not organized, not a PCD, or both inputs: one line each.
  {
    std::ofstream f(path("flat.pcd"));
    f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n0 0 1\n0.1 0 1\n0 0.1 1\n";
  }
  { std::ofstream(path("junk.pcd")) << "not a point cloud\n"; }
  for (const auto& [flags, needle] : std::vector<std::pair<std::string, std::string>>{
           {"--cloud " + path("flat.pcd"), "is not organized (width 3, height 1)"},
           {"--cloud " + path("junk.pcd"), "is not a readable PCD file"},
           {"--cloud " + path("scene.pcd") + " " + capture("laptop_box_floor"),
            "plan: give --depth or --cloud, not both"}}) {
    const CliResult bad = run_voxgrasp("plan " + flags + " --list-objects --out " + path("x"));
    EXPECT_NE(bad.exit_code, 0) << flags;
    EXPECT_EQ(count_lines(bad.output), 1) << bad.output;
    EXPECT_NE(bad.output.find(needle), std::string::npos) << bad.output;
  }
}
