// `train --mpi` under `mpirun -np 2` (when MPI is built in): the model one process trains with the
// same global batch, to summation order; a run whose rank is killed keeps its last checkpoint and
// resumes; a bad config on one rank ends the job with one error line naming the rank; a launch
// without --mpi is refused. Without MPI, --mpi says it is not built in. (The data-parallel loop
// itself is tested on thread replicas in tests/train/test_data_parallel.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "../train/toy_data.h"
#include "../train/train_test_util.h"
#include "nn/checkpoint.h"
#include "tests/tools/cli_runner.h"

namespace fs = std::filesystem;

namespace {

using voxgrasp::test::CliResult;
using voxgrasp::test::run_shell;
using voxgrasp::test::run_voxgrasp;

// As tests/train/test_data_parallel.cpp: only the order of float sums differs.
constexpr double kSumOrder = 1e-5;

// How often `needle` occurs in `text`.
std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

class TrainMpi : public voxgrasp::test::TempFolderTest {
 protected:
  TrainMpi() : TempFolderTest("vg_train_mpi") {}

  void SetUp() override {
    TempFolderTest::SetUp();
    voxgrasp::test::write_toy_reconstruction(path("rec.h5"), 8, 3, 1);
    voxgrasp::test::write_toy_grasps(path("grasps.h5"), 8, 30, 2);
  }

  // `train MODEL` with the small config on the toy data, `epochs` epochs, 1 thread per process.
  std::string args(const std::string& model, const std::string& out, int epochs) const {
    std::string a = "train -q --config configs/train/small/" + model + ".yaml --out " + out + " --set threads=1" +
                    " --set data=" + (model == "autoencoder" ? path("rec.h5") : path("grasps.h5")) +
                    " --set epochs=" + std::to_string(epochs);
    if (model == "classifier" || model == "mdn") a += " --set encoder=" + path("encoder/autoencoder.h5");
    return a;
  }
  void train_encoder() {
    const CliResult r = run_voxgrasp(args("autoencoder", path("encoder"), 1));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
};

#ifdef VOXGRASP_MPIEXEC
using voxgrasp::test::mpirun_voxgrasp;

TEST_F(TrainMpi, TwoRanksTrainTheModelOfOneProcess) {
  train_encoder();
  for (const auto& [model, epochs] : {std::pair<std::string, int>{"autoencoder", 2}, {"classifier", 4}, {"mdn", 4}}) {
    const CliResult one = run_voxgrasp(args(model, path("one"), epochs));
    ASSERT_EQ(one.exit_code, 0) << one.output;
    const CliResult two = run_shell(mpirun_voxgrasp(2) + args(model, path("two"), epochs) + " --mpi");
    ASSERT_EQ(two.exit_code, 0) << two.output;
    // Rank 0 alone prints (its epoch lines and the summary).
    for (const std::string line : {model + " epoch 1/", model + ": completed after"})
      EXPECT_EQ(count(two.output, line), 1u) << "'" << line << "' once:\n" << two.output;
    double diff = 0.0;
    EXPECT_TRUE(
        voxgrasp::test::close_tensors(path("one/" + model + ".h5"), path("two/" + model + ".h5"), kSumOrder, &diff));
    std::cout << model << ": mpirun -np 2 against one process, largest relative difference " << diff << "\n";
    std::ifstream log(path("two/" + model + "/log.txt"));
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("2 replicas"), std::string::npos) << text;
  }
}

// A rank killed (SIGKILL) after the first epoch's checkpoint: mpirun ends the job non-zero, and
// the checkpoint resumes in one process.
TEST_F(TrainMpi, AKilledRankEndsTheJobAndItsCheckpointResumes) {
  train_encoder();
  const std::string out = path("killed");
  const std::string last = out + "/classifier/checkpoints/last.h5";
  const std::string bin = std::string(VOXGRASP_BIN_DIR) + "/voxgrasp";
  const std::string script = "(" + mpirun_voxgrasp(2) + args("classifier", out, 100000) + " --mpi > " +
                             path("mpi.log") + " 2>&1; echo $? > " + path("mpi.rc") + ") & " +
                             "for i in $(seq 600); do [ -f " + last + " ] && break; sleep 0.05; done; sleep 0.2; " +
                             "kill -KILL $(pgrep -n -f '^" + bin + " train .*--out " + out + " ') ; wait";
  const CliResult r = run_shell(script);
  std::ifstream rc_file(path("mpi.rc"));
  int rc = -1;
  rc_file >> rc;
  std::ifstream log_file(path("mpi.log"));
  const std::string log((std::istreambuf_iterator<char>(log_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(rc, 0) << r.output << log;
  ASSERT_TRUE(fs::exists(last)) << log;
  // The checkpoint says where it stopped; one process resumes it to one epoch further.
  voxgrasp::CheckpointInfo info;
  voxgrasp::load_tensors<float>(last, "", &info);
  const std::size_t at = info.config_yaml.find("epoch: ");
  ASSERT_NE(at, std::string::npos) << info.config_yaml;
  const int epoch = std::stoi(info.config_yaml.substr(at + 7));
  const CliResult resumed = run_voxgrasp(args("classifier", out, epoch + 1) + " --resume");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_TRUE(fs::exists(out + "/classifier.h5"));
}

// Rank 1 reads a config key that does not exist (an MPMD launch gives the ranks different
// arguments): one error line naming rank 1, a non-zero exit, nothing written.
TEST_F(TrainMpi, ABadConfigOnOneRankEndsTheJobWithOneError) {
  const std::string launcher = mpirun_voxgrasp(1);
  const std::string good = args("autoencoder", path("m"), 1) + " --mpi";
  const CliResult r = run_shell(launcher + good + " : -np 1 " + std::string(VOXGRASP_BIN_DIR) + "/voxgrasp " + good +
                                " --set no_such_key=1");
  EXPECT_NE(r.exit_code, 0) << r.output;
  const std::string needle = "voxgrasp: error: rank 1 of 2: ";
  EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no_such_key"), std::string::npos) << r.output;
  EXPECT_EQ(count(r.output, "voxgrasp: error"), 1u) << r.output;
  EXPECT_FALSE(fs::exists(path("m/autoencoder/config.yaml"))) << "nothing written";
}

TEST_F(TrainMpi, LaunchWithoutTheFlagIsRefused) {
  const CliResult r = run_shell(mpirun_voxgrasp(2) + args("autoencoder", path("m"), 1));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("started by an MPI launcher with 2 processes (OMPI_COMM_WORLD_SIZE) but without --mpi"),
            std::string::npos)
      << r.output;
}
#else
TEST_F(TrainMpi, MpiNotBuiltInIsSaid) {
  const CliResult r = run_voxgrasp(args("autoencoder", path("m"), 1) + " --mpi");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--mpi: MPI is not built in"), std::string::npos) << r.output;
}

TEST_F(TrainMpi, TwoRanksTrainTheModelOfOneProcess) {
  GTEST_SKIP() << "MPI is not built in: mpirun -np 2 train not tested (install libopenmpi-dev and reconfigure)";
}
#endif

}  // namespace
