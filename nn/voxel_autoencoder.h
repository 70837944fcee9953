// Voxel encoder, decoder and the reconstruction autoencoder joining them (DESIGN.md "The
// networks"). Parameter names: "encoder.conv1.weight", "encoder.norm1.gamma", ...,
// "encoder.fc1.weight", "encoder.fc2.weight"; "decoder.fc1.weight", "decoder.conv1.weight",
// "decoder.deconv1.weight", "decoder.conv2.weight", "decoder.deconv2.weight",
// "decoder.out.weight", "decoder.out.bias".
//
//   VoxelAutoencoder<float> ae(AutoencoderConfig{});            // full size
//   Var<float> x = tape.constant(partial);                       // [B, 1, 32, 32, 32] in {0, 1}
//   Var<float> loss = ae.loss(x, tape.constant(full));          // mean sigmoid cross-entropy
#pragma once

#include "nn/layers.h"
#include "nn/model_config.h"

namespace voxgrasp {

// [B, 1, G, G, G] occupancy -> latent [B, latent].
template <typename T>
class VoxelEncoder : public Sequential<T> {
 public:
  static constexpr const char* kKind = "encoder";
  explicit VoxelEncoder(const EncoderConfig& config);
  Var<T> forward(const Var<T>& voxels) override;
  const EncoderConfig& config() const { return config_; }

 private:
  EncoderConfig config_;
};

// latent [B, latent] -> occupancy logits [B, 1, G, G, G].
template <typename T>
class VoxelDecoder : public Sequential<T> {
 public:
  static constexpr const char* kKind = "decoder";
  explicit VoxelDecoder(const DecoderConfig& config);
  Var<T> forward(const Var<T>& latent) override;
  const DecoderConfig& config() const { return config_; }

 private:
  DecoderConfig config_;
};

template <typename T>
class VoxelAutoencoder : public Module<T> {
 public:
  static constexpr const char* kKind = "autoencoder";
  explicit VoxelAutoencoder(const AutoencoderConfig& config);

  // voxels [B, 1, G, G, G] -> reconstruction logits [B, 1, G, G, G].
  Var<T> forward(const Var<T>& voxels);
  // Mean sigmoid cross-entropy of the reconstruction of `voxels` against `target` (same shape,
  // the full-mesh occupancy in {0, 1}).
  Var<T> loss(const Var<T>& voxels, const Var<T>& target);

  VoxelEncoder<T>& encoder() { return *encoder_; }
  VoxelDecoder<T>& decoder() { return *decoder_; }
  const AutoencoderConfig& config() const { return config_; }
  std::string config_yaml() const { return to_yaml(config_); }

 private:
  AutoencoderConfig config_;
  VoxelEncoder<T>* encoder_;
  VoxelDecoder<T>* decoder_;
};

extern template class VoxelEncoder<float>;
extern template class VoxelEncoder<double>;
extern template class VoxelDecoder<float>;
extern template class VoxelDecoder<double>;
extern template class VoxelAutoencoder<float>;
extern template class VoxelAutoencoder<double>;

}  // namespace voxgrasp
