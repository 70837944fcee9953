// `voxgrasp train`: trains one model chosen by its YAML config (`model: autoencoder | classifier |
// mdn | gmm`) and writes the run folder and the final model out/<model>.h5 (train/run_folder.h).
//
//   voxgrasp train --config configs/train/small/autoencoder.yaml [--set epochs=5]...
//                  [--print-config] [--resume] [--out DIR]
//
// SIGINT (Ctrl-C) stops at the next batch boundary, saves checkpoints/last.h5 and exits with
// status 130 and "interrupted; resume with --resume". A kill loses at most the current epoch.
#include <omp.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "core/error.h"
#include "tools/commands.h"
#include "tools/config.h"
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
};

void run_train(const TrainArgs& args) {
  const ConfigArgs& cargs = args.config;
  VG_CHECK(!cargs.path.empty(), "train: --config FILE.yaml is required (see configs/train/)");
  Config cfg = load_config(cargs);
  TrainJob job = read_train_job(cfg);
  if (!args.out.empty()) job.out = args.out;
  const int threads = cfg.get<int>("threads", 0);
  VG_CHECK(threads >= 0, cfg.source() << ": key 'threads' must be >= 0 (0: all cores)");
  if (finish_config(cargs, cfg)) return;
  job.config_yaml = cfg.dump_effective();
  job.loop.progress = !args.quiet;
  if (threads > 0) omp_set_num_threads(threads);

  g_stop.store(false);
  auto old = std::signal(SIGINT, on_sigint);
  TrainJobSummary s;
  try {
    s = run_train_job(job, args.resume, &g_stop);
  } catch (...) {
    std::signal(SIGINT, old);
    throw;
  }
  std::signal(SIGINT, old);
  std::printf("%s\n", s.message.c_str());
  if (s.interrupted) {
    std::fprintf(stderr, "voxgrasp: interrupted; resume with --resume\n");
    std::fflush(stdout);
    std::exit(130);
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
  cmd->callback([args]() { run_train(*args); });
}

}  // namespace voxgrasp::tools
