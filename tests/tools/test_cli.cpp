// CLI smoke tests: run the real `voxgrasp` binary and check its output and exit codes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

struct RunResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};

RunResult run(const std::string& args) {
  std::string cmd = std::string(VOXGRASP_BIN_DIR) + "/voxgrasp " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  RunResult r{-1, ""};
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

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
