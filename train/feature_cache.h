// Frozen-encoder features for every voxel grid of a data set, computed once: the classifier and
// the MDN train only their fully connected layers on them, so an epoch costs no convolution.
// Cached in memory (the returned tensor) and optionally on disk as HDF5 (dataset `features`
// [N, latent] float32, attribute `key`) next to the run, reused when the key matches: the key
// names the data file, its row count and a hash of the encoder's weights and buffers.
//
// The grids come from memory or, for sets too large for it, from a GridRows reader (one batch of
// grids in memory at a time):
//
//   Tensor<float> f = encoder_features(encoder, set.voxels.data(), set.rows, set.grid, 64);
//   GraspGridReader grids(path);
//   Tensor<float> f = cached_encoder_features(run.features_path(), key, encoder, grid_rows(grids), ...);
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/tensor.h"
#include "nn/voxel_autoencoder.h"

namespace voxgrasp {

class GraspGridReader;

// Reads grids [start, start + count) into out: count · grid³ uint8 occupancies, row-major.
using GridRows = std::function<void(std::int64_t start, std::int64_t count, std::uint8_t* out)>;
// The grids of an array in memory ([rows · grid³]), or of a grasp file.
GridRows grid_rows(const std::uint8_t* voxels, int grid);
GridRows grid_rows(const GraspGridReader& reader);

// Encoder outputs [rows, latent] for `rows` grids of grid³ uint8 occupancies (row-major), in eval
// mode without gradients, `batch` distinct grids at a time: a row whose grid equals the row
// before's (the grasps of one view) gets that row's features without a second encoding.
Tensor<float> encoder_features(VoxelEncoder<float>& encoder, const GridRows& grids, std::int64_t rows, int grid,
                               int batch = 64, bool progress = false);
inline Tensor<float> encoder_features(VoxelEncoder<float>& encoder, const std::uint8_t* voxels, std::int64_t rows,
                                      int grid, int batch = 64, bool progress = false) {
  return encoder_features(encoder, grid_rows(voxels, grid), rows, grid, batch, progress);
}

// FNV-1a hash (hex) of every parameter and buffer of a module: identifies frozen weights.
std::string module_hash(const Module<float>& module);

// The cache key of the features of `rows` grids of the data file `data_path` under `encoder`:
// absolute path, row count and module_hash(encoder).
std::string encoder_features_key(const std::string& data_path, std::int64_t rows, const Module<float>& encoder);

// Reads the cached features [rows, latent] of `path` into *out when the file exists and its key
// and shape match; false otherwise (also for an unreadable file). Never writes.
bool load_cached_features(const std::string& path, const std::string& key, std::int64_t rows, Index latent,
                          Tensor<float>* out);

// Features [N, latent] where only `rows` (indices into the N grids) are computed; the other rows
// are zero. For evaluating a split without encoding the training objects.
Tensor<float> encoder_features_of_rows(VoxelEncoder<float>& encoder, const GridRows& grids, std::int64_t n, int grid,
                                       const std::vector<std::int64_t>& rows, int batch = 64);
inline Tensor<float> encoder_features_of_rows(VoxelEncoder<float>& encoder, const std::uint8_t* voxels, std::int64_t n,
                                              int grid, const std::vector<std::int64_t>& rows, int batch = 64) {
  return encoder_features_of_rows(encoder, grid_rows(voxels, grid), n, grid, rows, batch);
}

// Loads `path` when it exists and its key equals `key` (and its shape matches), else computes
// the features and writes them there (atomically; path "" = memory only). *reused tells which.
Tensor<float> cached_encoder_features(const std::string& path, const std::string& key, VoxelEncoder<float>& encoder,
                                      const GridRows& grids, std::int64_t rows, int grid, int batch = 64,
                                      bool* reused = nullptr, bool progress = false);
inline Tensor<float> cached_encoder_features(const std::string& path, const std::string& key,
                                             VoxelEncoder<float>& encoder, const std::uint8_t* voxels,
                                             std::int64_t rows, int grid, int batch = 64, bool* reused = nullptr,
                                             bool progress = false) {
  return cached_encoder_features(path, key, encoder, grid_rows(voxels, grid), rows, grid, batch, reused, progress);
}

}  // namespace voxgrasp
