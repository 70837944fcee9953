// The grasp-data job and grasps.h5: labelled rows with their attributes, determinism whatever the
// threads and batches, resumption after an interruption (and after a half-written row or view)
// equal to an uninterrupted run dataset by dataset, refused resumes with clear messages, and the
// closing summary by type and outcome over the whole file.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/expect_error.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "core/random.h"
#include "core/sha256.h"
#include "data/datagen/datagen_grasps.h"
#include "data/datagen/grasp_set_summary.h"
#include "data/geometry/primitives.h"
#include "data/io/grasp_dataset.h"
#include "tests/core/hdf5_test_files.h"

namespace voxgrasp {
namespace {

namespace fs = std::filesystem;

using test::expect_error;

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Two files with the same datasets, bit for bit, and the same job attributes.
void expect_same_file(const std::string& a, const std::string& b) {
  {
    h5::File fa = h5::File::open(a), fb = h5::File::open(b);
    EXPECT_EQ(fa.dataset_names(), fb.dataset_names());
  }
  const GraspSet x = read_grasp_set(a), y = read_grasp_set(b);
  ASSERT_EQ(x.rows, y.rows);
  EXPECT_EQ(x.grid, y.grid);
  EXPECT_TRUE(same_bits(x.voxels, y.voxels)) << "voxels differ";
  EXPECT_TRUE(same_bits(x.size, y.size)) << "size differs";
  EXPECT_TRUE(same_bits(x.config, y.config)) << "config differs";
  EXPECT_TRUE(same_bits(x.label, y.label)) << "label differs";
  EXPECT_TRUE(same_bits(x.type, y.type)) << "type differs";
  EXPECT_TRUE(same_bits(x.quality, y.quality)) << "quality differs";
  EXPECT_TRUE(same_bits(x.object, y.object)) << "object differs";
  EXPECT_TRUE(same_bits(x.outcome, y.outcome)) << "outcome differs";
  EXPECT_TRUE(same_bits(x.scene, y.scene)) << "scene differs";
  const GraspSetMeta ma = read_grasp_set_meta(a), mb = read_grasp_set_meta(b);
  EXPECT_EQ(ma.object_names, mb.object_names);
  EXPECT_EQ(ma.seed, mb.seed);
  EXPECT_EQ(ma.views_per_object, mb.views_per_object);
  EXPECT_EQ(ma.grasps_per_view, mb.grasps_per_view);
  EXPECT_EQ(ma.simulator_yaml, mb.simulator_yaml);
}

void expect_same_counts(const GraspSetSummary& a, const GraspSetSummary& b) {
  for (int t = 0; t < GraspSetSummary::kTypes; ++t)
    for (int o = 0; o < GraspSetSummary::kOutcomes; ++o) EXPECT_EQ(a.count[t][o], b.count[t][o]) << t << " " << o;
  EXPECT_EQ(a.scenes, b.scenes);
}

class DatagenGrasps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::path(::testing::TempDir()) / ("vg_datagen_grasps_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    PrimitiveOptions prim;
    prim.max_extent = 0.12;
    meshes_ = write_primitive_set((dir_ / "meshes").string(), 2, 3, prim);
    reference_ = run_grasp_job(options("reference.h5"));  // uninterrupted, two threads
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static GraspJobOptions options(const std::string& name) {
    GraspJobOptions o;
    o.out_path = path(name);
    o.mesh_paths = meshes_;
    o.hand_yaml = std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml";
    auto hand = HandModel::load(o.hand_yaml);
    o.planner = load_heuristic_planner_options(o.hand_yaml, *hand);
    o.views_per_object = 3;
    o.grasps_per_view = 4;
    o.seed = 4;
    o.threads = 2;
    o.batch_size = 4;
    o.config_yaml = "seed: 4\n";
    o.progress = nullptr;
    return o;
  }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }

  static inline fs::path dir_;
  static inline std::vector<std::string> meshes_;
  static inline GraspJobSummary reference_;
};

TEST_F(DatagenGrasps, WritesLabelledRowsWithTheirAttributes) {
  const GraspJobSummary& s = reference_;
  EXPECT_TRUE(s.complete) << s.str();
  EXPECT_EQ(s.total_items, 6);
  EXPECT_EQ(s.start_item, 0);
  EXPECT_EQ(s.attempted, 6);
  EXPECT_EQ(s.written + s.skipped, 6);
  EXPECT_GE(s.written, 4) << s.str() << "\nfirst skip: " << s.first_skip_reason;
  EXPECT_EQ(s.written_rows, s.written * 4);
  EXPECT_EQ(s.rows(), s.written_rows);
  EXPECT_EQ(s.file.scenes, s.written);
  EXPECT_EQ(s.file_skipped(), s.skipped);
  EXPECT_EQ(s.threads_used, 2);

  const GraspSet a = read_grasp_set(path("reference.h5"));
  ASSERT_EQ(a.rows, s.rows());
  ASSERT_EQ(static_cast<std::int64_t>(a.config.size()), a.rows * kGraspConfigDim);
  ASSERT_EQ(static_cast<std::int64_t>(a.outcome.size()), a.rows);
  std::int64_t last_scene = -1;
  for (std::int64_t r = 0; r < a.rows; ++r) {
    SCOPED_TRACE("row " + std::to_string(r));
    EXPECT_TRUE(a.type[r] == 0 || a.type[r] == 1);
    EXPECT_EQ(a.object[r], a.scene[r] / 3);
    EXPECT_GE(a.scene[r], last_scene);
    last_scene = a.scene[r];
    EXPECT_EQ(a.label[r] == 1, a.outcome[r] == static_cast<std::uint8_t>(GraspOutcome::kHeld));
    if (a.label[r] == 0) {
      EXPECT_EQ(a.quality[r], 0.0f);
    }
    for (int c = 0; c < 3; ++c) EXPECT_GT(a.size[r * 3 + c], 0.0f);
  }

  const GraspSetMeta m = read_grasp_set_meta(path("reference.h5"));
  EXPECT_EQ(m.object_names, meshes_);
  EXPECT_EQ(m.seed, 4u);
  EXPECT_EQ(m.views_per_object, 3);
  EXPECT_EQ(m.grasps_per_view, 4);
  EXPECT_EQ(m.hand, HandModel::load(options("x").hand_yaml)->name());
  EXPECT_EQ(m.hand_yaml, options("x").hand_yaml);
  EXPECT_NE(m.simulator_yaml.find("friction: 0.5\n"), std::string::npos) << m.simulator_yaml;
  EXPECT_NE(m.simulator_yaml.find("lift_solver: active_set\n"), std::string::npos) << m.simulator_yaml;
  EXPECT_EQ(m.simulator_yaml.find("squeeze_slip"), std::string::npos) << "off: not written";
  EXPECT_EQ(m.config_yaml, "seed: 4\n");
  EXPECT_FALSE(m.version.empty());
  EXPECT_TRUE(m.with_outcome);
  // Each object's identity: the SHA-256 of its mesh file and the scale, in the file and beside it.
  ASSERT_EQ(m.object_sha256.size(), meshes_.size());
  ASSERT_EQ(m.object_scale.size(), meshes_.size());
  for (size_t i = 0; i < meshes_.size(); ++i) {
    EXPECT_EQ(m.object_sha256[i], sha256_file_hex(meshes_[i]));
    EXPECT_EQ(m.object_scale[i], 1.0);
  }
  EXPECT_NE(m.object_sha256[0], m.object_sha256[1]);
  std::ifstream csv(path("reference.h5") + ".objects.csv");
  std::string header, row0;
  std::getline(csv, header);
  std::getline(csv, row0);
  EXPECT_EQ(header, "index,sha256,scale,source,path");
  EXPECT_EQ(row0, "0," + m.object_sha256[0] + ",1,meshes," + meshes_[0]);  // the folder's name
  EXPECT_EQ(m.object_source, std::vector<std::string>(meshes_.size(), "meshes"));
  h5::File f = h5::File::open(path("reference.h5"));
  EXPECT_EQ(f.attribute_string("format"), "voxgrasp.grasps/1");
}

TEST_F(DatagenGrasps, SummaryCountsAddUpToRowsAndMatchTheLabels) {
  const GraspSet a = read_grasp_set(path("reference.h5"));
  std::int64_t count[2][GraspSetSummary::kOutcomes] = {};
  std::int64_t held = 0;
  for (std::int64_t r = 0; r < a.rows; ++r) {
    ++count[a.type[r]][a.outcome[r]];
    held += a.label[r];
  }
  const GraspSetSummary& s = reference_.file;
  for (int t = 0; t < 2; ++t)
    for (int o = 0; o < GraspSetSummary::kOutcomes; ++o)
      EXPECT_EQ(s.count[t][o], count[t][o]) << "type " << t << " outcome " << o;
  EXPECT_EQ(s.rows(), a.rows);
  EXPECT_EQ(s.rows(0) + s.rows(1), a.rows);
  EXPECT_EQ(s.held(), held);
  EXPECT_EQ(s.held(0) + s.held(1), held);
  std::int64_t sum = 0;
  for (GraspOutcome o : {GraspOutcome::kHeld, GraspOutcome::kCollision, GraspOutcome::kNoContact,
                         GraspOutcome::kSlipped, GraspOutcome::kPushed})
    sum += s.outcome(o);
  EXPECT_EQ(sum, a.rows);
  EXPECT_GT(s.rows(0), 0) << "no side grasps in the sample";
  EXPECT_GT(s.rows(1), 0) << "no overhead grasps in the sample";

  // The printed summary: the closing line and one table line per type.
  const std::string text = reference_.str();
  EXPECT_NE(text.find("datagen grasps: " + std::to_string(a.rows) + " grasps from " + std::to_string(s.scenes) +
                      " views (" + std::to_string(reference_.skipped) + " skipped)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("grasps     held  collision  no_contact  slipped"), std::string::npos) << text;
  EXPECT_NE(text.find("\n  side "), std::string::npos) << text;
  EXPECT_NE(text.find("\n  overhead "), std::string::npos) << text;
  EXPECT_NE(text.find("\n  all "), std::string::npos) << text;
}

TEST_F(DatagenGrasps, DeterministicWhateverTheThreadsAndBatches) {
  GraspJobOptions o = options("one_thread.h5");
  o.threads = 1;
  o.batch_size = 5;
  run_grasp_job(o);
  expect_same_file(path("reference.h5"), path("one_thread.h5"));
}

// A proposer for the tests: θ from a heuristic sampler of its own (seeded by the view's seed) with
// the first entry shifted by 1 cm, so its rows are told apart from the job's heuristic ones; at
// most `limit` grasps, alternating side and overhead. Counts its calls.
class FakeProposer : public GraspProposer {
 public:
  FakeProposer(const GraspJobOptions& o, int limit)
      : hand_(HandModel::load(o.hand_yaml)), planner_(hand_, o.planner), limit_(limit) {}
  std::vector<PlannedGrasp> propose(const View& view, int count, std::uint64_t seed) const override {
    ++calls;
    EXPECT_TRUE(static_cast<bool>(view));
    Rng rng(seed);
    std::vector<PlannedGrasp> out;
    for (int k = 0; k < std::min(count, limit_); ++k) {
      PlannedGrasp g = planner_.sample(view.perception.size, rng, k % 2);
      g.theta[0] += 0.01;
      out.push_back(g);
    }
    return out;
  }
  mutable std::atomic<int> calls{0};

 private:
  std::shared_ptr<const HandModel> hand_;
  HeuristicPlanner planner_;
  int limit_;
};

// Proposals replace the first per_view grasps of the marked objects' views (the rest heuristic),
// leave the other objects' rows exactly as without a proposer, are counted in the summary, and do
// not make the output depend on the threads.
TEST_F(DatagenGrasps, ProposalsReplaceTheFirstGraspsOfTheMarkedObjectsViews) {
  GraspJobOptions o = options("proposals.h5");
  auto proposer = std::make_shared<FakeProposer>(o, 3);
  o.proposer = proposer;
  o.proposals_per_view = 3;
  o.proposals_yaml = "fake: 3\n";
  o.proposal_objects = {0, 1};  // object 1 only
  const GraspJobSummary s = run_grasp_job(o);
  EXPECT_EQ(proposer->calls.load(), 3);  // object 1's three views
  EXPECT_EQ(s.proposed_rows, 9);
  EXPECT_NE(s.str().find("proposals: 9 of this run's grasps planned, " + std::to_string(s.proposed_held) + " held"),
            std::string::npos)
      << s.str();
  const GraspSet ref = read_grasp_set(path("reference.h5")), got = read_grasp_set(path("proposals.h5"));
  ASSERT_EQ(got.rows, ref.rows);
  const int d = kGraspConfigDim, per_view = o.grasps_per_view;
  int proposed = 0, changed = 0;
  for (std::int64_t r = 0; r < got.rows; ++r) {
    const bool same_row =
        std::equal(got.config.begin() + r * d, got.config.begin() + (r + 1) * d, ref.config.begin() + r * d) &&
        got.label[r] == ref.label[r];
    if (got.object[r] == 0) {
      EXPECT_TRUE(same_row) << "row " << r << " of an unmarked object changed";
      continue;
    }
    const int k = static_cast<int>(r % per_view);  // position within its view
    if (k < 3) {
      ++proposed;
      EXPECT_EQ(got.type[r], k % 2) << "row " << r;
    }
    changed += !same_row;
  }
  EXPECT_EQ(proposed, 9);
  EXPECT_GE(changed, 9);  // the proposed rows at least (the heuristic's draws after them differ too)

  GraspJobOptions one = o;
  one.out_path = path("proposals_one_thread.h5");
  one.threads = 1;
  one.batch_size = 5;
  run_grasp_job(one);
  expect_same_file(path("proposals.h5"), path("proposals_one_thread.h5"));
}

// A proposer that finds fewer grasps than asked: the heuristic fills the view.
TEST_F(DatagenGrasps, TheHeuristicFillsTheViewWhenTheProposerFindsFewer) {
  GraspJobOptions o = options("proposals_few.h5");
  o.proposer = std::make_shared<FakeProposer>(o, 1);
  o.proposals_per_view = 3;
  o.proposals_yaml = "fake: 1\n";
  const GraspJobSummary s = run_grasp_job(o);
  EXPECT_EQ(s.proposed_rows, 6);  // 1 per view, 6 views
  EXPECT_EQ(s.written_rows, 6 * o.grasps_per_view);
}

// The proposals' settings are recorded, and a resume with other ones (or none) is refused.
TEST_F(DatagenGrasps, AResumeWithOtherProposalsIsRefused) {
  GraspJobOptions o = options("proposals_resume.h5");
  o.proposer = std::make_shared<FakeProposer>(o, 3);
  o.proposals_per_view = 2;
  o.proposals_yaml = "models: a\nprior: mdn\n";
  o.max_items = 2;
  run_grasp_job(o);
  EXPECT_EQ(read_grasp_set_meta(o.out_path).proposals_yaml, "models: a\nprior: mdn\n");
  GraspJobOptions other = o;
  other.proposals_yaml = "models: a\nprior: gmm\n";
  expect_error([&] { run_grasp_job(other); },
               "was written with proposals 'models: a\nprior: mdn\n', this run has 'models: a\nprior: gmm\n'");
  GraspJobOptions none = options("proposals_resume.h5");
  expect_error([&] { run_grasp_job(none); }, "was written with proposals 'models: a\nprior: mdn\n', this run has none");
  // The models folder moved: the same proposals (the settings below the path are what count).
  o.proposals_yaml = "models: b\nprior: mdn\n";
  o.max_items = -1;
  EXPECT_TRUE(run_grasp_job(o).complete);
  EXPECT_EQ(read_grasp_set_meta(path("reference.h5")).proposals_yaml, "");  // none: no attribute
}

TEST(ProposalsSettings, MatchWhateverTheModelsFoldersPath) {
  EXPECT_TRUE(proposals_settings_match("models: /a\nprior: mdn\n", "models: /b/c\nprior: mdn\n"));
  EXPECT_FALSE(proposals_settings_match("models: /a\nprior: mdn\n", "models: /a\nprior: gmm\n"));
  EXPECT_FALSE(proposals_settings_match("models: /a\nprior: mdn\n", ""));
  EXPECT_FALSE(proposals_settings_match("", "models: /a\nprior: mdn\n"));
  EXPECT_TRUE(proposals_settings_match("", ""));
  EXPECT_FALSE(proposals_settings_match("prior: mdn\n", "prior: gmm\n"));  // no path line: all of it counts
}

TEST_F(DatagenGrasps, BadProposalSettingsGiveOneClearError) {
  GraspJobOptions o = options("proposals_bad.h5");
  o.proposals_per_view = 2;
  expect_error([&] { run_grasp_job(o); }, "datagen grasps: proposals.per_view is 2 but no proposer is given");
  o.proposer = std::make_shared<FakeProposer>(o, 3);
  o.proposals_per_view = 5;
  expect_error([&] { run_grasp_job(o); }, "proposals.per_view must be in [0, grasps_per_view = 4] (got 5)");
  o.proposals_per_view = 2;
  expect_error([&] { run_grasp_job(o); }, "proposals_yaml is empty: a file with proposals records their settings");
  o.proposals_yaml = "fake: 3\n";
  o.proposal_objects = {1};
  expect_error([&] { run_grasp_job(o); }, "proposal_objects has 1 entries for 2 objects");
  EXPECT_FALSE(fs::exists(path("proposals_bad.h5")));
}

TEST_F(DatagenGrasps, ResumesAfterAnInterruptionIdentically) {
  GraspJobOptions o = options("resumed.h5");
  o.max_items = 2;
  const GraspJobSummary first = run_grasp_job(o);
  EXPECT_EQ(first.written, 2);
  EXPECT_FALSE(first.complete) << first.str();
  EXPECT_NE(first.str().find("incomplete: run again to resume"), std::string::npos) << first.str();
  EXPECT_EQ(read_grasp_labels(path("resumed.h5")).rows, 8);

  // A crash in the middle of a row: every dataset got the row except `scene` (appended last).
  {
    const GraspSet done = read_grasp_set(path("resumed.h5"));
    h5::File f = h5::File::open(path("resumed.h5"), h5::File::Mode::kReadWrite);
    f.dataset("voxels").append(done.voxels.data(), 1);
    f.dataset("size").append(done.size.data(), 1);
    f.dataset("config").append(done.config.data(), 1);
    f.dataset("label").append(done.label.data(), 1);
    f.dataset("type").append(done.type.data(), 1);
    f.dataset("quality").append(done.quality.data(), 1);
    f.dataset("object").append(done.object.data(), 1);
    f.dataset("outcome").append(done.outcome.data(), 1);
    f.flush();
  }
  // Resumed with a progress stream: it starts at the count already done.
  o.max_items = 1;
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  o.progress = log;
  const GraspJobSummary second = run_grasp_job(o);
  o.progress = nullptr;
  std::rewind(log);
  std::string lines;
  for (int c; (c = std::fgetc(log)) != EOF;) lines += static_cast<char>(c);
  std::fclose(log);
  EXPECT_EQ(second.written, 1);
  EXPECT_EQ(second.start_item, first.start_item + first.attempted);
  EXPECT_NE(lines.find(std::to_string(second.start_item + second.attempted) + "/6"), std::string::npos) << lines;
  EXPECT_EQ(second.rows(), 12) << "the half-written row was not dropped";

  // A crash that left the last view short of one row in `label` (so in the complete rows):
  // the whole view is dropped and made again.
  {
    h5::File f = h5::File::open(path("resumed.h5"), h5::File::Mode::kReadWrite);
    h5::Dataset label = f.dataset("label");
    label.resize(label.rows() - 1);
    f.flush();
  }
  o.max_items = -1;
  const GraspJobSummary third = run_grasp_job(o);
  EXPECT_TRUE(third.complete) << third.str();
  EXPECT_LT(third.start_item, second.start_item + second.attempted) << "the short view should be made again";
  EXPECT_EQ(first.written + second.written + third.written - 1, reference_.written);
  EXPECT_EQ(third.rows(), reference_.rows());
  EXPECT_EQ(third.file_skipped(), reference_.skipped);
  expect_same_counts(third.file, reference_.file);
  expect_same_file(path("reference.h5"), path("resumed.h5"));

  // Nothing left: a further run writes nothing, keeps the file and still summarises all of it.
  const GraspJobSummary done = run_grasp_job(o);
  EXPECT_EQ(done.attempted, 0);
  EXPECT_TRUE(done.complete);
  EXPECT_EQ(done.rows(), reference_.rows());
  expect_same_counts(done.file, reference_.file);
  expect_same_file(path("reference.h5"), path("resumed.h5"));
}

TEST_F(DatagenGrasps, RefusesAResumeWithOtherSettings) {
  GraspJobOptions o = options("reference.h5");
  o.seed = 5;
  expect_error([&] { run_grasp_job(o); }, "was written with seed 4, this run has seed 5");
  expect_error([&] { run_grasp_job(o); }, "--fresh");
  o = options("reference.h5");
  o.mesh_paths.pop_back();
  expect_error([&] { run_grasp_job(o); }, "was written for 2 objects, this run has 1");
  o = options("reference.h5");
  std::swap(o.mesh_paths[0], o.mesh_paths[1]);
  expect_error([&] { run_grasp_job(o); }, "object 0 was '" + meshes_[0] + "', this run has '" + meshes_[1] + "'");
  o = options("reference.h5");
  o.grasps_per_view = 5;
  expect_error([&] { run_grasp_job(o); }, "was written with 4 grasps per view, this run has 5");
  o = options("reference.h5");
  o.views_per_object = 2;
  expect_error([&] { run_grasp_job(o); }, "was written with 3 views per object, this run has 2");
  o = options("reference.h5");
  o.mesh_scale = 2.0;  // the same files, other objects
  expect_error([&] { run_grasp_job(o); }, "object 0 (" + meshes_[0] + ") is not the one this file was written for");
  EXPECT_EQ(read_grasp_labels(path("reference.h5")).rows, reference_.rows()) << "a refused resume changed the file";

  // A grasp file of an older voxgrasp (format but no job attributes) is not resumed either.
  {
    h5::File f = h5::File::create(path("older.h5"));
    f.create_dataset("voxels", h5::DType::kUInt8, {32, 32, 32});
    f.set_attribute("format", "voxgrasp.grasps/1");
  }
  o = options("older.h5");
  expect_error([&] { run_grasp_job(o); }, "no seed / views_per_object / grasps_per_view");

  // --fresh (resume = false) starts the file afresh with the new settings.
  fs::copy_file(path("reference.h5"), path("fresh.h5"));
  o = options("fresh.h5");
  o.seed = 5;
  o.resume = false;
  o.max_items = 0;
  const GraspJobSummary fresh = run_grasp_job(o);
  EXPECT_EQ(fresh.rows(), 0);
  EXPECT_EQ(read_grasp_set_meta(path("fresh.h5")).seed, 5u);
}

TEST_F(DatagenGrasps, FailedPerceptionIsSkippedAndCounted) {
  GraspJobOptions o = options("skipped.h5");
  o.perception.min_cluster_size = 900000;  // no cluster can be this large: every view fails
  o.perception.max_cluster_size = 1000000;
  const GraspJobSummary s = run_grasp_job(o);
  EXPECT_EQ(s.attempted, 6);
  EXPECT_EQ(s.skipped, 6);
  EXPECT_EQ(s.written, 0);
  EXPECT_EQ(s.rows(), 0);
  EXPECT_EQ(s.file_skipped(), 6);
  EXPECT_TRUE(s.complete);
  EXPECT_FALSE(s.first_skip_reason.empty());
  EXPECT_NE(s.str().find("0 grasps from 0 views (6 skipped)"), std::string::npos) << s.str();
}

// ---- grasps.h5 without the job ------------------------------------------------------------------

GraspSet rows_for_scenes(const std::vector<std::int64_t>& scenes, int per_scene) {
  GraspSet s;
  s.grid = 4;
  for (std::int64_t sc : scenes)
    for (int k = 0; k < per_scene; ++k) {
      const std::uint8_t outcome = static_cast<std::uint8_t>((sc + k) % 4);
      s.voxels.insert(s.voxels.end(), 64, static_cast<std::uint8_t>(k));
      s.size.insert(s.size.end(), {0.1f, 0.05f, 0.02f});
      for (int d = 0; d < kGraspConfigDim; ++d) s.config.push_back(0.01f * static_cast<float>(d + k));
      s.label.push_back(outcome == 0 ? 1 : 0);
      s.type.push_back(k % 2);
      s.quality.push_back(outcome == 0 ? 0.1f : 0.0f);
      s.object.push_back(static_cast<std::int32_t>(sc / 2));
      s.outcome.push_back(outcome);
      s.scene.push_back(sc);
      ++s.rows;
    }
  return s;
}

GraspSetMeta small_meta() {
  GraspSetMeta m;
  m.object_names = {"a.obj", "b.obj"};
  m.seed = 9;
  m.views_per_object = 2;
  m.grasps_per_view = 3;
  m.hand = "allegro_right";
  m.grid = 4;
  return m;
}

TEST(GraspSetFile, OpenForAppendDropsPartialRowsAndShortScenes) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("vg_grasp_set_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "g.h5").string();
  {
    GraspSetWriter w = GraspSetWriter::create(file, small_meta());
    w.append(rows_for_scenes({0}, 3));
    w.append(rows_for_scenes({2}, 3));
    EXPECT_EQ(w.rows(), 6);
    EXPECT_EQ(w.last_scene(), 2);
    expect_error([&] { w.append(rows_for_scenes({1}, 3)); }, "scene 1 after scene 2");
    GraspSet no_outcome = rows_for_scenes({3}, 3);
    no_outcome.outcome.clear();
    expect_error([&] { w.append(no_outcome); }, "set has 0 outcomes for 3 rows");
  }
  // A row of scene 3 in every dataset but `scene`: dropped on open.
  {
    h5::File f = h5::File::open(file, h5::File::Mode::kReadWrite);
    const GraspSet r = rows_for_scenes({3}, 1);
    f.dataset("voxels").append(r.voxels.data(), 1);
    f.dataset("label").append(r.label.data(), 1);
    f.dataset("outcome").append(r.outcome.data(), 1);
    f.flush();
  }
  {
    GraspSetWriter w = GraspSetWriter::open_for_append(file, small_meta());
    EXPECT_EQ(w.rows(), 6);
    EXPECT_EQ(w.last_scene(), 2);
  }
  EXPECT_EQ(read_grasp_set(file).rows, 6);
  // `type` one row short: scene 2 has 2 complete rows of 3 and is dropped as a whole.
  {
    h5::File f = h5::File::open(file, h5::File::Mode::kReadWrite);
    h5::Dataset type = f.dataset("type");
    type.resize(type.rows() - 1);
    f.flush();
  }
  {
    GraspSetWriter w = GraspSetWriter::open_for_append(file, small_meta());
    EXPECT_EQ(w.rows(), 3);
    EXPECT_EQ(w.last_scene(), 0);
    w.append(rows_for_scenes({2, 3}, 3));
  }
  const GraspSet back = read_grasp_set(file);
  const GraspSet want = rows_for_scenes({0, 2, 3}, 3);
  EXPECT_EQ(back.rows, 9);
  EXPECT_EQ(back.scene, want.scene);
  EXPECT_EQ(back.outcome, want.outcome);
  EXPECT_EQ(back.type, want.type);
  EXPECT_EQ(back.voxels, want.voxels);
  EXPECT_EQ(back.config, want.config);
  {
    h5::File f = h5::File::open(file);
    for (const std::string& name : f.dataset_names()) {
      if (name == "object_names") continue;
      EXPECT_EQ(f.dataset(name).rows(), 9) << name;
    }
  }

  // A kill while the last chunk of 'scene' (1024 rows) was rewritten left it unreadable: all of its
  // rows are dropped and made again.
  ASSERT_TRUE(test::damage_chunk(file, "scene", 8));
  {
    GraspSetWriter w = GraspSetWriter::open_for_append(file, small_meta());
    EXPECT_EQ(w.rows(), 0);
    EXPECT_EQ(w.remade_rows(), 9);
    EXPECT_EQ(w.last_scene(), -1);
    w.append(rows_for_scenes({0}, 3));
  }
  EXPECT_EQ(read_grasp_set(file).scene, rows_for_scenes({0}, 3).scene);

  GraspSetMeta other = small_meta();
  other.hand = "allegro_left";
  expect_error([&] { GraspSetWriter::open_for_append(file, other); }, "written for hand 'allegro_right'");
  other = small_meta();
  other.with_outcome = false;
  expect_error([&] { GraspSetWriter::open_for_append(file, other); }, "has 'outcome' dataset");
  fs::remove_all(dir);
}

TEST(GraspSetFile, OutcomeIsOptionalAndChecked) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("vg_grasp_outcome_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  GraspSet s = rows_for_scenes({0, 1}, 4);
  s.outcome.clear();
  const std::string old_style = (dir / "old.h5").string();
  write_grasp_set(old_style, s);
  const GraspSet back = read_grasp_set(old_style);
  EXPECT_EQ(back.rows, 8);
  EXPECT_TRUE(back.outcome.empty());
  EXPECT_EQ(back.label, s.label);
  EXPECT_FALSE(read_grasp_set_meta(old_style).with_outcome);
  // Without outcomes the summary still counts held vs failed.
  const GraspSetSummary sum = summarize_grasp_set(back);
  EXPECT_EQ(sum.rows(), 8);
  EXPECT_EQ(sum.scenes, 2);
  std::int64_t held = 0;
  for (auto l : s.label) held += l;
  EXPECT_EQ(sum.held(), held);
  EXPECT_EQ(sum.failed_unknown[0] + sum.failed_unknown[1], 8 - held);
  EXPECT_NE(sum.table().find("failed (?)"), std::string::npos) << sum.table();

  // An outcome that contradicts its label is refused on read, naming the row.
  GraspSet bad = rows_for_scenes({0}, 2);
  bad.outcome[1] = 0;  // held, but label 0
  const std::string bad_file = (dir / "bad.h5").string();
  write_grasp_set(bad_file, bad);
  expect_error([&] { read_grasp_set(bad_file); }, "outcome[1] is 0 but label[1] is 0");
  // Required datasets keep their errors.
  {
    h5::File f = h5::File::create((dir / "nolabel.h5").string());
    f.create_dataset("voxels", h5::DType::kUInt8, {4, 4, 4});
  }
  expect_error([&] { read_grasp_set((dir / "nolabel.h5").string()); }, "has no dataset 'size'");
  fs::remove_all(dir);
}

TEST(GraspSetSummaryTest, CountsByTypeAndOutcome) {
  const GraspSet s = rows_for_scenes({0, 1, 5}, 4);
  const GraspSetSummary sum = summarize_grasp_set(s);
  std::int64_t want[2][GraspSetSummary::kOutcomes] = {};
  for (std::int64_t r = 0; r < s.rows; ++r) ++want[s.type[r]][s.outcome[r]];
  for (int t = 0; t < 2; ++t)
    for (int o = 0; o < GraspSetSummary::kOutcomes; ++o) EXPECT_EQ(sum.count[t][o], want[t][o]);
  EXPECT_EQ(sum.rows(), 12);
  EXPECT_EQ(sum.rows(0), 6);
  EXPECT_EQ(sum.rows(1), 6);
  EXPECT_EQ(sum.scenes, 3);
  // Scene 0: outcomes 0 1 2 3, scene 1: 1 2 3 0, scene 5: 1 2 3 0 → 3 held of 12.
  EXPECT_EQ(sum.held(), 3);
  const std::string table = sum.table();
  EXPECT_NE(table.find("all              12    25.0%"), std::string::npos) << table;
  EXPECT_EQ(table.find("failed (?)"), std::string::npos) << table;
  GraspSet broken = s;
  broken.type.pop_back();
  expect_error([&] { summarize_grasp_set(broken); }, "12 rows but 12 labels, 11 types");
}

// `voxgrasp datagen summary`'s text: the file, per source, per object.
TEST(GraspSetSummaryTest, FileSummaryPerSourceAndObject) {
  // Objects 0 (scenes 0, 1) and 2 (scene 5); object 1 has no rows. Object 0: 1 of 4 side and 1 of
  // 4 overhead held; object 2: 0 of 2 side, 1 of 2 overhead.
  const GraspSet s = rows_for_scenes({0, 1, 5}, 4);
  const std::vector<GraspSetSummary> per = summarize_grasp_set_by_object(s, 3);
  ASSERT_EQ(per.size(), 3u);
  EXPECT_EQ(per[0].rows(0), 4);
  EXPECT_EQ(per[0].held(0), 1);
  EXPECT_EQ(per[0].held(1), 1);
  EXPECT_EQ(per[0].scenes, 2);
  EXPECT_EQ(per[1].rows(), 0);
  EXPECT_EQ(per[2].rows(0), 2);
  EXPECT_EQ(per[2].held(0), 0);
  EXPECT_EQ(per[2].held(1), 1);
  expect_error([&] { summarize_grasp_set_by_object(s, 2); }, "object[8] is 2, the file has 2 objects");

  const fs::path dir = fs::temp_directory_path() / ("vg_summary_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  GraspSetMeta m = small_meta();
  m.object_names = {"/meshes/a.obj", "/meshes/b.ply", "/meshes/c.ply"};
  m.object_sha256 = {sha256_hex("a"), sha256_hex("b"), sha256_hex("c")};
  m.object_scale = {1.0, 1.0, 1.0};
  m.object_source = {"primitives", "scans", "scans"};
  const std::string file = (dir / "g.h5").string();
  write_grasp_set(file, s, m);
  const std::string text = grasp_file_summary(file, true);
  EXPECT_NE(text.find(file + ": 12 grasps, 3 objects, 3 scenes, grasp vector version 2"), std::string::npos) << text;
  EXPECT_NE(text.find("source primitives (1 objects, 2 scenes):"), std::string::npos) << text;
  EXPECT_NE(text.find("source scans (2 objects, 1 scenes):"), std::string::npos) << text;
  EXPECT_NE(text.find("     0  primitives        4  25.0%         4  25.0%  a.obj"), std::string::npos) << text;
  EXPECT_NE(text.find("     2  scans             2   0.0%         2  50.0%  c.ply"), std::string::npos) << text;
  EXPECT_EQ(grasp_file_summary(file, false).find("a.obj"), std::string::npos) << "no object lines without per_object";
  expect_error([&] { grasp_file_summary((dir / "missing.h5").string(), false); }, "missing.h5");
  fs::remove_all(dir);
}

// The table by perceived height: rows of 2 cm tall boxes land in the 2-4 cm bin, 5 cm ones in 4-6.
TEST(GraspSetSummaryTest, HeightTableBinsThePerceivedBoxHeight) {
  GraspSet s = rows_for_scenes({0, 1, 5}, 4);              // sizes 0.1 x 0.05 x 0.02 m
  for (int r = 8; r < 12; ++r) s.size[3 * r + 2] = 0.05f;  // scene 5's rows: 5 cm tall
  const std::string table = grasp_height_table(s, 0.02);
  // Scenes 0 and 1: 4 side rows (1 held: scene 0, k = 0), 4 overhead (1 held: scene 1, k = 3);
  // scene 5: 2 side (none held), 2 overhead (1 held). Row k of scene c has outcome (c + k) % 4 (held,
  // collision, no_contact, slipped) and type k % 2: the 2 cm rows have each outcome once per type,
  // scene 5's side rows are a collision and a slip, its overhead rows a no_contact and a hold.
  EXPECT_NE(table.find("side             2-4         4    25.0%      25.0%       25.0%    25.0%     0.0%"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("overhead         2-4         4    25.0%      25.0%       25.0%    25.0%     0.0%"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("side             4-6         2     0.0%      50.0%        0.0%    50.0%     0.0%"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("overhead         4-6         2    50.0%       0.0%       50.0%     0.0%     0.0%"),
            std::string::npos)
      << table;
  expect_error([&] { grasp_height_table(s, 0.0); }, "must be > 0");
  GraspSet no_size = s;
  no_size.size.clear();
  expect_error([&] { grasp_height_table(no_size, 0.02); }, "12 rows but 0 sizes");
}

}  // namespace
}  // namespace voxgrasp

namespace voxgrasp {
namespace {

// A box larger than the hand's span in every resting pose (30 × 35 × 40 cm) after two hand-sized
// primitives, with per-object view counts: its views are skipped without a render, it is named in
// the summary and in the file's wide_objects (once, also after a resume), and the rows of the
// other objects follow their own view counts.
TEST_F(DatagenGrasps, SkipsObjectsWiderThanTheHandAndNamesThem) {
  const std::string large = path("large_box.obj");
  save_obj(make_box(Eigen::Vector3d(0.30, 0.35, 0.40), 2), large);
  GraspJobOptions o = options("wide.h5");
  o.mesh_paths = {meshes_[0], meshes_[1], large};
  o.object_views = {2, 1, 3};
  o.grasps_per_view = 2;
  const GraspJobSummary s = run_grasp_job(o);
  ASSERT_TRUE(s.complete) << s.str();
  EXPECT_EQ(s.total_items, 6);
  ASSERT_EQ(s.wide_objects, std::vector<std::string>{large});
  EXPECT_GT(s.hand_span, 0.1);
  EXPECT_LT(s.hand_span, 0.30) << "the large box must be wider than the span";
  EXPECT_GE(s.skipped, 3);
  EXPECT_NE(s.str().find("skipped 1 object wider than the hand (span "), std::string::npos) << s.str();
  EXPECT_NE(s.str().find(" m): large_box.obj"), std::string::npos) << s.str();
  const GraspSet a = read_grasp_set(path("wide.h5"));
  for (std::int64_t r = 0; r < a.rows; ++r) {
    EXPECT_EQ(a.object[r], a.scene[r] < 2 ? 0 : 1) << "items 0-1 object 0, 2 object 1, 3-5 the box (none)";
  }
  GraspSetMeta m = read_grasp_set_meta(path("wide.h5"));
  EXPECT_EQ(m.wide_objects, std::vector<std::string>{large});
  EXPECT_EQ(m.object_views, (std::vector<std::int64_t>{2, 1, 3}));
  // Resumed: the file ends before the box's views (they wrote nothing), so they are made again and
  // the box is found again, but named once.
  const GraspJobSummary again = run_grasp_job(o);
  EXPECT_EQ(again.wide_objects, std::vector<std::string>{large});
  EXPECT_EQ(again.written, 0);
  m = read_grasp_set_meta(path("wide.h5"));
  EXPECT_EQ(m.wide_objects, std::vector<std::string>{large});
}

}  // namespace
}  // namespace voxgrasp
