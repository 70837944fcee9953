// `voxgrasp train`: trains one model chosen by its YAML config (`model: autoencoder | classifier |
// mdn | gmm`) and writes the run folder and the final model out/<model>.h5 (train/run_folder.h).
//
//   voxgrasp train --config configs/train/small/autoencoder.yaml [--set epochs=5]...
//                  [--print-config] [--resume] [--out DIR]
//   mpirun -np 2 voxgrasp train --config ... --mpi     data-parallel (train/train_loop.h)
//
// SIGINT (Ctrl-C) stops at the next batch boundary, saves checkpoints/last.h5 and exits with
// status 130 and "interrupted; resume with --resume". A kill loses at most the current epoch.
#include <omp.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "core/error.h"
#include "tools/commands.h"
#include "tools/config.h"
#include "tools/mpi_world.h"
#include "tools/train_settings.h"
#include "train/train_job.h"

namespace voxgrasp::tools {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_sigint(int) { g_stop.store(true); }

struct TrainArgs {
  ConfigArgs config;
  bool resume = false;
  std::string out;
  bool quiet = false;
  bool mpi = false;
};

// Reads the job from the config and sets the threads; false when it only printed the config.
// Under MPI (replicas) `threads: 0` means this machine's cores shared among its ranks.
bool read_job(const TrainArgs& args, const Replicas* replicas, TrainJob* job) {
  const ConfigArgs& cargs = args.config;
  VG_CHECK(!cargs.path.empty(), "train: --config FILE.yaml is required (see configs/train/)");
  Config cfg = load_config(cargs);
  *job = read_train_job(cfg);
  if (!args.out.empty()) job->out = args.out;
  int threads = cfg.get<int>("threads", 0);
  VG_CHECK(threads >= 0, cfg.source() << ": key 'threads' must be >= 0 (0: all cores)");
  ConfigArgs checked = cargs;  // under MPI only rank 0 prints the config
  if (replicas && replicas->rank() != 0) checked.print_config = false;
  if (finish_config(checked, cfg) || cargs.print_config) return false;
  job->config_yaml = cfg.dump_effective();
  job->loop.progress = !args.quiet;
  if (threads == 0 && replicas) threads = std::max(1, omp_get_num_procs() / launcher_local_size());
  if (threads > 0) omp_set_num_threads(threads);
  return true;
}

// Runs the job with SIGINT stopping it at a batch boundary; rank 0 (or the only process) prints
// the summary. Returns the exit status: 0, or 130 when interrupted.
int train_with_sigint(const TrainJob& job, bool resume, const Replicas* replicas) {
  g_stop.store(false);
  auto old = std::signal(SIGINT, on_sigint);
  TrainJobSummary s;
  try {
    s = run_train_job(job, resume, &g_stop, replicas);
  } catch (...) {
    std::signal(SIGINT, old);
    throw;
  }
  std::signal(SIGINT, old);
  if (replicas && replicas->rank() != 0) return s.interrupted ? 130 : 0;
  std::printf("%s\n", s.message.c_str());
  std::fflush(stdout);
  if (s.interrupted) {
    std::fprintf(stderr, "voxgrasp: interrupted; resume with --resume\n");
    return 130;
  }
  return 0;
}

// `train --mpi`: every rank runs the job as a data-parallel replica. A failure every rank meets
// (a bad config, a NaN loss, rank 0's full disk) ends them all with one line from the lowest
// failing rank; a failure on one rank in the middle of a batch aborts the job (MPI_Abort).
int train_mpi(const TrainArgs& args) {
  MpiSession mpi;
  MpiReplicas replicas(mpi);
  try {
    TrainJob job;
    bool run = false;
    std::string error;
    try {
      run = read_job(args, &replicas, &job);
    } catch (const std::exception& e) {
      error = e.what();
    }
    replicas.agree(error);
    if (!run) return 0;
    return train_with_sigint(job, args.resume, &replicas);
  } catch (const ReplicaFailure& e) {
    if (!e.quiet()) std::fprintf(stderr, "voxgrasp: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxgrasp: error: rank %d of %d: %s (ending every rank)\n", mpi.rank(), mpi.size(), e.what());
    std::fflush(stderr);
    mpi.abort(1);
  }
}

void run_train(const TrainArgs& args) {
  int status = 0;
  if (args.mpi) {
    status = train_mpi(args);  // MPI is finalised when this returns
  } else {
    std::string launcher;
    const int launched = launcher_world_size(&launcher);
    VG_CHECK(launched == 1, "train: started by an MPI launcher with "
                                << launched << " processes (" << launcher
                                << ") but without --mpi: each would train the whole model into the same run "
                                   "folder; add --mpi"
                                << (mpi_built_in() ? "" : " (MPI is not built in)"));
    TrainJob job;
    if (!read_job(args, nullptr, &job)) return;
    status = train_with_sigint(job, args.resume, nullptr);
  }
  if (status != 0) {
    std::fflush(stdout);
    std::exit(status);
  }
}

}  // namespace

void setup_train(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand("train", "Train the autoencoder, classifier, MDN or GMM from a YAML config");
  add_config_options(cmd, &args->config);
  cmd->add_flag("--resume", args->resume, "Continue from <out>/<model>/checkpoints/last.h5");
  cmd->add_option("--out", args->out, "Models folder (overrides config `out`)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress bar");
  cmd->add_flag("--mpi", args->mpi,
                "Under mpirun/srun: data-parallel training, each rank a slice of every batch; rank 0 writes");
  cmd->callback([args]() { run_train(*args); });
}

}  // namespace voxgrasp::tools
