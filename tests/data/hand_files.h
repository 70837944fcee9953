// The shipped hand's files (configs/hands/) and reading them whole, for the hand-model tests.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace voxgrasp::test {

inline const std::string kHandYaml = std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml";
inline const std::string kUrdf = std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro_right.urdf";

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace voxgrasp::test
