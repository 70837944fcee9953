// Runs the real `voxgrasp` binary for CLI smoke tests: from the source root (so configs/...
// paths resolve), stdout and stderr captured together.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace voxgrasp::test {

struct CliResult {
  int exit_code;       // -1 when the process did not exit normally
  std::string output;  // stdout and stderr together
};

// A shell command from the source root, stdout and stderr together.
inline CliResult run_shell(const std::string& command) {
  const std::string cmd = "cd " + std::string(VOXGRASP_SOURCE_DIR) + " && " + command + " 2>&1";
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

inline CliResult run_voxgrasp(const std::string& args) {
  return run_shell(std::string(VOXGRASP_BIN_DIR) + "/voxgrasp " + args);
}

#ifdef VOXGRASP_MPIEXEC
// "mpirun --oversubscribe -np N [--allow-run-as-root] .../voxgrasp ": mpirun as root needs
// --allow-run-as-root; --oversubscribe lets N ranks start on fewer cores.
inline std::string mpirun_voxgrasp(int ranks) {
  std::string cmd = std::string(VOXGRASP_MPIEXEC) + " --oversubscribe -np " + std::to_string(ranks);
  if (::geteuid() == 0) cmd += " --allow-run-as-root";
  return cmd + " " + std::string(VOXGRASP_BIN_DIR) + "/voxgrasp ";
}
#endif

// A fixture with a fresh folder per test, /tmp/<prefix>_<test>_<pid>, removed when the test
// passes (kept for a look when it fails).
class TempFolderTest : public ::testing::Test {
 protected:
  explicit TempFolderTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + "_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace voxgrasp::test
