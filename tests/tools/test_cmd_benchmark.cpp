// `voxgrasp benchmark` end to end with the real binary at toy size: the four models trained by
// `voxgrasp train` on the toy data sets (tests/train/toy_data.h, as test_cmd_train), then
// configs/benchmark_small.yaml (2 generated primitives × 1 pose × both types × 4 planners): the
// CSV has one row per trial, the JSON table's rates are in [0, 1] and its counts add up; with
// `--set judge=both` every simulated plan has the MuJoCo verdict too; and bad input (models
// missing, an empty mesh folder, an unknown planner or judge, the training meshes) gives one
// clear error line and a non-zero exit.
#include <gtest/gtest.h>

#include "tests/tools/cli_runner.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../train/toy_data.h"
#include "data/geometry/primitives.h"

namespace fs = std::filesystem;

namespace {

using voxgrasp::test::run_voxgrasp;

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// Trains the toy models once for the whole suite (a few seconds).
class BenchmarkCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("vg_cli_benchmark_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    voxgrasp::test::write_toy_reconstruction(path("rec.h5"), 8, 3, 1);
    voxgrasp::test::write_toy_grasps(path("grasps.h5"), 8, 30, 2);
    for (const std::string model : {"autoencoder", "classifier", "mdn", "gmm"}) {
      std::string a = "train -q --config configs/train/small/" + model + ".yaml --out " + path("models");
      a += " --set data=" + (model == "autoencoder" ? path("rec.h5") : path("grasps.h5"));
      if (model != "gmm") a += " --set epochs=2";
      if (model == "classifier" || model == "mdn") a += " --set encoder=" + path("models/autoencoder.h5");
      const auto r = run_voxgrasp(a);
      trained_ = trained_ && r.exit_code == 0;
      if (r.exit_code != 0) train_log_ += model + ":\n" + r.output;
    }
  }
  static void TearDownTestSuite() {  // VG_KEEP_TEST_DIR=1 keeps the models for a look
    if (!std::getenv("VG_KEEP_TEST_DIR")) fs::remove_all(dir_);
  }
  void SetUp() override { ASSERT_TRUE(trained_) << train_log_; }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }
  static std::string bench(const std::string& out, const std::string& extra = "") {
    return "benchmark --config configs/benchmark_small.yaml --models " + path("models") + " --out " + path(out) + " " +
           extra;
  }
  static fs::path dir_;
  static bool trained_;
  static std::string train_log_;
};
fs::path BenchmarkCli::dir_;
bool BenchmarkCli::trained_ = true;
std::string BenchmarkCli::train_log_;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) {
      out.push_back(field);
      field.clear();
    } else field += c;
  }
  out.push_back(field);
  return out;
}

}  // namespace

TEST_F(BenchmarkCli, WritesOneCsvRowPerTrialAndConsistentTables) {
  const auto r = run_voxgrasp(bench("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* what :
       {"side grasps", "overhead grasps", "median ms", "p95 ms", "heuristic", "uniform", "gmm", "mdn", "benchmark.csv"})
    EXPECT_TRUE(contains(r.output, what)) << what << " missing in:\n" << r.output;
  std::printf("%s", r.output.c_str());  // the table, for whoever reads the test log

  // CSV: 2 objects x 1 pose x 2 types x 4 planners (fewer only if a scene's perception failed).
  std::ifstream f(path("out/benchmark.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  const std::vector<std::string> header = split(line);
  ASSERT_EQ(header.size(), 22u) << line;
  EXPECT_EQ(header[4], "planner");
  EXPECT_EQ(header[5], "predicted");
  EXPECT_EQ(header[7], "outcome");
  EXPECT_EQ(header[10], "status");
  EXPECT_EQ(header[19], "physics_outcome");
  int rows = 0, held = 0;
  std::map<std::string, int> per_planner;
  while (std::getline(f, line)) {
    const auto v = split(line);
    ASSERT_EQ(v.size(), 22u) << line;
    EXPECT_EQ(v[19], "not_judged") << line;
    ++rows;
    ++per_planner[v[4]];
    const double p = std::stod(v[5]);
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
    EXPECT_TRUE(v[3] == "side" || v[3] == "overhead") << line;
    EXPECT_TRUE(v[10] == "success" || v[10] == "collision" || v[10] == "failed") << line;
    held += std::stoi(v[8]);
    EXPECT_EQ(v[8] == "1", v[7] == "held") << line;
  }
  EXPECT_EQ(rows, 16) << "a scene was skipped?\n" << r.output;
  for (const char* p : {"heuristic", "uniform", "gmm", "mdn"}) EXPECT_EQ(per_planner[p], rows / 4) << p;

  // JSON: every cell's rate in [0, 1]; trials of the "all" cells and the per-planner counts add up.
  std::ifstream jf(path("out/benchmark.json"));
  std::stringstream js;
  js << jf.rdbuf();
  const std::string json = js.str();
  EXPECT_TRUE(contains(json, "\"trials\": " + std::to_string(rows))) << json;
  const std::regex rate("\"rate\": ([0-9.eE+-]+)");
  int rates = 0;
  for (auto it = std::sregex_iterator(json.begin(), json.end(), rate); it != std::sregex_iterator(); ++it) {
    const double v = std::stod((*it)[1]);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
    ++rates;
  }
  EXPECT_EQ(rates, 2 * 3 * 4 + 4);  // types x (2 objects + all) x planners, + one per planner
  const std::regex cell(
      "\"trials\": ([0-9]+), \"held\": ([0-9]+), [^{]*\"status\": \\{\"success\": ([0-9]+), "
      "\"collision\": ([0-9]+), \"failed\": ([0-9]+)\\}");
  int cells = 0, held_all = 0;
  for (auto it = std::sregex_iterator(json.begin(), json.end(), cell); it != std::sregex_iterator(); ++it) {
    const int n = std::stoi((*it)[1]);
    EXPECT_LE(std::stoi((*it)[2]), n);
    EXPECT_EQ(std::stoi((*it)[3]) + std::stoi((*it)[4]) + std::stoi((*it)[5]), n) << (*it)[0];
    if (cells >= 2 * 3 * 4) held_all += std::stoi((*it)[2]);  // the per-planner cells come last
    ++cells;
  }
  EXPECT_EQ(cells, rates);
  EXPECT_EQ(held_all, held);

  // --json prints the same JSON.
  const auto rj = run_voxgrasp(bench("out_json", "--json"));
  ASSERT_EQ(rj.exit_code, 0) << rj.output;
  EXPECT_TRUE(contains(rj.output, "{\"objects\": [\"prim_000_box\", \"prim_001_cylinder\"]")) << rj.output;
}

TEST_F(BenchmarkCli, JudgeBothAddsTheMujocoVerdicts) {
  const auto r = run_voxgrasp(bench("out_both", "--set judge=both --set montage.write=false"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* what : {"judge both", "side grasps, quasi-static judge: ", "side grasps, MuJoCo judge: ",
                           "overhead grasps, MuJoCo judge: ", "all grasps: the judges agree on ", "Cohen's kappa",
                           "MuJoCo outcome of the simulated plans"})
    EXPECT_TRUE(contains(r.output, what)) << what << " missing in:\n" << r.output;
  std::printf("%s", r.output.c_str());
  std::ifstream f(path("out_both/benchmark.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  const std::vector<std::string> header = split(line);
  ASSERT_EQ(header.size(), 22u) << line;
  EXPECT_EQ(header[19], "physics_outcome");
  EXPECT_EQ(header[20], "physics_held");
  EXPECT_EQ(header[21], "physics_reason");
  int rows = 0, judged = 0;
  while (std::getline(f, line)) {
    const auto v = split(line);
    ASSERT_EQ(v.size(), 22u) << line;
    ++rows;
    if (v[7] == "not_simulated") {
      EXPECT_EQ(v[19], "not_judged") << line;
      continue;
    }
    ++judged;
    EXPECT_TRUE(v[19] == "held" || v[19] == "dropped" || v[19] == "pushed" || v[19] == "collision" ||
                v[19] == "no_contact")
        << line;
    EXPECT_EQ(v[20], v[19] == "held" ? "1" : "0") << line;
  }
  EXPECT_EQ(rows, 16) << r.output;
  EXPECT_GT(judged, 0);
  std::ifstream jf(path("out_both/benchmark.json"));
  std::stringstream js;
  js << jf.rdbuf();
  const std::string json = js.str();
  const std::vector<std::string> keys = {"\"judge\": \"both\"", "\"mujoco\": {\"table\": {", "\"agreement\": {",
                                         "\"all\": {\"pairs\": " + std::to_string(judged)};
  for (const std::string& key : keys) EXPECT_TRUE(contains(json, key)) << key << " missing in " << json;
  // The physics settings are read strictly too.
  const auto bad =
      run_voxgrasp(bench("out_both_bad", "--set judge=mujoco --set physics_config=" + std::string(VOXGRASP_SOURCE_DIR) +
                                             "/configs/sim/simulator.yaml"));
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_TRUE(contains(bad.output, "voxgrasp: error: ")) << bad.output;
  EXPECT_TRUE(contains(bad.output, "unknown key")) << bad.output;
}

TEST_F(BenchmarkCli, BadInputGivesOneClearError) {
  // Models missing from the folder.
  fs::create_directories(path("no_models"));
  auto r = run_voxgrasp("benchmark --config configs/benchmark_small.yaml --models " + path("no_models") + " --out " +
                        path("e1"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "voxgrasp: error: models: ")) << r.output;
  EXPECT_TRUE(contains(r.output, "classifier.h5 is missing")) << r.output;
  // An empty mesh folder.
  fs::create_directories(path("empty_meshes"));
  r = run_voxgrasp(bench("e2", "--meshes " + path("empty_meshes")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "voxgrasp: error: ")) << r.output;
  EXPECT_TRUE(contains(r.output, path("empty_meshes"))) << r.output;
  // An unknown planner.
  r = run_voxgrasp(bench("e3", "--set planners=[heuristic,random]"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "voxgrasp: error: benchmark: unknown planner 'random'")) << r.output;
  // An unknown judge.
  r = run_voxgrasp(bench("e7", "--set judge=physics"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "judge 'physics' (expected quasi_static, mujoco or both)")) << r.output;
  EXPECT_EQ(r.output.find("error"), r.output.rfind("error")) << "one error line:\n" << r.output;
  // An unknown L-BFGS-B solver.
  r = run_voxgrasp(bench("e8", "--set plan.optimizer=scipy"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "unknown L-BFGS-B solver 'scipy' (expected own or reference)")) << r.output;
  // Generated objects with the grasp data's seed would be the training objects.
  r = run_voxgrasp(bench("e6", "--set objects.seed=1"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "the generated objects would be the training objects")) << r.output;
  // The training meshes: the trainer recorded data: DIR/grasps.h5, so DIR/primitives is where
  // `datagen` put the generated training objects.
  voxgrasp::PrimitiveOptions prim;
  prim.max_extent = 0.15;
  voxgrasp::write_primitive_set(path("primitives"), 2, 1, prim);
  r = run_voxgrasp(bench("e4", "--meshes " + path("primitives")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "is a training meshes folder of the models")) << r.output;
  // A copy of a training mesh in another folder.
  fs::create_directories(path("copies"));
  fs::copy_file(path("primitives/prim_001_cylinder.obj"), path("copies/cyl.obj"));
  r = run_voxgrasp(bench("e5", "--meshes " + path("copies")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "is identical to training mesh")) << r.output;
  fs::remove_all(path("primitives"));
}
