// What the fuzz harnesses share: the loaders of files get the fuzzer's bytes through one temporary
// file per process (reused by every input), named with the suffix the loader may look at.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/error.h"

namespace voxgrasp::fuzz {

// Writes `size` bytes to <temp folder>/voxgrasp_fuzz_<pid><suffix> (one file per suffix) and
// returns its path.
inline std::string write_temp_file(const uint8_t* data, size_t size, const std::string& suffix) {
  static const std::string prefix =
      (std::filesystem::temp_directory_path() / ("voxgrasp_fuzz_" + std::to_string(::getpid()))).string();
  const std::string path = prefix + suffix;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());  // the harness cannot go on without its file
    std::abort();
  }
  return path;
}

// Runs f; a voxgrasp::Error is the loader rejecting the input (expected). Anything else escapes
// to libFuzzer as a finding.
template <typename F>
void expect_only_errors(F&& f) {
  try {
    f();
  } catch (const voxgrasp::Error&) {
  }
}

}  // namespace voxgrasp::fuzz
