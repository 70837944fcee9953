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
#include <utility>
#include <vector>

#include "data/io/reconstruction_dataset.h"
#include "tests/plan/random_models.h"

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
  // `primitives` generated primitives (a reconstruction run into p/), the first of them copied to
  // scans/box.obj as a mesh folder.
  void primitive_as_scan(int primitives) {
    const Result r =
        voxgrasp::test::run_voxgrasp("datagen reconstruction --set objects.primitives=" + std::to_string(primitives) +
                                     " --set views_per_object=1 --out " + out("p/r.h5"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    fs::create_directories(dir_ / "scans");
    fs::copy_file(dir_ / "p" / "primitives" / "prim_000_box.obj", dir_ / "scans" / "box.obj");
  }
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
  std::vector<std::pair<std::string, std::string>> bad = {
      {"[{primitives: 2, colour: red}]", "objects.sources[0]: unknown key 'colour'"},
      {"[{meshes: " + out("scans") + ", scale: 0}]", "objects.sources[0]: scale must be > 0 (got 0)"},
      {"[{meshes: " + out("empty") + "}]", "no mesh files"},
      {"[{primitives: 2, meshes: " + out("scans") + "}]", "needs exactly one of 'primitives' and 'meshes'"},
      {"[]", "objects.sources must be a non-empty list"},
      {"[{primitives: 2, kinds: [box, teapot]}]",
       "objects.sources[0]: kinds: unknown primitive kind 'teapot' (expected box, cylinder, sphere"},
      {"[{meshes: " + out("scans") + ", kinds: all}]", "objects.sources[0]: 'kinds' applies to primitives only"},
  };
  for (const char* views : {"0", "2.5", "-1", "many", "[3]"})
    bad.push_back({"[{meshes: " + out("scans") + ", views_per_object: " + views + "}]",
                   std::string("objects.sources[0]: views_per_object must be a whole number >= 1 (got '")});
  bad.push_back(
      {"[{meshes: " + out("scans") + ", units: inch}]", "objects.sources[0]: units must be m, cm or mm (got 'inch')"});
  bad.push_back({"[{primitives: 2, units: mm}]", "objects.sources[0]: 'units' applies to meshes only"});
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

// A source's own views_per_object: its objects get that many items, the others the job's; the
// rows, shards, merge and resume all follow the per-object counts, and a resume with other counts
// is refused naming the object.
TEST_F(DatagenCli, PerSourceViewsPerObject) {
  ASSERT_NO_FATAL_FAILURE(primitive_as_scan(2));
  Result r;
  const auto sources = [&](int scan_views) {
    return " --set views_per_object=2 --set 'objects.sources=[{primitives: 2}, {meshes: " + out("scans") +
           ", views_per_object: " + std::to_string(scan_views) + "}]'";
  };
  r = run_voxgrasp("datagen reconstruction" + sources(5) + " --out " + out("m/r.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 objects, 9 views (primitives: 2 x 2, scans: 1 x 5)"), std::string::npos) << r.output;
  std::vector<int> rows_of(3, 0);
  std::vector<std::int64_t> views;
  {  // closed before the runs below open the file
    const voxgrasp::ReconstructionReader whole(out("m/r.h5"));
    EXPECT_EQ(whole.meta().object_views, (std::vector<std::int64_t>{2, 2, 5}));
    for (std::int64_t i = 0; i < whole.size(); ++i) {
      const voxgrasp::ReconstructionItem item = whole.read(i);
      ASSERT_GE(item.object, 0);
      ASSERT_LT(item.object, 3);
      ++rows_of[static_cast<size_t>(item.object)];
      const std::int64_t first = item.object * 2;  // items of object m start at 2m (m < 2), the scan's at 4
      EXPECT_GE(item.view, first) << i;
      EXPECT_LT(item.view, item.object < 2 ? first + 2 : 9) << i;
      views.push_back(item.view);
    }
  }
  EXPECT_GE(rows_of[2], 3) << "the scan's 5 views (few skipped)";
  EXPECT_LE(rows_of[2], 5);
  EXPECT_LE(rows_of[0], 2);

  // Three shards merged (items [0, 3), [3, 6), [6, 9): the second and third cut the scan's views):
  // the same items as the single run.
  for (const char* shard : {"0/3", "1/3", "2/3"}) {
    r = run_voxgrasp("datagen reconstruction" + sources(5) + " --shard " + shard + " --out " + out("s/r.h5"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  r = run_voxgrasp("datagen merge --out " + out("s/r.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  {
    const voxgrasp::ReconstructionReader merged(out("s/r.h5"));
    ASSERT_EQ(merged.size(), static_cast<std::int64_t>(views.size()));
    for (std::int64_t i = 0; i < merged.size(); ++i) EXPECT_EQ(merged.read(i).view, views[static_cast<size_t>(i)]);
    EXPECT_EQ(merged.meta().object_views, (std::vector<std::int64_t>{2, 2, 5}));
  }

  // Resumed with the same counts: nothing left to do; with another count for the scans: refused.
  r = run_voxgrasp("datagen reconstruction" + sources(5) + " --out " + out("m/r.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(voxgrasp::ReconstructionReader(out("m/r.h5")).size(), static_cast<std::int64_t>(views.size()));
  r = run_voxgrasp("datagen reconstruction" + sources(4) + " --out " + out("m/r.h5"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("object 2 (" + out("scans") + "/box.obj) has 5 views in the file, this run gives it 4"),
            std::string::npos)
      << r.output;
}

namespace {

// An axis-aligned box of `sx` × `sy` × `sz` (in the file's units) centred on the origin, as OBJ.
void write_box_obj(const fs::path& path, double sx, double sy, double sz) {
  std::ofstream f(path);
  for (int i = 0; i < 8; ++i)
    f << "v " << (i & 1 ? 0.5 : -0.5) * sx << ' ' << (i & 2 ? 0.5 : -0.5) * sy << ' ' << (i & 4 ? 0.5 : -0.5) * sz
      << "\n";
  // Outward quads (1-based): -x, +x, -y, +y, -z, +z.
  f << "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf 5 6 8 7\n";
}

}  // namespace

// A folder of millimetre files: refused with one error naming the file and the fix, loaded with
// `units: mm` (recorded as scale 0.001).
TEST_F(DatagenCli, MillimetreMeshesNeedUnitsMm) {
  fs::create_directories(dir_ / "mm");
  write_box_obj(dir_ / "mm" / "box.obj", 60, 80, 100);
  const std::string base =
      "datagen reconstruction --set views_per_object=1 --set 'objects.sources=[{meshes: " + out("mm");
  Result r = run_voxgrasp(base + "}]' --out " + out("a/r.h5"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("voxgrasp: error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mesh '" + out("mm") + "/box.obj' is 100 m across at scale 1"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("'units: mm' (or 'scale: 0.001')"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("error"), r.output.rfind("error")) << "one error line:\n" << r.output;
  r = run_voxgrasp(base + ", units: mm}]' --out " + out("b/r.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream csv(out("b/r.h5") + ".objects.csv");
  std::string line, last;
  while (std::getline(csv, line))
    if (!line.empty()) last = line;
  EXPECT_NE(last.find(",0.001,mm,"), std::string::npos) << last;
}

// `datagen grasps` with a box wider than the hand: it ends with the count and the name, exit 0.
TEST_F(DatagenCli, GraspsSkipObjectsWiderThanTheHand) {
  fs::create_directories(dir_ / "big");
  write_box_obj(dir_ / "big" / "crate.obj", 0.4, 0.45, 0.5);
  const Result r = run_voxgrasp(
      "datagen grasps --set views_per_object=1 --set grasps_per_view=2 --set 'objects.sources=[{primitives: 1}, "
      "{meshes: " +
      out("big") + "}]' --out " + out("g/g.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("skipped 1 object wider than the hand (span "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" m): crate.obj"), std::string::npos) << r.output;
}

// `datagen summary`: the whole file, each source and (--objects) each object of a small mixed
// grasp file; a file that is missing or not a grasp file is one error naming it.
TEST_F(DatagenCli, SummaryCountsAGraspFilePerSourceAndObject) {
  ASSERT_NO_FATAL_FAILURE(primitive_as_scan(1));
  Result r = run_voxgrasp(
      "datagen grasps --set views_per_object=1 --set grasps_per_view=4 --set "
      "'objects.sources=[{primitives: 1}, {meshes: " +
      out("scans") + ", name: scans}]' --out " + out("g/grasps.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_voxgrasp("datagen summary " + out("g/grasps.h5") + " --objects");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(out("g/grasps.h5") + ": 8 grasps, 2 objects, 2 scenes, grasp vector version 2"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("source primitives (1 objects, 1 scenes):"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("source scans (1 objects, 1 scenes):"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  scans        "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("box.obj"), std::string::npos) << r.output;
  r = run_voxgrasp("datagen summary " + out("g/grasps.h5") + " --heights 0.02");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("source scans:\ntype       height cm"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("source primitives:\ntype       height cm"), std::string::npos) << r.output;
  for (const std::string& bad : {out("none.h5"), out("p/r.h5")}) {
    r = run_voxgrasp("datagen summary " + bad);
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("voxgrasp: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(bad), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("error"), r.output.rfind("error")) << "one error line:\n" << r.output;
  }
}

// Proposals from a models folder (small random-weight models): the planned grasps are counted, and
// each bad setting is one error line.
TEST_F(DatagenCli, GraspsTakeProposalsFromAModelsFolder) {
  voxgrasp::test::write_random_plan_models(dir_ / "models");
  const std::string base =
      "datagen grasps" + kSmall + " --set grasps_per_view=4 --set proposals.models=" + out("models");
  Result r = run_voxgrasp(base + " --set proposals.per_view=2 --set proposals.objects=all --out " + out("g.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("proposals: 2 per view from " + out("models") + " (mdn prior) on every object"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("proposals: 8 of this run's grasps planned"), std::string::npos) << r.output;
  r = run_voxgrasp("datagen summary " + out("g.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("some grasps were planned (datagen proposals; `proposals` attribute): models: "),
            std::string::npos)
      << r.output;
  // The file records the settings; resuming it with others is refused.
  r = run_voxgrasp(base + " --set proposals.per_view=1 --set proposals.objects=all --out " + out("g.h5"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("was written with proposals 'models: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("per_view: 2"), std::string::npos) << r.output;
  // A models folder moved (its files unchanged) is the same proposals; a changed model file is not.
  fs::rename(dir_ / "models", dir_ / "moved");
  const std::string moved = "datagen grasps" + kSmall +
                            " --set grasps_per_view=4 --set proposals.models=" + out("moved") +
                            " --set proposals.per_view=2 --set proposals.objects=all --out " + out("g.h5");
  r = run_voxgrasp(moved);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  voxgrasp::MdnConfig other = voxgrasp::MdnConfig::small();
  other.encoder.grid = 32;
  other.seed = 99;
  voxgrasp::Mdn<float> changed(other);
  voxgrasp::save_checkpoint((dir_ / "moved" / "mdn.h5").string(), voxgrasp::Mdn<float>::kKind, changed.config_yaml(),
                            changed);
  r = run_voxgrasp(moved);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("was written with proposals 'models: "), std::string::npos) << r.output;
  fs::rename(dir_ / "moved", dir_ / "models");

  const std::vector<std::pair<std::string, std::string>> bad = {
      {" --set proposals.per_view=5 --set proposals.objects=all", "proposals.per_view must be in [0, 4] (got 5)"},
      {" --set proposals.per_view=2 --set proposals.prior=flat",
       "proposals.prior must be uniform, gmm or mdn (got 'flat')"},
      {" --set proposals.per_view=2 --set proposals.objects=some", "proposals.objects must be training or all"},
      // The random models have no run folders: their training objects cannot be told.
      {" --set proposals.per_view=2", "cannot tell the classifier's training objects without its split"},
      {" --set proposals.per_view=2 --set proposals.objects=all --set proposals.plan.start_draws=0",
       "proposals.plan: planner: start_draws is 0"},
  };
  for (const auto& [set, needle] : bad) {
    r = run_voxgrasp(base + set + " --out " + out("bad.h5"));
    EXPECT_NE(r.exit_code, 0) << set;
    EXPECT_NE(r.output.find(needle), std::string::npos) << set << "\n" << r.output;
    EXPECT_EQ(r.output.find("terminate"), std::string::npos) << r.output;
  }
  // A classifier whose training objects are known, none of them among this job's objects.
  r = run_voxgrasp("datagen grasps" + kSmall + " --set seed=5 --set objects.primitives=3 --out " + out("other/g.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  fs::create_directories(dir_ / "models" / "classifier");
  std::ofstream(dir_ / "models" / "classifier" / "config.yaml") << "data: " << out("other/g.h5") << "\n";
  std::ofstream(dir_ / "models" / "classifier" / "split.yaml")
      << "train_objects: [0, 1]\nval_objects: [2]\ntest_objects: []\n";
  r = run_voxgrasp(base + " --set proposals.per_view=2 --out " + out("bad.h5"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("proposals.objects is training, but none of the 2 objects is in the train split"),
            std::string::npos)
      << r.output;
  r = run_voxgrasp("datagen grasps" + kSmall + " --set proposals.per_view=2 --out " + out("bad.h5"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("proposals.per_view is 2 but proposals.models names no models folder"), std::string::npos)
      << r.output;
  r = run_voxgrasp("datagen grasps" + kSmall + " --set proposals.per_view=2 --set proposals.models=" + out("nowhere") +
                   " --out " + out("bad.h5"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("proposals.models " + out("nowhere") + " is not a folder"), std::string::npos) << r.output;
}
