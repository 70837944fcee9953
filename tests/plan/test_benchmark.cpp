// The simulated planning benchmark at toy size: 2 generated primitives × 1 pose × both grasp
// types × the 4 planners with small random-weight models (and a GMM fitted to heuristic samples):
// every trial is accounted for in the tables, rates and probabilities are in [0, 1], the CSV has
// one row per trial, the result does not depend on the parallel level or thread count, and bad
// input gives one clear error. With judge = both every simulated plan also has MuJoCo's verdict,
// counted per judge, with the judges' agreement (Cohen's κ checked by hand).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "data/geometry/primitives.h"
#include "data/hand/hand_model.h"
#include "data/hand/heuristic_planner.h"
#include "nn/gmm.h"
#include "plan/benchmark.h"
#include "tests/plan/random_models.h"

using namespace voxgrasp;
namespace fs = std::filesystem;

namespace {

const std::string kHandYaml = std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("voxgrasp_benchmark_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// classifier.h5 and mdn.h5 with random weights (32³ encoder), gmm.h5 fitted to heuristic side and
// overhead samples for a 8 × 6 × 12 cm box: the models folder layout of `voxgrasp plan`.
std::string write_models(const fs::path& dir, bool with_gmm = true) {
  test::write_random_plan_models(dir);
  if (with_gmm) {
    auto hand = HandModel::load(kHandYaml);
    HeuristicPlanner heur(hand, load_heuristic_planner_options(kHandYaml, *hand));
    Rng rng(5);
    GraspGmm gmm;  // grasp vector version 2: a mixture per type
    for (int type = 0; type < 2; ++type) {
      Eigen::MatrixXd x(200, hand->grasp_dims());
      for (int i = 0; i < x.rows(); ++i)
        x.row(i) = heur.sample(Eigen::Vector3d(0.08, 0.06, 0.12), rng, type).theta.transpose();
      gmm.mixtures.push_back(Gmm::fit(x));
    }
    save_grasp_gmm((dir / "gmm.h5").string(), gmm);
  }
  return dir.string();
}

BenchmarkOptions toy_options(const fs::path& dir) {
  BenchmarkOptions o;
  PrimitiveOptions prim;
  prim.max_extent = 0.15;
  o.mesh_paths = write_primitive_set((dir / "objects").string(), 2, 9001, prim);
  o.models_dir = write_models(dir / "models");
  o.hand_yaml = kHandYaml;
  auto hand = HandModel::load(kHandYaml);
  o.heuristic = load_heuristic_planner_options(kHandYaml, *hand);
  o.poses_per_object = 1;
  o.planner.starts = 2;
  o.planner.max_replacements = 1;
  o.progress = nullptr;
  return o;
}

// The fields of one CSV line ("a,\"b,c\",d" → a | b,c | d).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

void expect_error(const std::function<void()>& f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no throw, expected an error containing '" << what << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Benchmark, EveryTrialIsCountedAndTheOutputsAgree) {
  const fs::path dir = scratch("counts");
  BenchmarkOptions o = toy_options(dir);
  o.threads = 2;
  o.montage_path = (dir / "montage.png").string();  // the MDN's side grasps (the defaults)
  const BenchmarkResult r = run_benchmark(o);
  ASSERT_EQ(r.objects.size(), 2u);
  ASSERT_EQ(r.scenes.size(), 2u);
  EXPECT_EQ(r.skipped_scenes(), 0) << r.table_text();
  const int per_scene = 2 * kNumBenchmarkPlanners;
  ASSERT_EQ(static_cast<int>(r.trials.size()), per_scene * (2 - r.skipped_scenes()));

  int simulated = 0;
  for (const BenchmarkTrial& t : r.trials) {
    EXPECT_GE(t.predicted, 0.0);
    EXPECT_LE(t.predicted, 1.0);
    EXPECT_GE(t.starts_run, 1);
    EXPECT_LE(t.colliding_starts, t.starts_run);
    EXPECT_LE(t.colliding_initial, t.starts_run);
    EXPECT_GE(t.seconds, 0.0);
    if (t.planner == BenchmarkPlanner::kHeuristic) {
      EXPECT_EQ(t.starts_run, 1);
    } else {
      EXPECT_LE(t.starts_run, o.planner.starts + o.planner.max_replacements);
    }
    // A plan is simulated unless the planner failed; a collision-free plan is never "failed".
    EXPECT_EQ(t.simulated, t.status != PlanStatus::kFailed);
    if (t.status == PlanStatus::kCollision) {
      EXPECT_GE(t.colliding_starts, 1);
    }
    simulated += t.simulated ? 1 : 0;
  }

  const int all = static_cast<int>(r.objects.size());
  int total = 0, outcome_total = 0;
  for (BenchmarkPlanner p : r.planners) {
    const BenchmarkCell pc = r.planner_cell(p);
    EXPECT_EQ(pc.trials, 2 * (2 - r.skipped_scenes()));
    EXPECT_EQ(pc.status[0] + pc.status[1] + pc.status[2], pc.trials);
    EXPECT_LE(pc.held_when_plan_free, pc.status[0]);
    total += pc.trials;
    for (int k = 0; k < kNumGraspOutcomes; ++k) outcome_total += pc.outcomes[k];
    for (GraspType type : r.types) {
      const BenchmarkCell a = r.cell(all, p, type);
      int sum = 0, held = 0;
      for (int obj = 0; obj < all; ++obj) {
        const BenchmarkCell c = r.cell(obj, p, type);
        EXPECT_GE(c.rate(), 0.0);
        EXPECT_LE(c.rate(), 1.0);
        EXPECT_GE(c.mean_predicted(), 0.0);
        EXPECT_LE(c.mean_predicted(), 1.0);
        sum += c.trials;
        held += c.held;
      }
      EXPECT_EQ(a.trials, sum);
      EXPECT_EQ(a.held, held);
      EXPECT_EQ(a.outcomes[0], a.held);
    }
    const BenchmarkTiming tm = r.timing(p);
    EXPECT_EQ(tm.count, pc.trials);
    EXPECT_LE(tm.median, tm.p95 + 1e-15);
  }
  EXPECT_EQ(total, static_cast<int>(r.trials.size()));
  EXPECT_EQ(outcome_total, simulated);

  // CSV: a header and one row per trial, 22 fields each; the physics columns come last and say
  // not_judged (MuJoCo did not run).
  const std::string csv = (dir / "benchmark.csv").string();
  r.write_csv(csv);
  std::ifstream f(csv);
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  EXPECT_EQ(line.rfind("object,scene,pose,type,planner,predicted,", 0), 0u) << line;
  EXPECT_NE(line.find(",raised_starts,outside_bounds,physics_outcome,physics_held,physics_reason"), std::string::npos)
      << line;
  int rows = 0;
  while (std::getline(f, line)) {
    ++rows;
    const std::vector<std::string> v = csv_fields(line);
    ASSERT_EQ(v.size(), 22u) << line;
    EXPECT_EQ(v[18], "0") << "outside_bounds: " << line;
    EXPECT_EQ(v[19], "not_judged") << line;
    EXPECT_EQ(v[20], "") << line;
    EXPECT_TRUE(v[3] == "side" || v[3] == "overhead") << line;
  }
  EXPECT_EQ(rows, static_cast<int>(r.trials.size()));

  // Starts CSV: one row per start of every planned trial; its raised column sums to the trials'
  // raised_starts, each successful plan has exactly one chosen start, and that start's p is the plan's.
  const std::string starts_csv = (dir / "starts.csv").string();
  r.write_starts_csv(starts_csv);
  std::ifstream sf(starts_csv);
  ASSERT_TRUE(std::getline(sf, line));
  EXPECT_EQ(line.rfind("object,scene,pose,type,planner,start,initial_predicted,predicted,raised,", 0), 0u) << line;
  EXPECT_NE(line.find(",theta0_0,"), std::string::npos) << line;
  EXPECT_NE(line.find(",theta_13"), std::string::npos) << line;
  int start_rows = 0, raised_rows = 0, chosen_rows = 0;
  while (std::getline(sf, line)) {
    std::vector<std::string> v;
    std::stringstream ls(line);
    for (std::string field; std::getline(ls, field, ',');) v.push_back(field);
    ASSERT_EQ(v.size(), 18u + 28u) << line;
    ++start_rows;
    raised_rows += std::stoi(v[8]);
    chosen_rows += std::stoi(v[17]);
    EXPECT_GT(std::stoi(v[14]), 0) << "evaluations: " << line;
    EXPECT_EQ(v[8] == "1", std::stod(v[7]) > std::stod(v[6])) << line;
  }
  int expected_starts = 0, expected_raised = 0, planned = 0;
  for (const BenchmarkTrial& t : r.trials) {
    expected_starts += static_cast<int>(t.starts.size());
    expected_raised += t.raised_starts;
    if (t.planner != BenchmarkPlanner::kHeuristic) {
      EXPECT_EQ(static_cast<int>(t.starts.size()), t.starts_run);
      if (t.status != PlanStatus::kFailed) ++planned;
      if (t.chosen_start >= 0) {
        EXPECT_DOUBLE_EQ(t.starts[static_cast<size_t>(t.chosen_start)].probability, t.predicted);
      }
    } else {
      EXPECT_TRUE(t.starts.empty());
    }
  }
  EXPECT_GT(expected_starts, 0);
  EXPECT_EQ(start_rows, expected_starts);
  EXPECT_EQ(raised_rows, expected_raised);
  EXPECT_EQ(chosen_rows, planned);

  // The montage: one tile per simulated MDN side plan (rows of 5 tiles of 256x212 pixels, each in
  // a 4-pixel frame with a 22-pixel label, 6 pixels apart, under a 56-pixel head, at least 520
  // pixels wide for the legend), each framed
  // green when held and red when not.
  std::vector<const BenchmarkTrial*> shown;
  for (const BenchmarkTrial& t : r.trials)
    if (t.planner == BenchmarkPlanner::kMdn && t.type == GraspType::kSide && t.simulated) shown.push_back(&t);
  ASSERT_FALSE(shown.empty());
  const cv::Mat montage = cv::imread(o.montage_path, cv::IMREAD_COLOR);
  ASSERT_FALSE(montage.empty()) << o.montage_path;
  const int n = static_cast<int>(shown.size()), cols = std::min(n, 5), tile_rows = (n + 4) / 5;
  EXPECT_EQ(montage.cols, std::max(cols * (256 + 8 + 6) + 6, 520));  // never narrower than its legend
  EXPECT_EQ(montage.rows, 56 + tile_rows * (212 + 8 + 22 + 6) + 6);
  for (int i = 0; i < n; ++i) {
    const cv::Vec3b frame = montage.at<cv::Vec3b>(56 + i / 5 * 248 + 1, 6 + i % 5 * 270 + 1);  // BGR
    const bool green = frame[1] > 150 && frame[2]<100, red = frame[2]> 180 && frame[1] < 100;
    EXPECT_TRUE(shown[static_cast<size_t>(i)]->held() ? green : red) << "tile " << i;
  }
  o.montage_planner = BenchmarkPlanner::kMdn;
  o.planners = {BenchmarkPlanner::kHeuristic};
  expect_error([&] { o.validate(); }, "montage planner 'mdn' is not among the planners run");

  // JSON and text carry both tables, every planner and the "all" row.
  const std::string json = r.to_json();
  for (const char* key :
       {"\"table\": {\"side\": {", "\"overhead\": {", "\"all\": {", "\"heuristic\": {", "\"uniform\": {", "\"gmm\": {",
        "\"mdn\": {", "\"median\": ", "\"p95\": ", "\"mean_predicted\": ", "\"collision\": "})
    EXPECT_NE(json.find(key), std::string::npos) << key << " missing in " << json;
  const std::string text = r.table_text();
  for (const char* key : {"side grasps", "overhead grasps", "all", "median ms", "p95 ms", "heuristic", "mdn"})
    EXPECT_NE(text.find(key), std::string::npos) << key << " missing in\n" << text;
  // The quasi-static judge alone: no MuJoCo anywhere, the JSON names the judge.
  EXPECT_EQ(r.judge, JudgeChoice::kQuasiStatic);
  EXPECT_EQ(text.find("MuJoCo"), std::string::npos) << text;
  EXPECT_EQ(text.find("kappa"), std::string::npos) << text;
  EXPECT_EQ(text.find("quasi-static judge"), std::string::npos) << text;
  EXPECT_NE(json.find("\"judge\": \"quasi_static\""), std::string::npos) << json;
  EXPECT_EQ(json.find("\"mujoco\""), std::string::npos) << json;
  EXPECT_EQ(json.find("\"agreement\""), std::string::npos) << json;
  for (const BenchmarkTrial& t : r.trials) EXPECT_FALSE(t.physics_judged);
  // No optimised start may leave its bounds; every start is counted.
  int outside = 0;
  for (const BenchmarkTrial& t : r.trials) outside += t.outside_bounds;
  EXPECT_EQ(outside, 0);
  EXPECT_NE(text.find("optimised starts outside their bounds: 0 of " + std::to_string(expected_starts)),
            std::string::npos)
      << text;
  // Every planner cell of the JSON says 0.
  int cells = 0;
  for (size_t at = json.find("\"outside_bounds\": "); at != std::string::npos;
       at = json.find("\"outside_bounds\": ", at + 1)) {
    ++cells;
    EXPECT_EQ(json.compare(at, 19, "\"outside_bounds\": 0"), 0) << json.substr(at, 24);
  }
  EXPECT_GT(cells, 0);
  std::printf("%s", text.c_str());
  fs::remove_all(dir);
}

TEST(Benchmark, ResultDoesNotDependOnTheParallelLevel) {
  const fs::path dir = scratch("determinism");
  BenchmarkOptions o = toy_options(dir);
  o.planners = {BenchmarkPlanner::kHeuristic, BenchmarkPlanner::kMdn};
  o.types = {GraspType::kSide};
  o.threads = 2;
  o.parallel = BenchmarkParallel::kTrials;
  const BenchmarkResult a = run_benchmark(o);
  o.parallel = BenchmarkParallel::kStarts;  // trials in order, each plan's starts on 2 threads
  const BenchmarkResult b = run_benchmark(o);
  ASSERT_EQ(a.trials.size(), b.trials.size());
  ASSERT_FALSE(a.trials.empty());
  for (size_t i = 0; i < a.trials.size(); ++i) {
    const BenchmarkTrial &x = a.trials[i], &y = b.trials[i];
    EXPECT_EQ(x.scene, y.scene);
    EXPECT_EQ(x.planner, y.planner);
    EXPECT_DOUBLE_EQ(x.predicted, y.predicted) << i;
    EXPECT_EQ(x.outcome, y.outcome) << i;
    EXPECT_EQ(x.status, y.status) << i;
    EXPECT_EQ(x.iterations, y.iterations) << i;
  }
  fs::remove_all(dir);
}

TEST(Benchmark, BadInputGivesOneClearError) {
  const fs::path dir = scratch("errors");
  BenchmarkOptions o = toy_options(dir);
  expect_error([] { benchmark_planner_from_string("random"); }, "unknown planner 'random'");
  expect_error([] { benchmark_parallel_from_string("objects"); }, "unknown parallel level 'objects'");
  BenchmarkOptions none = o;
  none.mesh_paths.clear();
  expect_error([&] { run_benchmark(none); }, "benchmark: no meshes");
  BenchmarkOptions twice = o;
  twice.planners = {BenchmarkPlanner::kMdn, BenchmarkPlanner::kMdn};
  expect_error([&] { run_benchmark(twice); }, "planner 'mdn' is listed twice");
  // gmm.h5 missing from the models folder, a gmm planner asked for.
  BenchmarkOptions no_gmm = o;
  no_gmm.models_dir = write_models(dir / "models_without_gmm", false);
  expect_error([&] { run_benchmark(no_gmm); }, "gmm.h5 is missing");
  // ... but without the gmm planner the folder is enough.
  no_gmm.planners = {BenchmarkPlanner::kHeuristic, BenchmarkPlanner::kMdn};
  no_gmm.types = {GraspType::kOverhead};
  EXPECT_EQ(run_benchmark(no_gmm).trials.size(), 2u * 2u);
  BenchmarkOptions bad_mesh = o;
  bad_mesh.mesh_paths.push_back((dir / "missing.obj").string());
  expect_error([&] { run_benchmark(bad_mesh); }, "missing.obj");
  fs::remove_all(dir);
}

// The all row's 95% Wilson intervals and the paired bootstrap of success ratios, on a result built
// by hand: 40 scenes, the heuristic holds in scenes 0..9, the MDN in scenes 0..19 (twice as often,
// always in the scenes where the heuristic held too).
TEST(Benchmark, WilsonIntervalsAndPairedBootstrapRatios) {
  BenchmarkCell c;
  c.trials = 10;
  c.held = 5;
  double lo = 0, hi = 0;
  c.rate_interval(&lo, &hi);
  EXPECT_NEAR(lo, 0.2366, 1e-4);  // Wilson 95% for 5 of 10
  EXPECT_NEAR(hi, 0.7634, 1e-4);
  c.held = 0;
  c.rate_interval(&lo, &hi);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.2775, 1e-4);
  c.held = 10;
  c.rate_interval(&lo, &hi);
  EXPECT_NEAR(lo, 0.7225, 1e-4);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  BenchmarkCell empty;
  empty.rate_interval(&lo, &hi);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 0.0);

  BenchmarkResult r;
  r.objects = {"a"};
  r.planners = {BenchmarkPlanner::kHeuristic, BenchmarkPlanner::kMdn};
  r.types = {GraspType::kSide};
  const int n = 40;
  r.scenes.resize(n);
  for (int g = 0; g < n; ++g) {
    r.scenes[static_cast<size_t>(g)].index = g;
    r.scenes[static_cast<size_t>(g)].perceived = true;
    for (BenchmarkPlanner p : r.planners) {
      BenchmarkTrial t;
      t.scene = g;
      t.planner = p;
      t.simulated = true;
      t.outcome = (p == BenchmarkPlanner::kHeuristic ? g < 10 : g < 20) ? GraspOutcome::kHeld : GraspOutcome::kSlipped;
      r.trials.push_back(t);
    }
  }
  const BenchmarkRatio q = r.success_ratio(BenchmarkPlanner::kMdn, BenchmarkPlanner::kHeuristic, GraspType::kSide);
  ASSERT_TRUE(q.defined);
  EXPECT_EQ(q.scenes, n);
  EXPECT_DOUBLE_EQ(q.ratio, 2.0);
  // Paired: a drawn scene where the heuristic held, the MDN held too, so every resample's ratio is
  // at least 1; the interval holds the point estimate and is the same for the same seed.
  EXPECT_GE(q.lo, 1.0);
  EXPECT_LE(q.lo, 2.0);
  EXPECT_GE(q.hi, 2.0);
  EXPECT_GT(q.hi, q.lo);
  EXPECT_GT(q.resamples, 1900);
  const BenchmarkRatio again = r.success_ratio(BenchmarkPlanner::kMdn, BenchmarkPlanner::kHeuristic, GraspType::kSide);
  EXPECT_EQ(again.lo, q.lo);
  EXPECT_EQ(again.hi, q.hi);
  // The other way round, and a baseline that never held.
  EXPECT_DOUBLE_EQ(r.success_ratio(BenchmarkPlanner::kHeuristic, BenchmarkPlanner::kMdn, GraspType::kSide).ratio, 0.5);
  for (auto& t : r.trials)
    if (t.planner == BenchmarkPlanner::kHeuristic) t.outcome = GraspOutcome::kSlipped;
  EXPECT_FALSE(r.success_ratio(BenchmarkPlanner::kMdn, BenchmarkPlanner::kHeuristic, GraspType::kSide).defined);
  // Text and JSON carry both.
  const std::string text = r.table_text();
  EXPECT_NE(text.find("95% (Wilson)"), std::string::npos) << text;
  EXPECT_NE(text.find("the heuristic never held"), std::string::npos) << text;
  EXPECT_NE(r.to_json().find("\"ratio_to_heuristic\": {\"side\": {\"mdn\": null}}"), std::string::npos) << r.to_json();
}

// judge = both: every simulated plan has the MuJoCo verdict too (and only those), the cells count
// each judge's held, the agreement covers every simulated plan, and the text, JSON, CSV and
// montage carry both.
TEST(Benchmark, BothJudgesGradeEverySimulatedPlan) {
  const fs::path dir = scratch("both");
  BenchmarkOptions o = toy_options(dir);
  o.planners = {BenchmarkPlanner::kHeuristic, BenchmarkPlanner::kMdn};
  o.types = {GraspType::kSide};
  o.threads = 2;
  o.judge = JudgeChoice::kBoth;
  o.montage_path = (dir / "montage.png").string();
  const BenchmarkResult r = run_benchmark(o);
  EXPECT_EQ(r.judge, JudgeChoice::kBoth);
  ASSERT_EQ(r.trials.size(), 2u * (2u - static_cast<size_t>(r.skipped_scenes())));  // planners x scenes
  int simulated = 0, qs_held = 0, mj_held = 0;
  for (const BenchmarkTrial& t : r.trials) {
    EXPECT_EQ(t.physics_judged, t.simulated) << t.reason;
    // A failure says why; a hold needs no reason.
    if (t.physics_judged) EXPECT_EQ(t.physics_reason.empty(), t.physics_outcome == PhysicsOutcome::kHeld);
    simulated += t.simulated ? 1 : 0;
    qs_held += t.held_by(JudgeChoice::kQuasiStatic) ? 1 : 0;
    mj_held += t.held_by(JudgeChoice::kMujoco) ? 1 : 0;
    EXPECT_EQ(t.held_by(JudgeChoice::kQuasiStatic), t.held());
  }
  ASSERT_GT(simulated, 0);
  expect_error([&] { r.trials.front().held_by(JudgeChoice::kBoth); }, "held_by needs one judge");

  const int all = static_cast<int>(r.objects.size());
  int qs_cells = 0, mj_cells = 0, judged = 0;
  for (BenchmarkPlanner p : r.planners) {
    const BenchmarkCell q = r.cell(all, p, GraspType::kSide),
                        m = r.cell(all, p, GraspType::kSide, JudgeChoice::kMujoco);
    EXPECT_EQ(q.trials, m.trials);
    EXPECT_EQ(q.outcomes[0], q.held);
    EXPECT_EQ(m.physics_outcomes[0], m.held);
    int sum = 0;
    for (int k = 0; k < 5; ++k) sum += m.physics_outcomes[k];
    EXPECT_EQ(sum, m.physics_judged);
    qs_cells += q.held;
    mj_cells += m.held;
    judged += m.physics_judged;
    EXPECT_EQ(r.planner_cell(p, JudgeChoice::kMujoco).held, m.held);  // one type only
  }
  EXPECT_EQ(qs_cells, qs_held);
  EXPECT_EQ(mj_cells, mj_held);
  EXPECT_EQ(judged, simulated);
  const JudgeAgreement a = r.agreement(), side = r.agreement(GraspType::kSide);
  EXPECT_EQ(a.pairs(), simulated);
  EXPECT_EQ(side.pairs(), simulated);
  EXPECT_EQ(a.both_held + a.quasi_static_only, qs_held);
  EXPECT_EQ(a.both_held + a.mujoco_only, mj_held);
  EXPECT_EQ(r.agreement(GraspType::kOverhead).pairs(), 0);

  // Text: both judges' tables, the agreement lines and the MuJoCo outcome table.
  const std::string text = r.table_text();
  for (const char* key : {"side grasps, quasi-static judge: simulated success rate", "side grasps, MuJoCo judge: ",
                          "side grasps: the judges agree on ", "all grasps: the judges agree on ", "Cohen's kappa",
                          "MuJoCo outcome of the simulated plans", "dropped", "pushed"})
    EXPECT_NE(text.find(key), std::string::npos) << key << " missing in\n" << text;
  EXPECT_LT(text.find("quasi-static judge"), text.find("MuJoCo judge")) << text;
  // The new lines fit 120 columns.
  std::stringstream lines(text);
  for (std::string l; std::getline(lines, l);)
    if (l.find("judges agree") != std::string::npos || l.find("MuJoCo") != std::string::npos)
      EXPECT_LE(l.size(), 120u) << l;
  std::printf("%s", text.c_str());

  // JSON: today's keys, the judge, the MuJoCo tables and the agreement.
  const std::string json = r.to_json();
  for (const char* key : {"\"judge\": \"both\"", "\"table\": {\"side\": {", "\"mujoco\": {\"table\": {\"side\": {",
                          "\"dropped\": ", "\"agreement\": {\"side\": {\"pairs\": ", "\"all\": {\"pairs\": ",
                          "\"kappa\": ", "\"ratio_to_heuristic\": {\"side\": {\"mdn\": "})
    EXPECT_NE(json.find(key), std::string::npos) << key << " missing in " << json;
  EXPECT_NE(json.find("\"ratio_to_heuristic\"", json.find("\"mujoco\"")), std::string::npos) << json;

  // CSV: the physics columns, filled for every simulated plan.
  const std::string csv = (dir / "benchmark.csv").string();
  r.write_csv(csv);
  std::ifstream f(csv);
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  const std::vector<std::string> header = csv_fields(line);
  ASSERT_EQ(header.size(), 22u) << line;
  EXPECT_EQ(header[18], "outside_bounds");
  EXPECT_EQ(header[19], "physics_outcome");
  EXPECT_EQ(header[20], "physics_held");
  EXPECT_EQ(header[21], "physics_reason");
  int rows = 0, csv_held = 0;
  while (std::getline(f, line)) {
    const std::vector<std::string> v = csv_fields(line);
    ASSERT_EQ(v.size(), 22u) << line;
    const BenchmarkTrial& t = r.trials[static_cast<size_t>(rows++)];
    EXPECT_EQ(v[19], t.simulated ? physics_outcome_name(t.physics_outcome) : "not_judged") << line;
    EXPECT_EQ(v[20], t.simulated ? (v[19] == "held" ? "1" : "0") : "") << line;
    EXPECT_EQ(v[21], t.simulated ? t.physics_reason : std::string()) << line;
    csv_held += v[20] == "1" ? 1 : 0;
  }
  EXPECT_EQ(rows, static_cast<int>(r.trials.size()));
  EXPECT_EQ(csv_held, mj_held);

  // The montage: MDN side plans, each framed by its MuJoCo verdict.
  std::vector<const BenchmarkTrial*> shown;
  for (const BenchmarkTrial& t : r.trials)
    if (t.planner == BenchmarkPlanner::kMdn && t.simulated) shown.push_back(&t);
  const cv::Mat montage = cv::imread(o.montage_path, cv::IMREAD_COLOR);
  ASSERT_FALSE(montage.empty()) << o.montage_path;
  for (size_t i = 0; i < shown.size(); ++i) {
    const cv::Vec3b frame = montage.at<cv::Vec3b>(56 + 1, 6 + static_cast<int>(i) * 270 + 1);  // BGR, one row
    const bool green = frame[1] > 150 && frame[2]<100, red = frame[2]> 180 && frame[1] < 100;
    EXPECT_TRUE(shown[i]->held_by(JudgeChoice::kMujoco) ? green : red) << "tile " << i;
  }

  // Invalid physics options are refused before anything runs.
  BenchmarkOptions bad = o;
  bad.physics.timestep = 0.1;
  expect_error([&] { bad.validate(); }, "benchmark: physics options: timestep");
  bad.judge = JudgeChoice::kQuasiStatic;  // ... but only when MuJoCo runs
  EXPECT_NO_THROW(bad.validate());
  fs::remove_all(dir);
}

// Cohen's κ by hand: 50 pairs, both held 20, quasi-static only 5, MuJoCo only 10, neither 15:
// p_o = 35/50 = 0.7; the held rates are 25/50 and 30/50, so p_e = 0.5·0.6 + 0.5·0.4 = 0.5 and
// κ = (0.7 − 0.5) / (1 − 0.5) = 0.4.
TEST(Benchmark, JudgeAgreementAndCohensKappa) {
  std::vector<std::pair<bool, bool>> pairs;
  for (int i = 0; i < 20; ++i) pairs.emplace_back(true, true);
  for (int i = 0; i < 5; ++i) pairs.emplace_back(true, false);
  for (int i = 0; i < 10; ++i) pairs.emplace_back(false, true);
  for (int i = 0; i < 15; ++i) pairs.emplace_back(false, false);
  JudgeAgreement a = judge_agreement(pairs);
  EXPECT_EQ(a.pairs(), 50);
  EXPECT_EQ(a.both_held, 20);
  EXPECT_EQ(a.quasi_static_only, 5);
  EXPECT_EQ(a.mujoco_only, 10);
  EXPECT_EQ(a.neither, 15);
  EXPECT_DOUBLE_EQ(a.agreement(), 0.7);
  ASSERT_TRUE(a.kappa_defined());
  EXPECT_NEAR(a.kappa(), 0.4, 1e-12);
  // Opposite verdicts on a balanced set: κ = −1; the same verdicts: κ = 1.
  a = judge_agreement({{true, false}, {false, true}, {true, false}, {false, true}});
  EXPECT_DOUBLE_EQ(a.agreement(), 0.0);
  EXPECT_NEAR(a.kappa(), -1.0, 1e-12);
  a = judge_agreement({{true, true}, {false, false}, {false, false}});
  EXPECT_NEAR(a.kappa(), 1.0, 1e-12);
  // Both judges always "held": they agree, but κ is 0/0; no pairs: nothing.
  a = judge_agreement({{true, true}, {true, true}});
  EXPECT_DOUBLE_EQ(a.agreement(), 1.0);
  EXPECT_FALSE(a.kappa_defined());
  a = judge_agreement({});
  EXPECT_EQ(a.pairs(), 0);
  EXPECT_FALSE(a.kappa_defined());

  // The same on a result built by hand: 10 scenes, heuristic and MDN side trials; quasi-static
  // holds the MDN in scenes 0..5, MuJoCo in scenes 0..2 and 8; the heuristic held by both in 0..1.
  BenchmarkResult r;
  r.objects = {"a"};
  r.planners = {BenchmarkPlanner::kHeuristic, BenchmarkPlanner::kMdn};
  r.types = {GraspType::kSide};
  r.judge = JudgeChoice::kBoth;
  for (int g = 0; g < 10; ++g) {
    BenchmarkScene s;
    s.index = g;
    s.perceived = true;
    r.scenes.push_back(s);
    for (BenchmarkPlanner p : r.planners) {
      BenchmarkTrial t;
      t.scene = g;
      t.planner = p;
      t.simulated = t.physics_judged = true;
      const bool mdn = p == BenchmarkPlanner::kMdn;
      t.outcome = (mdn ? g < 6 : g < 2) ? GraspOutcome::kHeld : GraspOutcome::kSlipped;
      t.physics_outcome = (mdn ? g < 3 || g == 8 : g < 2) ? PhysicsOutcome::kHeld : PhysicsOutcome::kDropped;
      r.trials.push_back(t);
    }
  }
  EXPECT_EQ(r.cell(1, BenchmarkPlanner::kMdn, GraspType::kSide).held, 6);
  EXPECT_EQ(r.cell(1, BenchmarkPlanner::kMdn, GraspType::kSide, JudgeChoice::kMujoco).held, 4);
  EXPECT_EQ(r.cell(1, BenchmarkPlanner::kMdn, GraspType::kSide, JudgeChoice::kMujoco).physics_outcomes[1], 6);
  EXPECT_DOUBLE_EQ(r.success_ratio(BenchmarkPlanner::kMdn, BenchmarkPlanner::kHeuristic, GraspType::kSide).ratio, 3.0);
  EXPECT_DOUBLE_EQ(
      r.success_ratio(BenchmarkPlanner::kMdn, BenchmarkPlanner::kHeuristic, GraspType::kSide, JudgeChoice::kMujoco)
          .ratio,
      2.0);
  // MDN: both 3 (0..2), quasi-static only 3 (3..5), MuJoCo only 1 (8), neither 3; heuristic: both 2,
  // neither 8. Over 20: both 5, qs only 3, mujoco only 1, neither 11: p_o = 0.8, held rates 8/20
  // and 6/20, p_e = 0.4·0.3 + 0.6·0.7 = 0.54, κ = 0.26 / 0.46.
  a = r.agreement();
  EXPECT_EQ(a.both_held, 5);
  EXPECT_EQ(a.quasi_static_only, 3);
  EXPECT_EQ(a.mujoco_only, 1);
  EXPECT_EQ(a.neither, 11);
  EXPECT_DOUBLE_EQ(a.agreement(), 0.8);
  EXPECT_NEAR(a.kappa(), 0.26 / 0.46, 1e-12);
  const std::string text = r.table_text();
  EXPECT_NE(text.find("all grasps: the judges agree on 16/20 plans (0.80), Cohen's kappa 0.57; both held 5, qs only 3, "
                      "mujoco only 1, neither 11"),
            std::string::npos)
      << text;
  EXPECT_NE(r.to_json().find("\"all\": {\"pairs\": 20, \"both_held\": 5, \"quasi_static_only\": 3, \"mujoco_only\": 1, "
                             "\"neither\": 11, \"agreement\": 0.8, \"kappa\": 0.56521739"),
            std::string::npos)
      << r.to_json();
  // judge = mujoco: only MuJoCo's tables (the quasi-static simulator ran, so the agreement too).
  r.judge = JudgeChoice::kMujoco;
  const std::string mujoco_text = r.table_text();
  EXPECT_EQ(mujoco_text.find("quasi-static judge"), std::string::npos) << mujoco_text;
  EXPECT_EQ(mujoco_text.find("simulated success rate"), std::string::npos) << mujoco_text;
  EXPECT_NE(mujoco_text.find("side grasps, MuJoCo judge: "), std::string::npos) << mujoco_text;
  EXPECT_NE(mujoco_text.find("all grasps: the judges agree on 16/20"), std::string::npos) << mujoco_text;
}
