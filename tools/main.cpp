// voxgrasp: the command line. main() only wires the subcommands and turns errors into one line
// and a non-zero exit.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "core/version.h"
#include "tools/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"voxgrasp: multi-fingered grasp planning by MAP inference in learned networks"};
  app.set_version_flag("--version", std::string("voxgrasp ") + voxgrasp::version());
  app.require_subcommand(1);
  voxgrasp::tools::setup_info(app);
  voxgrasp::tools::setup_datagen(app);
  voxgrasp::tools::setup_render(app);
  voxgrasp::tools::setup_simulate(app);
  voxgrasp::tools::setup_train(app);
  voxgrasp::tools::setup_evaluate(app);
  voxgrasp::tools::setup_plan(app);
  voxgrasp::tools::setup_benchmark(app);
  voxgrasp::tools::setup_agreement(app);
  voxgrasp::tools::setup_upgrade_h5(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxgrasp: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
