// Fuzzes the YAML config with --set overrides (tools/config.h). The input is a YAML file,
// optionally followed by a line "#--set" and one KEY=VALUE override per line (the marker is a YAML
// comment, so every seed is still the file it came from). The keys of the overrides are then read
// with each value type, and the unknown-key check and both dumps run. voxgrasp::Error is the
// expected rejection; anything else escaping, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/fuzz/fuzz_input.h"
#include "tools/config.h"

using voxgrasp::tools::Config;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string marker = "\n#--set\n";
  const size_t at = text.find(marker);
  std::vector<std::string> overrides, keys{"views", "noise.axial_sigma"};
  if (at != std::string::npos) {
    size_t begin = at + marker.size();
    while (begin <= text.size()) {
      size_t end = text.find('\n', begin);
      if (end == std::string::npos) end = text.size();
      const std::string line = text.substr(begin, end - begin);
      if (!line.empty()) {
        overrides.push_back(line);
        keys.push_back(line.substr(0, line.find('=')));
      }
      begin = end + 1;
    }
  }
  const std::string path = voxgrasp::fuzz::write_temp_file(data, at == std::string::npos ? size : at, ".yaml");
  voxgrasp::fuzz::expect_only_errors([&] {
    Config cfg = Config::load(path, overrides);
    for (const std::string& key : keys) {
      voxgrasp::fuzz::expect_only_errors([&] { cfg.has(key); });
      voxgrasp::fuzz::expect_only_errors([&] { cfg.get<int>(key, 0); });
      voxgrasp::fuzz::expect_only_errors([&] { cfg.get<double>(key, 0.0); });
      voxgrasp::fuzz::expect_only_errors([&] { cfg.get<std::string>(key, ""); });
      voxgrasp::fuzz::expect_only_errors([&] { cfg.get<std::vector<double>>(key, {}); });
      voxgrasp::fuzz::expect_only_errors([&] { cfg.node(key); });
      voxgrasp::fuzz::expect_only_errors([&] {
        if (cfg.has(key)) cfg.get_config_path(key, "");
      });
    }
    voxgrasp::fuzz::expect_only_errors([&] { cfg.check_all_used(); });
    cfg.dump();
    cfg.dump_effective();
  });
  return 0;
}
