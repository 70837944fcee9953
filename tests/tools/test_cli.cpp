// CLI smoke tests: run the real `voxgrasp` binary and check its output and exit codes.
#include <gtest/gtest.h>

#include "tests/tools/cli_runner.h"

#include <array>
#include <cstdio>
#include <string>

namespace {

using RunResult = voxgrasp::test::CliResult;
RunResult run(const std::string& args) { return voxgrasp::test::run_voxgrasp(args); }

TEST(Cli, VersionPrintsProjectVersion) {
  RunResult r = run("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("voxgrasp 0."), std::string::npos) << r.output;
}

TEST(Cli, HelpListsSubcommands) {
  RunResult r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("info"), std::string::npos) << r.output;
}

TEST(Cli, UnknownSubcommandFails) {
  RunResult r = run("no-such-command");
  EXPECT_NE(r.exit_code, 0);
}

TEST(Cli, InfoReportsThreads) {
  RunResult r = run("info");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("threads"), std::string::npos) << r.output;
}

}  // namespace
