// Shipped files under the install's share folder or the source tree; see shipped_files.h.
#include "tools/shipped_files.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "core/error.h"

namespace voxgrasp::tools {
namespace {

namespace fs = std::filesystem;

std::mutex roots_mutex;
bool roots_set = false;
std::vector<std::string> first_roots;  // replaced by set_shipped_roots

std::vector<std::string> default_first_roots() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return {(exe.parent_path().parent_path() / "share" / "voxgrasp").lexically_normal().string()};
}

}  // namespace

std::vector<std::string> shipped_roots() {
  std::lock_guard<std::mutex> lock(roots_mutex);
  std::vector<std::string> roots = roots_set ? first_roots : default_first_roots();
  // VOXGRASP_NO_SOURCE_TREE=1: installed files only (the install test, so that a file the install
  // rules forgot is not found in the checkout).
  const char* no_source = std::getenv("VOXGRASP_NO_SOURCE_TREE");
  if (!(no_source && std::string(no_source) == "1")) roots.push_back(VOXGRASP_SOURCE_DIR);
  return roots;
}

void set_shipped_roots(const std::vector<std::string>& roots) {
  std::lock_guard<std::mutex> lock(roots_mutex);
  first_roots = roots;
  roots_set = true;
}

std::string shipped_file(const std::string& relative) {
  const std::vector<std::string> roots = shipped_roots();
  std::ostringstream looked;
  for (size_t i = 0; i < roots.size(); ++i) {
    const fs::path p = fs::path(roots[i]) / relative;
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
    looked << (i ? ", " : "") << roots[i];
  }
  VG_FAIL("shipped file " << relative << " not found (looked in " << looked.str() << ")");
}

std::string shipped_hand(const std::string& name) {
  std::vector<std::string> names;
  for (const std::string& root : shipped_roots()) {
    const fs::path hands = fs::path(root) / "configs" / "hands";
    std::error_code ec;
    if (!fs::is_directory(hands, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(hands, ec))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      std::string n;
      try {
        const YAML::Node root_node = YAML::LoadFile(f.string());
        if (root_node["name"]) n = root_node["name"].as<std::string>();
      } catch (const YAML::Exception&) {
        continue;
      }
      if (n == name) return f.lexically_normal().string();
      if (!n.empty() && std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    }
  }
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  VG_FAIL("hand '" << name << "' is not a shipped hand (shipped: " << (known.empty() ? "none found" : known)
                   << "); give the path of a hand YAML instead");
}

}  // namespace voxgrasp::tools
