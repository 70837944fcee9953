// Model configurations: validity checks, small variants, YAML conversion.
#include "nn/model_config.h"

#include <yaml-cpp/yaml.h>

#include <set>

#include "core/config_keys.h"
#include "core/enum_names.h"
#include "core/error.h"

namespace voxgrasp {
namespace {

// Throws naming the first key of `node` not in `known`.
void check_keys(const YAML::Node& node, const char* what, const std::set<std::string>& known) {
  if (!node || node.IsNull()) return;
  VG_CHECK(node.IsMap(), what << " config: expected a map");
  std::vector<std::string> keys;
  for (const auto& kv : node) keys.push_back(kv.first.as<std::string>());
  check_known_keys(keys, known, std::string(what) + " config", "known");
}

template <typename V>
void read(const YAML::Node& node, const char* key, const char* what, V* out) {
  if (!node || !node[key]) return;
  try {
    *out = node[key].as<V>();
  } catch (const YAML::Exception& e) {
    VG_FAIL(what << " config: key '" << key << "': " << e.what());
  }
}

void read_norm(const YAML::Node& node, const char* what, NormKind* out) {
  std::string s;
  read(node, "norm", what, &s);
  if (!s.empty()) *out = parse_norm(s);
}

void read_act(const YAML::Node& node, const char* what, ActivationKind* out) {
  std::string s;
  read(node, "activation", what, &s);
  if (!s.empty()) *out = parse_activation(s);
}

YAML::Node seq(const std::vector<int>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int x : v) n.push_back(x);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node node_of(const EncoderConfig& c) {
  YAML::Node n;
  n["grid"] = c.grid;
  n["channels"] = seq(c.channels);
  n["fc"] = c.fc;
  n["latent"] = c.latent;
  n["norm"] = norm_name(c.norm);
  n["activation"] = activation_name(c.activation);
  n["seed"] = c.seed;
  return n;
}

YAML::Node node_of(const DecoderConfig& c) {
  YAML::Node n;
  n["channels"] = seq(c.channels);
  n["norm"] = norm_name(c.norm);
  n["activation"] = activation_name(c.activation);
  n["seed"] = c.seed;
  return n;
}

std::string dump(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}

bool widths_ok(const std::vector<int>& w, const char* name, std::string* why, bool allow_empty) {
  if (w.empty() && !allow_empty) return fail(why, std::string(name) + " is empty");
  for (size_t i = 0; i < w.size(); ++i)
    if (w[i] <= 0)
      return fail(why, std::string(name) + "[" + std::to_string(i) + "] is " + std::to_string(w[i]) + ", expected > 0");
  return true;
}

YAML::Node parse_text(const std::string& yaml, const char* what) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    VG_FAIL(what << " config: cannot parse YAML: " << e.what());
  }
}

// A checkpoint's config YAML with `key` set to false where it predates the key.
// A checkpoint's config: keys added after the first checkpoints were written take the value of
// before when absent (`key` false, grasp_vector_version 1).
YAML::Node checkpoint_node(const std::string& yaml, const char* what, const char* key) {
  YAML::Node n = parse_text(yaml, what);
  if (n && n.IsMap() && !n[key]) n[key] = false;
  if (n && n.IsMap() && !n["grasp_vector_version"]) n["grasp_vector_version"] = 1;
  return n;
}

bool grasp_vector_version_ok(int version, const char* what, std::string* why) {
  if (version == 1 || version == 2) return true;
  return fail(why, std::string(what) + ": grasp_vector_version is " + std::to_string(version) + ", expected 1 or 2");
}

}  // namespace

// ---- encoder ----
int EncoderConfig::conv_output_size() const {
  int s = grid - 2;  // 3³ stride 1 valid
  s = (s + 1) / 2;   // stride 2 same: ceil(s / 2)
  s = s - 2;         // stride 1 valid
  s = (s + 1) / 2;   // stride 2 same
  return s;
}

int EncoderConfig::flat_size() const {
  const int s = conv_output_size();
  return channels.empty() ? 0 : channels.back() * s * s * s;
}

bool EncoderConfig::IsValid(std::string* why) const {
  if (channels.size() != 4)
    return fail(why, "encoder: channels has " + std::to_string(channels.size()) + " entries, expected 4");
  if (!widths_ok(channels, "encoder: channels", why, false)) return false;
  if (grid < 10) return fail(why, "encoder: grid is " + std::to_string(grid) + ", expected >= 10");
  if (fc <= 0 || latent <= 0)
    return fail(why, "encoder: fc " + std::to_string(fc) + ", latent " + std::to_string(latent) + ", expected > 0");
  return true;
}

void EncoderConfig::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

EncoderConfig EncoderConfig::small() {
  EncoderConfig c;
  c.grid = 12;
  c.channels = {2, 3, 3, 4};
  c.fc = 8;
  c.latent = 6;
  return c;
}

// ---- decoder ----
bool DecoderConfig::IsValid(std::string* why) const {
  if (channels.size() != 4)
    return fail(why, "decoder: channels has " + std::to_string(channels.size()) + " entries, expected 4");
  if (!widths_ok(channels, "decoder: channels", why, false)) return false;
  if (grid < 8 || grid % 4 != 0)
    return fail(why, "decoder: grid is " + std::to_string(grid) + ", expected a multiple of 4 >= 8");
  if (latent <= 0) return fail(why, "decoder: latent is " + std::to_string(latent));
  return true;
}

void DecoderConfig::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

DecoderConfig DecoderConfig::small() {
  DecoderConfig c;
  c.grid = 12;
  c.latent = 6;
  c.channels = {3, 3, 2, 2};
  return c;
}

// ---- autoencoder ----
bool AutoencoderConfig::IsValid(std::string* why) const {
  if (!encoder.IsValid(why) || !decoder.IsValid(why)) return false;
  if (decoder.grid != encoder.grid || decoder.latent != encoder.latent)
    return fail(why, "autoencoder: decoder grid/latent " + std::to_string(decoder.grid) + "/" +
                         std::to_string(decoder.latent) + " differ from the encoder's " + std::to_string(encoder.grid) +
                         "/" + std::to_string(encoder.latent));
  if (!(pos_weight > 0.0)) return fail(why, "autoencoder: pos_weight must be > 0");
  return true;
}

void AutoencoderConfig::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

AutoencoderConfig AutoencoderConfig::small() {
  AutoencoderConfig c;
  c.encoder = EncoderConfig::small();
  c.decoder = DecoderConfig::small();
  return c;
}

// ---- grasp net ----
bool GraspNetConfig::IsValid(std::string* why) const {
  if (!encoder.IsValid(why)) return false;
  if (!widths_ok(object_widths, "classifier: object_widths", why, false) ||
      !widths_ok(config_widths, "classifier: config_widths", why, false) ||
      !widths_ok(head_widths, "classifier: head_widths", why, true))
    return false;
  if (theta_dim <= 0 || size_dim < 0)
    return fail(why, "classifier: theta_dim " + std::to_string(theta_dim) + ", size_dim " + std::to_string(size_dim));
  if (!(pos_weight > 0.0)) return fail(why, "classifier: pos_weight must be > 0");
  return grasp_vector_version_ok(grasp_vector_version, "classifier", why);
}

void GraspNetConfig::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

GraspNetConfig GraspNetConfig::small() {
  GraspNetConfig c;
  c.encoder = EncoderConfig::small();
  c.object_widths = {6, 5};
  c.config_widths = {4, 3};
  c.head_widths = {5, 4};
  return c;
}

// ---- mdn ----
namespace {
constexpr EnumName<MdnInputs> kMdnInputsNames[] = {
    {MdnInputs::kObject, "object"}, {MdnInputs::kSize, "size"}, {MdnInputs::kType, "type"}};
}  // namespace

const char* mdn_inputs_name(MdnInputs inputs) { return enum_name(inputs, kMdnInputsNames); }
MdnInputs mdn_inputs_from_string(const std::string& name) {
  return enum_from_name(name, kMdnInputsNames, "mdn config: unknown inputs");
}

int MdnConfig::object_input_dim() const {
  switch (inputs) {
    case MdnInputs::kSize: return condition_dim();
    case MdnInputs::kType: return 1;
    case MdnInputs::kObject: break;
  }
  return encoder.latent + condition_dim();
}

int MdnConfig::object_input_start() const { return encoder.latent + condition_dim() - object_input_dim(); }

bool MdnConfig::IsValid(std::string* why) const {
  if (!encoder.IsValid(why)) return false;
  if (!widths_ok(object_widths, "mdn: object_widths", why, false)) return false;
  if (components < 1) return fail(why, "mdn: components is " + std::to_string(components));
  if (theta_dim <= 0 || size_dim < 0)
    return fail(why, "mdn: theta_dim " + std::to_string(theta_dim) + ", size_dim " + std::to_string(size_dim));
  if (inputs == MdnInputs::kType && grasp_vector_version < 2)
    return fail(why, "mdn: inputs: type needs grasp vector version 2 (version 1 has no grasp type input)");
  if (inputs == MdnInputs::kSize && condition_dim() == 0)
    return fail(why, "mdn: inputs: size needs size_dim > 0 or grasp vector version 2");
  return grasp_vector_version_ok(grasp_vector_version, "mdn", why);
}

void MdnConfig::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

MdnConfig MdnConfig::small() {
  MdnConfig c;
  c.encoder = EncoderConfig::small();
  c.object_widths = {6, 5};
  return c;
}

// ---- from YAML ----
EncoderConfig encoder_config_from_yaml(const YAML::Node& n) {
  EncoderConfig c;
  check_keys(n, "encoder", {"grid", "channels", "fc", "latent", "norm", "activation", "seed"});
  read(n, "grid", "encoder", &c.grid);
  read(n, "channels", "encoder", &c.channels);
  read(n, "fc", "encoder", &c.fc);
  read(n, "latent", "encoder", &c.latent);
  read_norm(n, "encoder", &c.norm);
  read_act(n, "encoder", &c.activation);
  read(n, "seed", "encoder", &c.seed);
  c.validate();
  return c;
}

DecoderConfig decoder_config_from_yaml(const YAML::Node& n) {
  DecoderConfig c;
  check_keys(n, "decoder", {"channels", "norm", "activation", "seed"});
  read(n, "channels", "decoder", &c.channels);
  read_norm(n, "decoder", &c.norm);
  read_act(n, "decoder", &c.activation);
  read(n, "seed", "decoder", &c.seed);
  return c;  // grid and latent are set from the encoder by the caller
}

AutoencoderConfig autoencoder_config_from_yaml(const YAML::Node& n) {
  AutoencoderConfig c;
  check_keys(n, "autoencoder", {"encoder", "decoder", "pos_weight"});
  if (n && n["encoder"]) c.encoder = encoder_config_from_yaml(n["encoder"]);
  if (n && n["decoder"]) c.decoder = decoder_config_from_yaml(n["decoder"]);
  c.decoder.grid = c.encoder.grid;
  c.decoder.latent = c.encoder.latent;
  read(n, "pos_weight", "autoencoder", &c.pos_weight);
  c.validate();
  return c;
}

GraspNetConfig grasp_net_config_from_yaml(const YAML::Node& n) {
  GraspNetConfig c;
  check_keys(n, "classifier",
             {"encoder", "object_widths", "config_widths", "head_widths", "norm", "activation", "theta_dim", "size_dim",
              "pos_weight", "standardize_inputs", "grasp_vector_version", "seed"});
  if (n && n["encoder"]) c.encoder = encoder_config_from_yaml(n["encoder"]);
  read(n, "object_widths", "classifier", &c.object_widths);
  read(n, "config_widths", "classifier", &c.config_widths);
  read(n, "head_widths", "classifier", &c.head_widths);
  read_norm(n, "classifier", &c.norm);
  read_act(n, "classifier", &c.activation);
  read(n, "theta_dim", "classifier", &c.theta_dim);
  read(n, "size_dim", "classifier", &c.size_dim);
  read(n, "pos_weight", "classifier", &c.pos_weight);
  read(n, "standardize_inputs", "classifier", &c.standardize_inputs);
  read(n, "grasp_vector_version", "classifier", &c.grasp_vector_version);
  read(n, "seed", "classifier", &c.seed);
  c.validate();
  return c;
}

MdnConfig mdn_config_from_yaml(const YAML::Node& n) {
  MdnConfig c;
  check_keys(n, "mdn",
             {"encoder", "object_widths", "components", "norm", "activation", "theta_dim", "size_dim", "standardize",
              "grasp_vector_version", "inputs", "seed"});
  if (n && n["encoder"]) c.encoder = encoder_config_from_yaml(n["encoder"]);
  read(n, "object_widths", "mdn", &c.object_widths);
  read(n, "components", "mdn", &c.components);
  read_norm(n, "mdn", &c.norm);
  read_act(n, "mdn", &c.activation);
  read(n, "theta_dim", "mdn", &c.theta_dim);
  read(n, "size_dim", "mdn", &c.size_dim);
  read(n, "standardize", "mdn", &c.standardize);
  read(n, "grasp_vector_version", "mdn", &c.grasp_vector_version);
  std::string inputs;
  read(n, "inputs", "mdn", &inputs);
  if (!inputs.empty()) c.inputs = mdn_inputs_from_string(inputs);
  read(n, "seed", "mdn", &c.seed);
  c.validate();
  return c;
}

AutoencoderConfig autoencoder_config_from_yaml(const std::string& yaml) {
  return autoencoder_config_from_yaml(parse_text(yaml, "autoencoder"));
}
GraspNetConfig grasp_net_config_from_yaml(const std::string& yaml) {
  return grasp_net_config_from_yaml(parse_text(yaml, "classifier"));
}
MdnConfig mdn_config_from_yaml(const std::string& yaml) { return mdn_config_from_yaml(parse_text(yaml, "mdn")); }
GraspNetConfig grasp_net_config_from_checkpoint_yaml(const std::string& yaml) {
  return grasp_net_config_from_yaml(checkpoint_node(yaml, "classifier", "standardize_inputs"));
}
MdnConfig mdn_config_from_checkpoint_yaml(const std::string& yaml) {
  return mdn_config_from_yaml(checkpoint_node(yaml, "mdn", "standardize"));
}

// ---- to YAML ----
std::string to_yaml(const EncoderConfig& c) { return dump(node_of(c)); }
std::string to_yaml(const DecoderConfig& c) { return dump(node_of(c)); }

std::string to_yaml(const AutoencoderConfig& c) {
  YAML::Node n;
  n["encoder"] = node_of(c.encoder);
  n["decoder"] = node_of(c.decoder);
  n["pos_weight"] = c.pos_weight;
  return dump(n);
}

std::string to_yaml(const GraspNetConfig& c) {
  YAML::Node n;
  n["encoder"] = node_of(c.encoder);
  n["object_widths"] = seq(c.object_widths);
  n["config_widths"] = seq(c.config_widths);
  n["head_widths"] = seq(c.head_widths);
  n["norm"] = norm_name(c.norm);
  n["activation"] = activation_name(c.activation);
  n["theta_dim"] = c.theta_dim;
  n["size_dim"] = c.size_dim;
  n["pos_weight"] = c.pos_weight;
  n["standardize_inputs"] = c.standardize_inputs;
  n["grasp_vector_version"] = c.grasp_vector_version;
  n["seed"] = c.seed;
  return dump(n);
}

std::string to_yaml(const MdnConfig& c) {
  YAML::Node n;
  n["encoder"] = node_of(c.encoder);
  n["object_widths"] = seq(c.object_widths);
  n["components"] = c.components;
  n["norm"] = norm_name(c.norm);
  n["activation"] = activation_name(c.activation);
  n["theta_dim"] = c.theta_dim;
  n["size_dim"] = c.size_dim;
  n["standardize"] = c.standardize;
  n["grasp_vector_version"] = c.grasp_vector_version;
  n["inputs"] = mdn_inputs_name(c.inputs);
  n["seed"] = c.seed;
  return dump(n);
}

}  // namespace voxgrasp
