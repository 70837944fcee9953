// The one check of the keys a config section gives against the keys its reader knows, shared by
// every YAML reader (tools/config, nn/model_config, nn/optim, data/heuristic_planner) so that an
// unknown key is always an error naming it. Keys are plain strings: core needs no YAML library.
//
//   check_known_keys({"lr", "lrr"}, {"lr", "momentum"}, "optimizer sgd")
//     throws "optimizer sgd: unknown key 'lrr'"
//   check_known_keys({"lr", "lrr"}, {"lr", "momentum"}, "encoder config", "known")
//     throws "encoder config: unknown key 'lrr' (known: lr, momentum)"
//   check_known_keys({"lrr"}, {"lr"}, "hand YAML F: heuristic_planner.", "", KeyNaming::kPath)
//     throws "hand YAML F: heuristic_planner.lrr: unknown key"
//   throw_unknown_keys("config x.yaml", {"a.b", "a.c"}, "known keys under 'a'", {"d", "e"})
//     throws "config x.yaml: unknown keys 'a.b', 'a.c' (known keys under 'a': d, e)"
#pragma once

#include <set>
#include <string>
#include <vector>

namespace voxgrasp {

// How check_known_keys names the unknown key.
enum class KeyNaming {
  kQuoted,  // "<where>: unknown key 'k'"
  kPath,    // "<where><k>: unknown key", for a `where` that ends with "section."
};

// Throws Error "<where>: unknown key 'a'" (for several: "<where>: unknown keys 'a', 'b'"),
// followed by " (<known_label>: k1, k2)" when `known_label` and `known` are both non-empty.
[[noreturn]] void throw_unknown_keys(const std::string& where, const std::vector<std::string>& unknown,
                                     const std::string& known_label = "", const std::vector<std::string>& known = {});

// Throws, as above, naming the first key of `given` (in its order) that `known` lacks; with a
// `known_label` the message lists every known key in sorted order.
void check_known_keys(const std::vector<std::string>& given, const std::set<std::string>& known,
                      const std::string& where, const std::string& known_label = "",
                      KeyNaming naming = KeyNaming::kQuoted);

}  // namespace voxgrasp
