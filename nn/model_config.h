// Model configurations: widths, norms, activations and seeds of every network (DESIGN.md "The
// networks" gives the full sizes, which are the defaults), small variants for tests and laptop
// training, and YAML conversion. A checkpoint stores its model's config as YAML (to_yaml), so a
// model can be rebuilt from the file alone.
//
// YAML keys (all optional; unknown keys throw naming them):
//   encoder:     {grid: 32, channels: [8, 16, 32, 64], fc: 343, latent: 100, norm: batch,
//                 activation: elu, seed: 1}
//   decoder:     {channels: [64, 32, 16, 8], norm: batch, activation: elu, seed: 2}
//   autoencoder: {encoder: {...}, decoder: {...}, pos_weight: 1.0}
//   classifier:  {object_widths: [128, 64], config_widths: [14, 8], head_widths: [64, 32],
//                 norm: batch, activation: elu, theta_dim: 14, size_dim: 3, pos_weight: 1.0,
//                 grasp_vector_version: 2, seed: 3, encoder: {...}}
//   mdn:         {object_widths: [128, 32], components: 2, norm: batch, activation: relu,
//                 theta_dim: 14, size_dim: 3, grasp_vector_version: 2, seed: 4, encoder: {...}}
//
// grasp_vector_version 2 (DESIGN.md): θ's angles are relative to the grasp type's canonical palm
// rotation, so θ means a pose only with its type, and the type enters both networks as one more
// object input after the size: the object input is [latent ‖ size ‖ type] (type 0 side, 1
// overhead; condition_dim() = size_dim + 1). Version 1 models take [latent ‖ size]; checkpoints
// written before the key existed load as version 1.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nn/activation.h"

namespace YAML {
class Node;
}

namespace voxgrasp {

// Voxel encoder: four 3³ convolutions (no bias when normalised) + norm + activation with
// strides 1, 2, 1, 2 and padding valid, same, valid, same (32³ → 30³ → 15³ → 13³ → 7³), flatten,
// FC → fc, FC → latent, each with norm + activation.
struct EncoderConfig {
  int grid = 32;  // input voxels [B, 1, grid, grid, grid]
  std::vector<int> channels{8, 16, 32, 64};
  int fc = 343;
  int latent = 100;
  NormKind norm = NormKind::Batch;
  ActivationKind activation = ActivationKind::Elu;
  std::uint64_t seed = 1;

  // Spatial size after the four convolutions (7 for grid 32).
  int conv_output_size() const;
  // Features entering the first FC layer (21952 for the full encoder).
  int flat_size() const;
  bool IsValid(std::string* why) const;
  void validate() const;
  // grid 12, channels {2, 3, 3, 4}, fc 8, latent 6.
  static EncoderConfig small();
};

// Voxel decoder: FC latent → s³ (s = (grid − 4)/4, 7 for 32) + norm + act, reshape [1, s, s, s],
// conv 3³ same → c0, deconv 3³ s2 valid → (2s+1)³ × c1, conv 3³ same → c2, deconv 4³ s2 valid
// → grid³ × c3, each + norm + act, conv 3³ same → 1 (the logits, with bias).
struct DecoderConfig {
  int grid = 32;  // output logits [B, 1, grid, grid, grid]; grid % 4 == 0, grid >= 8
  int latent = 100;
  std::vector<int> channels{64, 32, 16, 8};
  NormKind norm = NormKind::Batch;
  ActivationKind activation = ActivationKind::Elu;
  std::uint64_t seed = 2;

  int seed_size() const { return (grid - 4) / 4; }
  bool IsValid(std::string* why) const;
  void validate() const;
  static DecoderConfig small();  // grid 12, latent 6, channels {3, 3, 2, 2}
};

struct AutoencoderConfig {
  EncoderConfig encoder;
  DecoderConfig decoder;    // its grid and latent must match the encoder's
  double pos_weight = 1.0;  // positive-class weight of the sigmoid cross-entropy

  bool IsValid(std::string* why) const;
  void validate() const;
  static AutoencoderConfig small();
};

// Grasp success network: object branch [latent ‖ size] → object_widths, config branch θ →
// config_widths, head concat → head_widths → 1 logit (Xavier-initialised, with bias).
struct GraspNetConfig {
  EncoderConfig encoder;  // frozen; its weights come from the trained autoencoder
  std::vector<int> object_widths{128, 64};
  std::vector<int> config_widths{14, 8};
  std::vector<int> head_widths{64, 32};
  NormKind norm = NormKind::Batch;
  ActivationKind activation = ActivationKind::Elu;
  int theta_dim = 14;
  int size_dim = 3;
  double pos_weight = 1.0;
  // Each branch starts with a Standardize layer ("object.input", "config.input") whose
  // statistics the trainer sets from the training rows: palm positions (cm-scale, metres) and
  // angles (radians) then reach the first layer at the same scale. Checkpoints written before
  // this key existed have no such layers and load as false.
  bool standardize_inputs = true;
  int grasp_vector_version = 2;
  std::uint64_t seed = 3;
  // Object inputs after the latent: size_dim, plus the grasp type from version 2 on.
  int condition_dim() const { return size_dim + (grasp_vector_version >= 2 ? 1 : 0); }

  bool IsValid(std::string* why) const;
  void validate() const;
  // encoder small(), object {6, 5}, config {4, 3}, head {5, 4}.
  static GraspNetConfig small();
};

// Mixture density network prior: object branch [latent ‖ size] → object_widths (last with
// `activation`, ReLU by default), then K logits, K×D means and K×D log-scales.
// What the MDN's object branch sees: kObject the voxel latent, the object's size and (version 2)
// the grasp type, as DESIGN.md's MDN; kSize the size and type; kType the type alone (a mixture per
// grasp type, like the GMM prior but learned by gradient). docs/planning_benchmark.md, "The MDN's
// shape and the start choice", measures the three.
enum class MdnInputs { kObject, kSize, kType };
const char* mdn_inputs_name(MdnInputs inputs);              // "object", "size", "type"
MdnInputs mdn_inputs_from_string(const std::string& name);  // throws naming the accepted values

struct MdnConfig {
  EncoderConfig encoder;
  std::vector<int> object_widths{128, 32};
  int components = 2;
  NormKind norm = NormKind::Batch;
  ActivationKind activation = ActivationKind::Relu;
  int theta_dim = 14;
  int size_dim = 3;
  // The object input is standardised ("object.input") and the mixture is predicted in
  // standardised θ units ("theta": means = mean + std · m̂, log-scales = log std + ŝ), all from
  // the training rows' statistics (set_statistics). Checkpoints written before this key existed
  // load as false.
  bool standardize = true;
  int grasp_vector_version = 2;
  MdnInputs inputs = MdnInputs::kObject;  // checkpoints written before this key load as kObject
  std::uint64_t seed = 4;
  int condition_dim() const { return size_dim + (grasp_vector_version >= 2 ? 1 : 0); }
  // The object branch's input width: the columns of [latent ‖ condition] that `inputs` keeps.
  int object_input_dim() const;
  // The first of those columns in [latent ‖ condition] (they are contiguous).
  int object_input_start() const;

  bool IsValid(std::string* why) const;
  void validate() const;
  static MdnConfig small();  // encoder small(), object {6, 5}
};

// YAML conversion. from_yaml starts from the defaults and overrides the keys present.
EncoderConfig encoder_config_from_yaml(const YAML::Node& node);
DecoderConfig decoder_config_from_yaml(const YAML::Node& node);
AutoencoderConfig autoencoder_config_from_yaml(const YAML::Node& node);
GraspNetConfig grasp_net_config_from_yaml(const YAML::Node& node);
MdnConfig mdn_config_from_yaml(const YAML::Node& node);
// Same from YAML text.
AutoencoderConfig autoencoder_config_from_yaml(const std::string& yaml);
GraspNetConfig grasp_net_config_from_yaml(const std::string& yaml);
MdnConfig mdn_config_from_yaml(const std::string& yaml);
// The classifier config stored in a checkpoint: a key added since it was written takes the value
// that rebuilds the stored model (standardize_inputs: false).
GraspNetConfig grasp_net_config_from_checkpoint_yaml(const std::string& yaml);
MdnConfig mdn_config_from_checkpoint_yaml(const std::string& yaml);  // standardize: false

std::string to_yaml(const EncoderConfig& c);
std::string to_yaml(const DecoderConfig& c);
std::string to_yaml(const AutoencoderConfig& c);
std::string to_yaml(const GraspNetConfig& c);
std::string to_yaml(const MdnConfig& c);

}  // namespace voxgrasp
