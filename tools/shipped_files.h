// The files voxgrasp ships (configs/: job YAMLs, hands, cameras), found without a checkout. A
// shipped file is named by its path under the shipped root ("configs/hands/allegro.yaml") and
// looked up in these roots, in order:
//   1. <folder of the executable>/../share/voxgrasp   (what `cmake --install` writes)
//   2. the source tree the binary was built from     (a build folder's binaries; skipped with
//      VOXGRASP_NO_SOURCE_TREE=1, which the install test sets)
// The Python module replaces the first root by its own (tools/python/voxgrasp/__init__.py).
#pragma once

#include <string>
#include <vector>

namespace voxgrasp::tools {

// The roots searched, in order (absolute paths).
std::vector<std::string> shipped_roots();
// Replaces the roots searched before the source tree (default: the executable's share folder).
void set_shipped_roots(const std::vector<std::string>& roots);
// The absolute path of `relative` in the first root that holds it. Throws "shipped file
// configs/x.yaml not found (looked in A, B)".
std::string shipped_file(const std::string& relative);

// The hand YAML under configs/hands/ of the first root that ships a hand named `name` (its `name:`
// key, e.g. "allegro_right"). Throws naming the shipped hands.
std::string shipped_hand(const std::string& name);

}  // namespace voxgrasp::tools
