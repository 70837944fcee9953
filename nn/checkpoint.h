// Checkpoints (HDF5, readable with h5py): one dataset per named parameter and buffer at the file's
// root ("encoder.conv1.weight", "encoder.conv1_norm.running_mean", ...), each with an attribute
// `role` ("parameter" or "buffer"), and file attributes `kind` (e.g. "autoencoder", "classifier",
// "mdn", "gmm"), `config_yaml` (the model's config, so it can be rebuilt from the file) and
// `format_version`. Values are stored in the module's scalar type (float32 for training).
//
// Loading checks the kind, the names and the shapes and reports the first mismatch in one line:
//   "checkpoint F: kind is 'mdn', expected 'classifier'"
//   "checkpoint F: missing tensor 'head.fc1.weight'"
//   "checkpoint F: tensor 'x' has shape [64,72], expected [64,73]"
//   "checkpoint F: not a readable HDF5 file (missing, truncated or corrupt)"
//
//   save_checkpoint(path, VoxelAutoencoder<float>::kKind, ae.config_yaml(), ae);
//   CheckpointInfo info = read_checkpoint_info(path);          // kind and config first
//   VoxelAutoencoder<float> ae2(autoencoder_config_from_yaml(info.config_yaml));
//   load_checkpoint(path, VoxelAutoencoder<float>::kKind, ae2);
//
// Writes go to "<path>.tmp" and are renamed into place, so an interrupted save leaves the old file.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/tensor.h"
#include "nn/module.h"

namespace voxgrasp {

class Gmm;
struct GraspGmm;

constexpr int kCheckpointFormatVersion = 1;

struct CheckpointInfo {
  std::string path;
  std::string kind;
  std::string config_yaml;
  int format_version = 0;
  std::vector<std::string> names;  // every tensor, in the file's (alphabetical) order
  std::vector<Shape> shapes;       // same order
  std::vector<std::string> roles;  // "parameter" or "buffer", same order
};

// Reads the attributes and the tensor list (not the values).
CheckpointInfo read_checkpoint_info(const std::string& path);

// Saves every parameter and buffer of `module`.
template <typename T>
void save_checkpoint(const std::string& path, const std::string& kind, const std::string& config_yaml,
                     const Module<T>& module);
// Loads into `module`, whose parameters and buffers must match the file's tensors exactly
// (names and shapes; no tensor missing, none extra). Nothing is changed when a check fails.
template <typename T>
CheckpointInfo load_checkpoint(const std::string& path, const std::string& expected_kind, Module<T>& module);

// Name → tensor maps (all stored with role "parameter" unless listed in `buffers`).
template <typename T>
void save_tensors(const std::string& path, const std::string& kind, const std::string& config_yaml,
                  const std::map<std::string, Tensor<T>>& tensors, const std::vector<std::string>& buffers = {});
// expected_kind "" accepts any kind.
template <typename T>
std::map<std::string, Tensor<T>> load_tensors(const std::string& path, const std::string& expected_kind,
                                              CheckpointInfo* info = nullptr);

// The GMM prior as kind "gmm": tensors "weights" [K], "means" [K, D], "covariances" [K, D, D]
// (float64).
void save_gmm(const std::string& path, const Gmm& gmm, const std::string& config_yaml = "");
Gmm load_gmm(const std::string& path);  // refuses a grasp GMM of version 2 (two mixtures)
// The GMM grasp prior (nn/gmm.h GraspGmm): version 1 as save_gmm writes it, version 2 with one
// mixture per grasp type, tensors "side.weights", ..., "overhead.covariances". load_grasp_gmm
// tells the version by the tensors present.
void save_grasp_gmm(const std::string& path, const GraspGmm& gmm, const std::string& config_yaml = "");
GraspGmm load_grasp_gmm(const std::string& path);

}  // namespace voxgrasp
