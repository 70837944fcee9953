// Each subcommand lives in tools/cmd_<name>.cpp and exposes one function that adds itself to the
// app: it parses into its own Options struct and runs from the subcommand's callback.
#pragma once

namespace CLI {
class App;
}

namespace voxgrasp::tools {

void setup_info(CLI::App& app);
void setup_datagen(CLI::App& app);
void setup_render(CLI::App& app);
void setup_simulate(CLI::App& app);
void setup_train(CLI::App& app);
void setup_evaluate(CLI::App& app);
void setup_plan(CLI::App& app);
void setup_benchmark(CLI::App& app);
void setup_agreement(CLI::App& app);
void setup_upgrade_h5(CLI::App& app);

}  // namespace voxgrasp::tools
