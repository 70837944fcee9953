// The reconstruction-data job: content that lines up, determinism (seeds, thread counts),
// resumption after an interruption (and after a half-written row) equal to an uninterrupted run,
// skipped views, and clear errors for mismatched or corrupt files.
#include <gtest/gtest.h>

#include "tests/expect_error.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "core/sha256.h"
#include "data/datagen/datagen_reconstruction.h"
#include "data/geometry/primitives.h"
#include "data/io/reconstruction_dataset.h"
#include "tests/core/hdf5_test_files.h"

namespace fs = std::filesystem;
using namespace voxgrasp;

namespace {

using test::expect_error;

class DatagenReconstruction : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("voxgrasp_test_datagen_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    meshes_ = write_primitive_set((dir_ / "meshes").string(), 3, 5);
    // The reference: an uninterrupted run on two threads.
    ReconstructionJobOptions o = options("reference.h5");
    reference_ = run_reconstruction_job(o);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static ReconstructionJobOptions options(const std::string& name) {
    ReconstructionJobOptions o;
    o.out_path = (dir_ / name).string();
    o.mesh_paths = meshes_;
    o.views_per_object = 4;
    o.seed = 77;
    o.threads = 2;
    o.batch_size = 4;
    o.progress = nullptr;
    o.config_yaml = "seed: 77\n";
    return o;
  }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }

  // Every row and the metadata equal.
  static void expect_same_file(const std::string& a, const std::string& b) {
    ReconstructionReader ra(a), rb(b);
    ASSERT_EQ(ra.size(), rb.size());
    EXPECT_EQ(ra.meta().object_names, rb.meta().object_names);
    EXPECT_EQ(ra.meta().seed, rb.meta().seed);
    for (std::int64_t i = 0; i < ra.size(); ++i) EXPECT_TRUE(ra.read(i) == rb.read(i)) << "row " << i << " differs";
  }

  static inline fs::path dir_;
  static inline std::vector<std::string> meshes_;
  static inline ReconstructionJobSummary reference_;
};

}  // namespace

TEST_F(DatagenReconstruction, WritesAlignedPartialAndFullGrids) {
  EXPECT_TRUE(reference_.complete) << reference_.str();
  EXPECT_EQ(reference_.total_items, 12);
  EXPECT_EQ(reference_.attempted, 12);
  EXPECT_EQ(reference_.written + reference_.skipped, 12);
  EXPECT_GE(reference_.written, 10) << reference_.str() << " first skip: " << reference_.first_skip_reason;
  EXPECT_EQ(reference_.threads_used, 2) << "the job should compute items on both threads";

  ReconstructionReader r(path("reference.h5"));
  ASSERT_EQ(r.size(), reference_.written);
  EXPECT_EQ(r.meta().object_names, meshes_);
  EXPECT_EQ(r.meta().seed, 77u);
  EXPECT_EQ(r.meta().views_per_object, 4);
  EXPECT_EQ(r.meta().config_yaml, "seed: 77\n");
  EXPECT_FALSE(r.meta().version.empty());
  ASSERT_EQ(r.meta().object_sha256.size(), meshes_.size());
  for (size_t i = 0; i < meshes_.size(); ++i) {
    EXPECT_EQ(r.meta().object_sha256[i], sha256_file_hex(meshes_[i]));
    EXPECT_EQ(r.meta().object_scale[i], 1.0);
  }
  EXPECT_TRUE(fs::exists(path("reference.h5") + ".objects.csv"));
  std::int64_t last_view = -1;
  for (std::int64_t i = 0; i < r.size(); ++i) {
    const ReconstructionItem item = r.read(i);
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_GT(item.view, last_view);
    last_view = item.view;
    EXPECT_EQ(item.object, item.view / 4);
    // Primitive extents are 4..25 cm; the perceived box is near that.
    EXPECT_GT(item.size.minCoeff(), 0.02f);
    EXPECT_LT(item.size.maxCoeff(), 0.3f);
    const int partial = item.partial.count(), full = item.full.count();
    EXPECT_GT(partial, 50);
    EXPECT_GT(full, partial);
    // Partial and full line up: the partial cells lie in the (1-voxel dilated) full grid.
    const VoxelGrid dilated = dilate(item.full, 1);
    int outside = 0;
    for (int c = 0; c < VoxelGrid::kCells; ++c) outside += item.partial.cells[c] && !dilated.cells[c];
    EXPECT_LE(outside, partial / 20) << outside << " of " << partial << " partial cells outside the full grid";
  }
}

TEST_F(DatagenReconstruction, DeterministicForASeedWhateverTheThreads) {
  ReconstructionJobOptions o = options("again.h5");
  o.threads = 1;
  o.batch_size = 5;
  run_reconstruction_job(o);
  expect_same_file(path("reference.h5"), path("again.h5"));

  o = options("other_seed.h5");
  o.seed = 78;
  run_reconstruction_job(o);
  ReconstructionReader a(path("reference.h5")), b(path("other_seed.h5"));
  ASSERT_GT(std::min(a.size(), b.size()), 0);
  EXPECT_FALSE(a.read(0) == b.read(0)) << "another seed gave the same first row";
}

TEST_F(DatagenReconstruction, ResumesAfterAnInterruptionIdentically) {
  ReconstructionJobOptions o = options("resumed.h5");
  o.max_items = 5;
  const ReconstructionJobSummary first = run_reconstruction_job(o);
  EXPECT_EQ(first.written, 5);
  EXPECT_FALSE(first.complete);
  EXPECT_EQ(ReconstructionReader(path("resumed.h5")).size(), 5);

  // A crash in the middle of the next row: `partial` and `full` got a row, the rest did not.
  {
    h5::File f = h5::File::open(path("resumed.h5"), h5::File::Mode::kReadWrite);
    std::vector<std::uint8_t> junk(VoxelGrid::kCells, 1);
    f.dataset("partial").append(junk.data(), 1);
    f.dataset("full").append(junk.data(), 1);
    f.flush();
  }
  o.max_items = 3;
  const ReconstructionJobSummary second = run_reconstruction_job(o);
  EXPECT_EQ(second.written, 3);
  EXPECT_GT(second.start_item, 4);
  o.max_items = -1;
  const ReconstructionJobSummary third = run_reconstruction_job(o);
  EXPECT_TRUE(third.complete);
  EXPECT_EQ(third.rows, reference_.written);
  EXPECT_EQ(first.written + second.written + third.written, reference_.written);
  expect_same_file(path("reference.h5"), path("resumed.h5"));

  // Nothing left: a further run writes nothing and keeps the file.
  const ReconstructionJobSummary done = run_reconstruction_job(o);
  EXPECT_EQ(done.attempted, 0);
  EXPECT_TRUE(done.complete);
  expect_same_file(path("reference.h5"), path("resumed.h5"));
}

// A kill while the last chunk of 'full' was rewritten left it unreadable: the resumed run says so,
// makes its rows again and ends with the uninterrupted run's file.
TEST_F(DatagenReconstruction, ResumeMakesADamagedLastChunkAgain) {
  ReconstructionJobOptions o = options("damaged.h5");
  o.max_items = 5;
  EXPECT_EQ(run_reconstruction_job(o).written, 5);
  ASSERT_TRUE(test::damage_chunk(path("damaged.h5"), "full", 4));
  EXPECT_THROW(ReconstructionReader(path("damaged.h5")).read(4), Error) << "a reader is not told to skip it";
  o.max_items = -1;
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  o.progress = log;
  const ReconstructionJobSummary resumed = run_reconstruction_job(o);
  std::rewind(log);
  std::string text(4096, '\0');
  text.resize(std::fread(text.data(), 1, text.size(), log));
  std::fclose(log);
  EXPECT_NE(text.find("5 rows of " + path("damaged.h5") + " did not read back whole"), std::string::npos) << text;
  EXPECT_EQ(resumed.start_item, 0) << "the damaged chunk held rows 0-4";
  EXPECT_TRUE(resumed.complete);
  expect_same_file(path("reference.h5"), path("damaged.h5"));
}

TEST_F(DatagenReconstruction, FailedPerceptionIsSkippedAndCounted) {
  ReconstructionJobOptions o = options("skipped.h5");
  o.perception.min_cluster_size = 900000;  // no cluster can be this large: every view fails
  o.perception.max_cluster_size = 1000000;
  const ReconstructionJobSummary s = run_reconstruction_job(o);
  EXPECT_EQ(s.attempted, 12);
  EXPECT_EQ(s.skipped, 12);
  EXPECT_EQ(s.written, 0);
  EXPECT_TRUE(s.complete);
  EXPECT_NE(s.first_skip_reason.find("no object above the table"), std::string::npos) << s.first_skip_reason;
  EXPECT_EQ(ReconstructionReader(path("skipped.h5")).size(), 0);
}

TEST_F(DatagenReconstruction, MismatchedOrCorruptFilesGiveClearErrors) {
  ReconstructionJobOptions o = options("reference.h5");
  o.seed = 1;
  expect_error([&] { run_reconstruction_job(o); }, "was written with seed 77, this run has seed 1");
  o = options("reference.h5");
  o.views_per_object = 5;
  expect_error([&] { run_reconstruction_job(o); }, "was written with 4 views per object, this run has 5");
  o = options("reference.h5");
  o.mesh_scale = 0.5;
  expect_error([&] { run_reconstruction_job(o); }, "is not the one this file was written for");

  std::ofstream(path("corrupt.h5")) << "garbage, not HDF5";
  o = options("corrupt.h5");
  expect_error([&] { run_reconstruction_job(o); }, "corrupt.h5: not an HDF5 file");

  // An HDF5 file that is not a reconstruction set.
  {
    h5::File f = h5::File::create(path("other.h5"));
    f.create_dataset("label", h5::DType::kUInt8, {});
  }
  expect_error([&] { ReconstructionReader r(path("other.h5")); }, "other.h5 has no dataset 'partial'");

  o = options("x.h5");
  o.mesh_paths.push_back(path("meshes/no_such_mesh.obj"));
  expect_error([&] { run_reconstruction_job(o); }, "no_such_mesh.obj");
  o = options("x.h5");
  o.views_per_object = 0;
  expect_error([&] { run_reconstruction_job(o); }, "datagen reconstruction: views_per_object must be >= 1");
  expect_error([&] { list_mesh_files(path("nowhere")); }, "is not a folder");
}
