// SIGKILL at random moments, then resume: `datagen grasps`, `datagen reconstruction` and `train`
// (each model) are killed with SIGKILL after seeded random delays, restarted (datagen resumes by
// default, train with --resume once a checkpoint exists) until one run completes, and the final
// file is compared dataset by dataset, bit for bit, with an uninterrupted run's: no record lost,
// none duplicated. VOXGRASP_KILLS sets the kills per job (3 in ctest; scripts/kill_resume.sh runs
// 20). Also a full disk (a file size limit): one clear error, and the records written before it
// still readable.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <thread>

#include "../train/toy_data.h"
#include "data/io/grasp_dataset.h"
#include "tests/plan/random_models.h"
#include "tests/tools/cli_runner.h"
#include "tests/tools/hdf5_contents.h"

namespace fs = std::filesystem;

namespace {

using voxgrasp::test::expect_same_datasets;
using voxgrasp::test::run_voxgrasp;

int kills_per_job() {
  const char* env = std::getenv("VOXGRASP_KILLS");
  return env ? std::max(1, std::atoi(env)) : 3;
}

// Starts `voxgrasp args` from the source root, its output into `log`. With max_file_bytes > 0 no
// file can grow past that size (RLIMIT_FSIZE, SIGXFSZ ignored: writes fail with EFBIG, as on a
// full disk).
pid_t spawn(const std::string& args, const std::string& log, rlim_t max_file_bytes = 0) {
  const std::string cmd = "cd " + std::string(VOXGRASP_SOURCE_DIR) + " && exec " + std::string(VOXGRASP_BIN_DIR) +
                          "/voxgrasp " + args + " > " + log + " 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // no orphan when the test itself is killed (a ctest timeout)
    if (max_file_bytes > 0) {
      signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{max_file_bytes, max_file_bytes};
      setrlimit(RLIMIT_FSIZE, &limit);
    }
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// What a killed-and-resumed job did.
struct KillRun {
  int kills = 0;                     // SIGKILLs that hit a running process
  int kills_after_file_created = 0;  // of those, with the output file present
  int exit_code = -1;                // of the run that completed
  std::string output;                // of that run
};

class KillResume : public voxgrasp::test::TempFolderTest {
 protected:
  KillResume() : TempFolderTest("vg_kill") {}

  // Runs `first_args` (then `resume_args` after each kill; `can_resume` false: `first_args` again)
  // until a run exits by itself, killing at most `max_kills` runs. The delays are uniform in
  // [0, 1.2 · `seconds`] (the uninterrupted run's time), seeded; every other run is killed a
  // tenth of such a delay after `watched_file_` exists.
  KillRun run_with_kills(
      const std::string& first_args, const std::string& resume_args, double seconds, unsigned seed, int max_kills,
      const std::function<bool()>& can_resume = [] { return true; }) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> delay(0.0, 1.2 * seconds);
    KillRun r;
    bool started = false;
    const std::string log = path("run.log");
    for (int attempt = 0; attempt < 200; ++attempt) {
      const bool resume = started && can_resume();
      const pid_t pid = spawn(resume ? resume_args : first_args, log);
      started = true;
      int status = 0;
      bool killed = false;
      if (r.kills < max_kills) {
        // Every other kill waits for the watched file first (the output, a checkpoint), so that
        // resuming from it is exercised and not only a fresh start.
        bool exited = false;
        const bool armed = attempt % 2 == 1 && !watched_file_.empty();
        if (armed)
          while (!fs::exists(watched_file_) && !(exited = waitpid(pid, &status, WNOHANG) == pid))
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        // Armed, the rest of the run may be short: a tenth of the delay.
        const double wait = armed ? 0.1 * delay(rng) : delay(rng);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait);
        while (!exited && std::chrono::steady_clock::now() < deadline) {
          if ((exited = waitpid(pid, &status, WNOHANG) == pid)) break;
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        if (!exited) {
          kill(pid, SIGKILL);
          waitpid(pid, &status, 0);
          killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
        }
      } else {
        waitpid(pid, &status, 0);
      }
      if (killed) {
        ++r.kills;
        if (!watched_file_.empty() && fs::exists(watched_file_)) ++r.kills_after_file_created;
        continue;
      }
      // Exited by itself (finished, or failed): that run's result is the job's.
      r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      r.output = read_text(log);
      return r;
    }
    ADD_FAILURE() << "no run completed";
    return r;
  }

  // The uninterrupted run: its time in seconds.
  double timed_run(const std::string& args) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_voxgrasp(args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.output;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Kills the datagen job `kind` with `extra` settings a few times, resumes it, and compares.
  void datagen_job(const std::string& kind, const std::string& extra, unsigned seed) {
    const std::string args = "datagen " + kind + " " + extra + " --out ";
    const double seconds = timed_run(args + path("whole.h5"));
    int total_kills = 0, with_file = 0, rounds = 0;
    for (; total_kills < kills_per_job() && rounds < 4 * kills_per_job(); ++rounds) {
      const std::string out = path("killed_" + std::to_string(rounds) + ".h5");
      watched_file_ = out;
      const KillRun r = run_with_kills(args + out, args + out, seconds, seed + rounds, kills_per_job() - total_kills);
      ASSERT_EQ(r.exit_code, 0) << r.output;
      total_kills += r.kills;
      with_file += r.kills_after_file_created;
      expect_same_datasets(path("whole.h5"), out);
      if (HasFailure()) return;
    }
    EXPECT_GE(total_kills, kills_per_job());
    EXPECT_GE(with_file, 1) << "a kill with the output present, so that resuming it is tested";
    std::cout << "datagen " << kind << ": " << total_kills << " kills (" << with_file
              << " with the output file present) in " << rounds << " resumed runs, uninterrupted run " << seconds
              << " s: every dataset equal\n";
  }

  std::string watched_file_;  // the output whose existence run_with_kills notes at each kill
};

const std::string kGrasps = "--set objects.primitives=3 --set views_per_object=2";
const std::string kRecon = "--set objects.primitives=3 --set views_per_object=3";

TEST_F(KillResume, DatagenGraspsEqualsAnUninterruptedRun) { datagen_job("grasps", kGrasps, 11); }

// With proposals planned on a models folder (random weights): the planned rows resume exactly too.
TEST_F(KillResume, DatagenGraspsWithProposalsEqualsAnUninterruptedRun) {
  voxgrasp::test::write_random_plan_models(path("models"));
  datagen_job(
      "grasps",
      kGrasps + " --set proposals.models=" + path("models") + " --set proposals.per_view=4 --set proposals.objects=all",
      13);
}

TEST_F(KillResume, DatagenReconstructionEqualsAnUninterruptedRun) { datagen_job("reconstruction", kRecon, 23); }

// A full disk in the middle of `datagen grasps`: one clear error naming the file, a non-zero exit,
// the file's datasets as they were before the failed write, and a resumed run (with space again)
// equal to an uninterrupted one. The disk "fills" after the first 3 views: a file size limit just
// above the file's size then.
TEST_F(KillResume, DatagenGraspsOnAFullDisk) {
  const std::string args = "datagen grasps " + kGrasps + " --out ";
  timed_run(args + path("whole.h5"));
  const std::string out = path("full.h5");
  auto r = run_voxgrasp(args + out + " --max-items 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  fs::copy_file(out, path("before.h5"));
  // Above the meshes the job writes again as well (primitives/), so that the grasps file meets it.
  std::uintmax_t largest = fs::file_size(out);
  for (const auto& e : fs::recursive_directory_iterator(path("primitives")))
    if (e.is_regular_file()) largest = std::max(largest, e.file_size());
  const auto limit = static_cast<rlim_t>(largest + 4096);
  const pid_t pid = spawn(args + out, path("full.log"), limit);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string log = read_text(path("full.log"));
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 1) << log;
  EXPECT_NE(log.find("voxgrasp: error: " + out + ": no room for "), std::string::npos) << log;
  EXPECT_EQ(log.find("voxgrasp: error"), log.rfind("voxgrasp: error")) << "one error line:\n" << log;
  EXPECT_EQ(std::count(log.begin() + static_cast<long>(log.find("voxgrasp: error")), log.end(), '\n'), 1) << log;
  // The file as it was before the failed write: the same datasets, whole scenes of the
  // uninterrupted run.
  expect_same_datasets(path("before.h5"), out);
  const voxgrasp::GraspSet part = voxgrasp::read_grasp_set(out), all = voxgrasp::read_grasp_set(path("whole.h5"));
  EXPECT_GT(part.rows, 0);
  EXPECT_LT(part.rows, all.rows);
  for (std::int64_t i = 0; i < part.rows && i < all.rows; ++i) ASSERT_EQ(part.scene[i], all.scene[i]) << i;
  // With space again the job resumes and ends equal to the uninterrupted run.
  r = run_voxgrasp(args + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_datasets(path("whole.h5"), out);
  std::cout << "full disk at " << limit << " bytes: " << part.rows << " of " << all.rows
            << " rows kept as they were, then resumed to equality\n";
}

// `voxgrasp train MODEL` on toy data (tests/train/toy_data.h), small config, `epochs` epochs:
// killed, resumed with --resume once checkpoints/last.h5 exists (started afresh before that), and
// the final model file compared with an uninterrupted run's. The GMM's EM fit keeps no checkpoint:
// a kill restarts it.
class KillResumeTrain : public KillResume {
 protected:
  void SetUp() override {
    KillResume::SetUp();
    voxgrasp::test::write_toy_reconstruction(path("rec.h5"), 8, 3, 1);
    voxgrasp::test::write_toy_grasps(path("grasps.h5"), 8, 30, 2);
    // The encoder the classifier and the MDN take.
    const auto r = run_voxgrasp(args("autoencoder", path("encoder"), 2));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  std::string args(const std::string& model, const std::string& out, int epochs) const {
    std::string a = "train -q --config configs/train/small/" + model + ".yaml --out " + out +
                    " --set data=" + (model == "autoencoder" ? path("rec.h5") : path("grasps.h5"));
    if (model != "gmm") a += " --set epochs=" + std::to_string(epochs);
    if (model == "classifier" || model == "mdn") a += " --set encoder=" + path("encoder/autoencoder.h5");
    return a;
  }
  void train_job(const std::string& model, int epochs, unsigned seed) {
    const double seconds = timed_run(args(model, path("whole"), epochs));
    int total_kills = 0, with_checkpoint = 0, rounds = 0;
    for (; total_kills < kills_per_job() && rounds < 4 * kills_per_job(); ++rounds) {
      const std::string out = path("killed_" + std::to_string(rounds));
      const fs::path last = fs::path(out) / model / "checkpoints" / "last.h5";
      watched_file_ = last.string();
      const KillRun r = run_with_kills(args(model, out, epochs), args(model, out, epochs) + " --resume", seconds,
                                       seed + rounds, kills_per_job() - total_kills, [&] { return fs::exists(last); });
      ASSERT_EQ(r.exit_code, 0) << r.output;
      total_kills += r.kills;
      with_checkpoint += r.kills_after_file_created;
      expect_same_datasets(path("whole/" + model + ".h5"), out + "/" + model + ".h5");
      if (HasFailure()) return;
    }
    EXPECT_GE(total_kills, kills_per_job());
    if (model != "gmm")  // the GMM's fit keeps no checkpoint
      EXPECT_GE(with_checkpoint, 1) << "a kill with a checkpoint present, so that --resume is tested";
    std::cout << "train " << model << ": " << total_kills << " kills (" << with_checkpoint
              << " with a checkpoint present) in " << rounds << " resumed runs, uninterrupted run " << seconds
              << " s: every dataset equal\n";
  }
};

TEST_F(KillResumeTrain, AutoencoderEqualsAnUninterruptedRun) { train_job("autoencoder", 3, 31); }
TEST_F(KillResumeTrain, ClassifierEqualsAnUninterruptedRun) { train_job("classifier", 20, 37); }
TEST_F(KillResumeTrain, MdnEqualsAnUninterruptedRun) { train_job("mdn", 20, 41); }
TEST_F(KillResumeTrain, GmmEqualsAnUninterruptedRun) { train_job("gmm", 0, 43); }

}  // namespace
