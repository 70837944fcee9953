// Sharded data generation: `datagen grasps|reconstruction --shard I/N` then `datagen merge` gives
// the file one process writes, dataset by dataset, byte for byte (a shard resumed after a stop
// included); merges of shards that do not belong together fail with one error naming the file;
// `--mpi` under `mpirun -np 2` (when MPI is built in) gives the same file, and says MPI is not
// built in otherwise.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "tests/tools/cli_runner.h"
#include "tests/tools/hdf5_contents.h"

namespace fs = std::filesystem;

namespace {

using voxgrasp::test::CliResult;
using voxgrasp::test::expect_same_datasets;
using voxgrasp::test::run_shell;
using voxgrasp::test::run_voxgrasp;

// 3 primitives × 2 views: 6 items, shards of 3 (2 shards) or 2 (3 shards).
const std::string kTiny = " --set objects.primitives=3 --set views_per_object=2";

class DatagenShards : public voxgrasp::test::TempFolderTest {
 protected:
  DatagenShards() : TempFolderTest("vg_shards") {}

  // `voxgrasp <args>`, which must succeed.
  std::string ok(const std::string& args) {
    const CliResult r = run_voxgrasp(args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.output;
    return r.output;
  }

  // `datagen merge` of `shards` into `out` must fail with one error line holding `needle`.
  void expect_merge_error(const std::string& shards, const std::string& out, const std::string& needle) {
    const CliResult r = run_voxgrasp("datagen merge --out " + out + " " + shards);
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output.rfind("voxgrasp: error: datagen merge: ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << "expected '" << needle << "' in:\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line:\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << "a failed merge writes no output";
  }

  // The single-process file, then `shards` shards (shard 1 first stopped after one view and
  // resumed), merged: every dataset equal.
  void shards_merge_to_the_single_file(const std::string& kind, int shards) {
    const std::string job = "datagen " + kind + kTiny;
    ok(job + " --out " + path("whole.h5"));
    const std::string out = path("sharded.h5");
    for (int i = 0; i < shards; ++i) {
      const std::string shard = " --shard " + std::to_string(i) + "/" + std::to_string(shards);
      if (i == 1) {
        ok(job + shard + " --max-items 1 --out " + out);
        const std::string log = ok(job + " --out " + out + shard);
        EXPECT_NE(log.find("complete"), std::string::npos) << log;
      } else {
        ok(job + shard + " --out " + out);
      }
      EXPECT_TRUE(fs::exists(out + ".shard-" + std::to_string(i) + "-of-" + std::to_string(shards) + ".h5"));
    }
    EXPECT_FALSE(fs::exists(out)) << "shards write beside the output, not the output";
    const std::string log = ok("datagen merge --out " + out);  // finds the shards beside the output
    EXPECT_NE(log.find("datagen merge: " + std::to_string(shards) + " " + kind + " shards"), std::string::npos) << log;
    expect_same_datasets(path("whole.h5"), out);
  }
};

}  // namespace

TEST_F(DatagenShards, GraspShardsMergeToTheSingleProcessFile) { shards_merge_to_the_single_file("grasps", 2); }

TEST_F(DatagenShards, ReconstructionShardsMergeToTheSingleProcessFile) {
  shards_merge_to_the_single_file("reconstruction", 2);
}

TEST_F(DatagenShards, ThreeShardsOfReconstructionToo) { shards_merge_to_the_single_file("reconstruction", 3); }

TEST_F(DatagenShards, BadMergesGiveOneClearError) {
  const std::string job = "datagen reconstruction" + kTiny;
  const std::string out = path("r.h5");
  const std::string s0 = out + ".shard-0-of-2.h5", s1 = out + ".shard-1-of-2.h5";
  ok(job + " --shard 0/2 --out " + out);
  ok(job + " --shard 1/2 --max-items 1 --out " + out);  // incomplete
  const std::string merged = path("merged.h5");
  expect_merge_error(s0 + " " + s1, merged, s1 + " is incomplete");
  ok(job + " --shard 1/2 --out " + out);  // now complete
  expect_merge_error(s0, merged, "shard 1 of 2 is missing");
  expect_merge_error(s0 + " " + s0 + " " + s1, merged, " are both shard 0 of 2");
  ok(job + " --shard 2/3 --out " + out);
  expect_merge_error(s0 + " " + s1 + " " + out + ".shard-2-of-3.h5", merged, "different shard counts");
  ok(job + " --set seed=2 --shard 1/2 --out " + path("seed2/r.h5"));  // its own primitives
  expect_merge_error(s0 + " " + path("seed2/r.h5.shard-1-of-2.h5"), merged, "in 'seed'");
  ok(job + " --out " + path("whole.h5"));
  expect_merge_error(s0 + " " + path("whole.h5"), merged, path("whole.h5") + " is not a shard");
  ok("datagen grasps" + kTiny + " --set grasps_per_view=2 --shard 1/2 --out " + path("g.h5"));
  expect_merge_error(s0 + " " + path("g.h5.shard-1-of-2.h5"), merged, "is a grasps file");
  expect_merge_error(s0 + " " + path("nothing.h5"), merged, path("nothing.h5") + ": no such file");
  expect_merge_error("", path("none.h5"), "no shard files");
  ok("datagen merge --out " + merged + " " + s1 + " " + s0);  // any order
}

TEST_F(DatagenShards, BadShardFlagsGiveOneClearError) {
  for (const std::string shard : {"2/2", "1", "-1/2", "a/b", "0/0"}) {
    const CliResult r = run_voxgrasp("datagen reconstruction" + kTiny + " --shard " + shard + " --out " + path("x.h5"));
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("voxgrasp: error: --shard '" + shard + "': expected I/N"), std::string::npos) << r.output;
  }
  // A shard file resumed as another shard.
  ok("datagen reconstruction" + kTiny + " --shard 0/2 --max-items 1 --out " + path("y.h5"));
  ok("datagen reconstruction" + kTiny + " --max-items 1 --out " + path("y.h5.shard-0-of-2.h5") + " --fresh");
  const CliResult r = run_voxgrasp("datagen reconstruction" + kTiny + " --out " + path("y.h5.shard-0-of-2.h5"));
  EXPECT_EQ(r.exit_code, 0) << "an ordinary file of that name resumes as one: " << r.output;
  const CliResult bad = run_voxgrasp("datagen reconstruction" + kTiny + " --shard 0/2 --out " + path("y.h5"));
  EXPECT_NE(bad.exit_code, 0) << bad.output;
  EXPECT_NE(bad.output.find("is not a shard, this run writes shard 0 of 2"), std::string::npos) << bad.output;
}

#ifdef VOXGRASP_MPIEXEC
std::string mpirun(int ranks) { return voxgrasp::test::mpirun_voxgrasp(ranks); }

TEST_F(DatagenShards, MpiTwoRanksWriteTheSingleProcessFile) {
  for (const std::string kind : {"grasps", "reconstruction"}) {
    const std::string job = "datagen " + kind + kTiny + " --set job.threads=1";
    ok(job + " --out " + path(kind + "_whole.h5"));
    const std::string out = path(kind + "_mpi.h5");
    const CliResult r = run_shell(mpirun(2) + job + " --mpi --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("datagen merge: 2 " + kind + " shards"), std::string::npos) << r.output;
    expect_same_datasets(path(kind + "_whole.h5"), out);
  }
}

// Rank 1 cannot write its shard (an ordinary file has its name): its own error, rank 0's line
// naming it, a non-zero exit, no merged file, rank 0's shard complete.
TEST_F(DatagenShards, MpiRankThatFailsEndsTheJobWithOneError) {
  const std::string job = "datagen reconstruction" + kTiny + " --set job.threads=1";
  const std::string out = path("r.h5");
  ok(job + " --out " + out + ".shard-1-of-2.h5");
  const CliResult r = run_shell(mpirun(2) + job + " --mpi --out " + out);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("voxgrasp: error: rank 1 of 2: " + out + ".shard-1-of-2.h5 is not a shard"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("voxgrasp: error: datagen reconstruction --mpi: rank 1 of 2 failed"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  const CliResult merge = run_voxgrasp("datagen merge --out " + out + " " + out + ".shard-0-of-2.h5");
  EXPECT_NE(merge.output.find("shard 1 of 2 is missing"), std::string::npos) << "shard 0 is complete: " << merge.output;
}

TEST_F(DatagenShards, MpiLaunchWithoutTheFlagIsRefused) {
  const CliResult r = run_shell(mpirun(2) + "datagen reconstruction" + kTiny + " --out " + path("r.h5"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("started by an MPI launcher with 2 processes (OMPI_COMM_WORLD_SIZE) but without --mpi"),
            std::string::npos)
      << r.output;
}
#else
TEST_F(DatagenShards, MpiNotBuiltInIsSaid) {
  const CliResult r = run_voxgrasp("datagen reconstruction" + kTiny + " --mpi --out " + path("r.h5"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--mpi: MPI is not built in"), std::string::npos) << r.output;
}

TEST_F(DatagenShards, MpiTwoRanksWriteTheSingleProcessFile) {
  GTEST_SKIP() << "MPI is not built in: mpirun -np 2 not tested (install libopenmpi-dev and reconfigure)";
}
#endif
