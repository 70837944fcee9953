#include "tools/config.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/config_keys.h"
#include "tools/shipped_files.h"

namespace voxgrasp::tools {
namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string p;
  while (std::getline(ss, p, '.')) {
    VG_CHECK(!p.empty(), "config: malformed key '" << key << "'");
    parts.push_back(p);
  }
  VG_CHECK(!parts.empty(), "config: empty key");
  return parts;
}

// Leaf keys of a YAML map, dotted ("a.b.c"); lists and scalars are leaves.
void collect_leaves(const YAML::Node& n, const std::string& prefix, std::vector<std::string>* out) {
  if (n.IsMap()) {
    if (n.size() == 0 && !prefix.empty()) out->push_back(prefix);
    for (const auto& kv : n) {
      std::string k = kv.first.as<std::string>();
      collect_leaves(kv.second, prefix.empty() ? k : prefix + "." + k, out);
    }
  } else if (!prefix.empty()) {
    out->push_back(prefix);
  }
}

// A config's tree, aliases expanded, counts at most this many nodes: the shipped configs hold a few
// hundred, while a few lines of aliases that repeat each other can stand for billions.
constexpr long kMaxNodes = 100000;

void check_tree(const YAML::Node& n, const std::string& source, long* nodes) {
  VG_CHECK(++*nodes <= kMaxNodes, source << ": more than " << kMaxNodes
                                         << " values once its aliases (*name) are expanded; a config holds far fewer");
  if (n.IsSequence()) {
    for (const auto& item : n) check_tree(item, source, nodes);
  } else if (n.IsMap()) {
    for (const auto& kv : n) {
      VG_CHECK(kv.first.IsScalar(), source << ": the key at line " << kv.first.Mark().line + 1 << " is a "
                                           << (kv.first.IsMap()        ? "map"
                                               : kv.first.IsSequence() ? "list"
                                                                       : "null")
                                           << ", expected a name");
      check_tree(kv.second, source, nodes);
    }
  }
}

// Throws unless every key of the tree is a plain name and the tree is of a config's size.
void check_tree(const YAML::Node& root, const std::string& source) {
  long nodes = 0;
  check_tree(root, source, &nodes);
}

}  // namespace

void Config::set_path(YAML::Node root, const std::string& key, const YAML::Node& value) {
  auto parts = split_key(key);
  // yaml-cpp's node assignment rebinds handles, so keep a chain of handles from the root.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    VG_CHECK(next.IsMap(), "config: cannot set '" << key << "': '" << parts[i] << "' is not a map");
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

Config Config::load(const std::string& path, const std::vector<std::string>& overrides) {
  Config c;
  if (!path.empty()) {
    std::ifstream f(path);
    VG_CHECK(f.good(), "config " << path << ": cannot open file");
    c.source_ = "config " + path;
    c.folder_ = std::filesystem::path(path).parent_path().string();
    try {
      c.root_ = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      VG_FAIL("config " << path << ": not valid YAML: " << e.what());
    }
    if (c.root_.IsNull()) c.root_ = YAML::Node(YAML::NodeType::Map);
    VG_CHECK(c.root_.IsMap(), "config " << path << ": top level must be a map of keys");
    check_tree(c.root_, c.source_);
  }
  for (const auto& o : overrides) c.apply_override(o);
  return c;
}

Config Config::from_yaml_text(const std::string& text, const std::string& source) {
  Config c;
  c.source_ = source;
  try {
    c.root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    VG_FAIL(source << ": not valid YAML: " << e.what());
  }
  if (c.root_.IsNull()) c.root_ = YAML::Node(YAML::NodeType::Map);
  VG_CHECK(c.root_.IsMap(), source << ": top level must be a map of keys");
  check_tree(c.root_, source);
  return c;
}

void Config::apply_override(const std::string& assignment) {
  auto eq = assignment.find('=');
  VG_CHECK(eq != std::string::npos && eq > 0,
           "--set '" << assignment << "': expected KEY=VALUE, e.g. optimizer.lr=1e-4");
  std::string key = assignment.substr(0, eq);
  std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    VG_FAIL("--set " << key << ": value '" << text << "' is not valid YAML");
  }
  check_tree(value, "--set " + key);
  set_path(root_, key, value);
  check_tree(root_, source_);
  overridden_.insert(key);
}

bool Config::from_override(const std::string& key) const {
  // The key itself, or a map above it, was set with --set.
  for (size_t end = key.find('.');; end = key.find('.', end + 1)) {
    if (overridden_.count(key.substr(0, end))) return true;
    if (end == std::string::npos) return false;
  }
}

std::string Config::get_config_path(const std::string& key, const std::string& shipped) {
  std::string value = get<std::string>(key, "");
  namespace fs = std::filesystem;
  if (value.empty()) {
    value = shipped_file(shipped);
  } else if (fs::path(value).is_relative()) {
    // From the file: its folder's; from --set: the current folder's. Made absolute, so the
    // effective config (--print-config, OUT/config.yaml) means the same file wherever it is read.
    const fs::path base = from_override(key) ? fs::current_path() : fs::absolute(folder_);
    value = (base / value).lexically_normal().string();
  }
  set_path(effective_, key, YAML::Node(value));
  return value;
}

YAML::Node Config::lookup(const std::string& key) const {
  auto parts = split_key(key);
  YAML::Node n = YAML::Clone(root_);
  // Clone avoids yaml-cpp's operator[] inserting into a const tree; configs are small.
  for (const auto& p : parts) {
    if (!n.IsMap()) return YAML::Node();
    YAML::Node child = n[p];
    if (!child.IsDefined()) return YAML::Node();
    n = child;
  }
  return n;
}

bool Config::has(const std::string& key) const {
  YAML::Node n = lookup(key);
  return n.IsDefined() && !n.IsNull();
}

YAML::Node Config::node(const std::string& key) {
  YAML::Node n = lookup(key);
  std::vector<std::string> leaves;
  mark_used(key);
  if (n.IsDefined()) collect_leaves(n, key, &leaves);
  for (const auto& l : leaves) mark_used(l);
  if (n.IsDefined()) set_path(effective_, key, YAML::Clone(n));
  return n;
}

void Config::check_all_used() const {
  std::vector<std::string> leaves;
  collect_leaves(root_, "", &leaves);
  std::vector<std::string> unknown;
  for (const auto& leaf : leaves) {
    bool used = used_.count(leaf) > 0;
    // A leaf under a key read as a whole sub-tree, or a map key read as a value, counts as used.
    for (const auto& u : used_) {
      if (used) break;
      if (leaf.size() > u.size() && leaf.compare(0, u.size(), u) == 0 && leaf[u.size()] == '.') {
        used = true;
      }
    }
    if (!used) unknown.push_back(leaf);
  }
  if (unknown.empty()) return;
  // Suggest the known keys at the first unknown key's level.
  const std::string& first = unknown.front();
  auto dot = first.rfind('.');
  std::string parent = dot == std::string::npos ? "" : first.substr(0, dot);
  std::vector<std::string> siblings;
  for (const auto& u : used_) {
    std::string rest;
    if (parent.empty()) {
      rest = u;
    } else if (u.size() > parent.size() && u.compare(0, parent.size(), parent) == 0 && u[parent.size()] == '.') {
      rest = u.substr(parent.size() + 1);
    } else {
      continue;
    }
    rest = rest.substr(0, rest.find('.'));
    if (siblings.empty() || siblings.back() != rest) siblings.push_back(rest);
  }
  throw_unknown_keys(source_, unknown, parent.empty() ? "known keys" : "known keys under '" + parent + "'", siblings);
}

std::string Config::dump() const {
  YAML::Emitter out;
  out << root_;
  return std::string(out.c_str()) + "\n";
}

std::string Config::dump_effective() const {
  YAML::Emitter out;
  out << effective_;
  return std::string(out.c_str()) + "\n";
}

void add_config_options(CLI::App* cmd, ConfigArgs* args, const std::string& shipped_default) {
  args->shipped_default = shipped_default;
  cmd->add_option("--config,-c", args->path,
                  shipped_default.empty() ? std::string("YAML config file")
                                          : "YAML config file (default: the shipped " + shipped_default + ")");
  cmd->add_option("--set", args->overrides,
                  "Override a config key, KEY=VALUE (repeatable), e.g. --set optimizer.lr=1e-4");
  cmd->add_flag("--print-config", args->print_config, "Print the merged config (file + --set) and exit");
}

Config load_config(const ConfigArgs& args) {
  const bool shipped = args.path.empty() && !args.shipped_default.empty();
  return Config::load(shipped ? shipped_file(args.shipped_default) : args.path, args.overrides);
}

std::string given_or_shipped(const std::string& given, const std::string& shipped) {
  return given.empty() ? shipped_file(shipped) : given;
}

bool finish_config(const ConfigArgs& args, const Config& config) {
  config.check_all_used();
  if (!args.print_config) return false;
  std::fputs(config.dump_effective().c_str(), stdout);
  return true;
}

}  // namespace voxgrasp::tools
