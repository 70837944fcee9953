// YAML configuration at the edge of the program. A Config is one YAML file (plus `--set KEY=VALUE`
// overrides), read strictly: every key that is read is marked, and check_all_used() rejects the
// keys nobody read, naming them, so a typo never passes silently. Wrong types name the key too.
//
//   Config cfg = Config::load("configs/datagen/reconstruction.yaml", {"views=4"});
//   int views = cfg.get<int>("views", 10);
//   double sigma = cfg.get<double>("noise.axial_sigma", 0.0015);
//   if (finish_config(args, cfg)) return;   // unknown keys → error; --print-config → print, stop
//
// Paths in a config. A key naming another config or hand file (`hand`, `simulator_config`, ...) is
// read with get_config_path: a relative path written in the YAML file resolves against that
// file's own folder, one given with --set against the current folder (the user typed it), and an
// absent key means a shipped file (tools/shipped_files.h). Keys naming the job's data and
// outputs (`out`, `data`, `encoder`, `models`, `objects.meshes`) are plain strings and resolve
// against the current folder, like the paths typed on the command line (README "The command line").
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "core/error.h"

namespace CLI {
class App;
}

namespace voxgrasp::tools {

template <typename T>
struct ConfigTypeName {
  static const char* name() { return "value of the right type"; }
};
// clang-format off
template <> struct ConfigTypeName<bool> { static const char* name() { return "boolean (true/false)"; } };
template <> struct ConfigTypeName<int> { static const char* name() { return "integer"; } };
template <> struct ConfigTypeName<long> { static const char* name() { return "integer"; } };
template <> struct ConfigTypeName<long long> { static const char* name() { return "integer"; } };
template <> struct ConfigTypeName<unsigned long> { static const char* name() { return "non-negative integer"; } };
template <> struct ConfigTypeName<float> { static const char* name() { return "number"; } };
template <> struct ConfigTypeName<double> { static const char* name() { return "number"; } };
template <> struct ConfigTypeName<std::string> { static const char* name() { return "string"; } };
template <> struct ConfigTypeName<std::vector<double>> { static const char* name() { return "list of numbers"; } };
template <> struct ConfigTypeName<std::vector<int>> { static const char* name() { return "list of integers"; } };
template <> struct ConfigTypeName<std::vector<std::string>> { static const char* name() { return "list of strings"; } };
// clang-format on

class Config {
 public:
  Config() : root_(YAML::NodeType::Map) {}
  // Loads `path` (empty: an empty config, defaults everywhere) and applies overrides
  // "a.b=value" (value parsed as YAML: 3, 1e-4, true, [1, 2], text). Throws naming the file.
  static Config load(const std::string& path, const std::vector<std::string>& overrides = {});
  static Config from_yaml_text(const std::string& text, const std::string& source = "<text>");

  void apply_override(const std::string& assignment);

  bool has(const std::string& key) const;
  // The value at dotted `key`, or `fallback` when absent. Throws naming key and type on mismatch.
  template <typename T>
  T get(const std::string& key, const T& fallback) {
    YAML::Node n = lookup(key);
    mark_used(key);
    T value = (!n || n.IsNull()) ? fallback : convert<T>(n, key);
    set_path(effective_, key, YAML::Node(value));
    return value;
  }
  template <typename T>
  T require(const std::string& key) {
    YAML::Node n = lookup(key);
    mark_used(key);
    VG_CHECK(n && !n.IsNull(), source_ << ": missing required key '" << key << "'");
    T value = convert<T>(n, key);
    set_path(effective_, key, YAML::Node(value));
    return value;
  }
  // A path naming another config or hand file (see the top of this file): the value resolved
  // against the YAML's folder (from the file) or as typed (from --set); absent or empty:
  // shipped_file(`shipped`). The resolved path is what --print-config shows.
  std::string get_config_path(const std::string& key, const std::string& shipped);
  // The sub-tree at `key` (marks all of it as used). Null node when absent.
  YAML::Node node(const std::string& key);
  // Throws "config F: unknown key 'a.c' (known keys under 'a': b, d)" for keys nobody read.
  void check_all_used() const;
  // The merged YAML (file + overrides), as given.
  std::string dump() const;
  // Every key read so far with the value in force (defaults included): what --print-config shows
  // and what jobs record in their outputs.
  std::string dump_effective() const;
  const std::string& source() const { return source_; }

 private:
  YAML::Node lookup(const std::string& key) const;
  static void set_path(YAML::Node root, const std::string& key, const YAML::Node& value);
  void mark_used(const std::string& key) { used_.insert(key); }
  bool from_override(const std::string& key) const;
  template <typename T>
  T convert(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      std::string shown = n.IsScalar() ? n.Scalar() : std::string("a ") + (n.IsMap() ? "map" : "list");
      VG_FAIL(source_ << ": key '" << key << "' must be a " << ConfigTypeName<T>::name() << " (got '" << shown << "')");
    }
  }

  YAML::Node root_;
  YAML::Node effective_{YAML::NodeType::Map};
  std::string source_ = "config";
  std::string folder_;  // the YAML file's folder ("" without a file: the current folder)
  std::set<std::string> used_;
  std::set<std::string> overridden_;  // keys set by --set
};

// The config-related flags every job subcommand takes. Without --config, `shipped_default` (a
// shipped file, tools/shipped_files.h) is read when given.
struct ConfigArgs {
  std::string path;
  std::string shipped_default;
  std::vector<std::string> overrides;
  bool print_config = false;
};
void add_config_options(CLI::App* cmd, ConfigArgs* args, const std::string& shipped_default = "");
Config load_config(const ConfigArgs& args);
// `given` when not empty, else the shipped file `shipped` (the defaults of --hand and the like).
std::string given_or_shipped(const std::string& given, const std::string& shipped);
// After the subcommand has read its Options from `config`: rejects unknown keys, and with
// --print-config prints the effective config and returns true (the caller then stops).
bool finish_config(const ConfigArgs& args, const Config& config);

}  // namespace voxgrasp::tools
