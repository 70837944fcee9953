// Runs the real `voxgrasp` binary for CLI smoke tests: from the source root (so configs/...
// paths resolve), stdout and stderr captured together.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace voxgrasp::test {

struct CliResult {
  int exit_code;       // -1 when the process did not exit normally
  std::string output;  // stdout and stderr together
};

inline CliResult run_voxgrasp(const std::string& args) {
  const std::string cmd =
      "cd " + std::string(VOXGRASP_SOURCE_DIR) + " && " + std::string(VOXGRASP_BIN_DIR) + "/voxgrasp " + args + " 2>&1";
  CliResult r{-1, ""};
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace voxgrasp::test
