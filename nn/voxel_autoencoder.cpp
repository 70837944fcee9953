// Voxel encoder / decoder / autoencoder.
#include "nn/voxel_autoencoder.h"

#include "core/error.h"
#include "core/ops_loss.h"

namespace voxgrasp {
namespace {

// Appends "<name>_norm" (if any) and "<name>_act" after a convolution of `channels` × size³.
template <typename T>
void add_norm_act(Sequential<T>& seq, const std::string& name, NormKind norm, ActivationKind act, Index channels,
                  Index size) {
  if (auto nl = make_norm<T>(norm, Shape{channels, size, size, size})) seq.add(name + "_norm", std::move(nl));
  if (act != ActivationKind::Identity) seq.add(name + "_act", std::make_unique<Activation<T>>(act));
}

}  // namespace

template <typename T>
VoxelEncoder<T>::VoxelEncoder(const EncoderConfig& config) : config_(config) {
  config.validate();
  Rng rng(config.seed);
  const bool conv_bias = config.norm == NormKind::None;
  const InitKind init = init_for(config.activation);
  const int strides[4] = {1, 2, 1, 2};
  const PadMode pads[4] = {PadMode::Valid, PadMode::Same, PadMode::Valid, PadMode::Same};
  Index cin = 1, size = config.grid;
  for (int i = 0; i < 4; ++i) {
    Conv3dOptions opt;
    opt.stride = strides[i];
    opt.padding = pads[i];
    const std::string n = std::to_string(i + 1);
    auto* conv =
        this->add("conv" + n, std::make_unique<Conv3d<T>>(cin, config.channels[i], 3, opt, rng, conv_bias, init));
    size = conv->output_size(size);
    cin = config.channels[i];
    add_norm_act<T>(*this, "conv" + n, config.norm, config.activation, cin, size);
  }
  VG_CHECK(size == config.conv_output_size(),
           "encoder: conv output " << size << ", expected " << config.conv_output_size());
  this->add("flatten", std::make_unique<Flatten<T>>());
  add_mlp_blocks<T>(*this, "", cin * size * size * size, {config.fc, config.latent}, config.norm, config.activation,
                    rng);
}

template <typename T>
Var<T> VoxelEncoder<T>::forward(const Var<T>& voxels) {
  const Index g = config_.grid;
  VG_CHECK(voxels.ndim() == 5 && voxels.dim(1) == 1 && voxels.dim(2) == g && voxels.dim(3) == g && voxels.dim(4) == g,
           "encoder: input " << voxels.shape() << ", expected [B,1," << g << "," << g << "," << g << "]");
  return Sequential<T>::forward(voxels);
}

template <typename T>
VoxelDecoder<T>::VoxelDecoder(const DecoderConfig& config) : config_(config) {
  config.validate();
  Rng rng(config.seed);
  const bool bias = config.norm == NormKind::None;
  const InitKind init = init_for(config.activation);
  const Index s = config.seed_size();
  add_mlp_blocks<T>(*this, "", config.latent, {static_cast<int>(s * s * s)}, config.norm, config.activation, rng);
  this->add("reshape", std::make_unique<Reshape<T>>(std::vector<Index>{1, s, s, s}));
  Conv3dOptions same;
  same.padding = PadMode::Same;
  ConvTranspose3dOptions up;
  up.stride = 2;
  const auto& c = config.channels;
  Index size = s;
  this->add("conv1", std::make_unique<Conv3d<T>>(1, c[0], 3, same, rng, bias, init));
  add_norm_act<T>(*this, "conv1", config.norm, config.activation, c[0], size);
  auto* d1 = this->add("deconv1", std::make_unique<ConvTranspose3d<T>>(c[0], c[1], 3, up, rng, bias, init));
  size = d1->output_size(size);
  add_norm_act<T>(*this, "deconv1", config.norm, config.activation, c[1], size);
  this->add("conv2", std::make_unique<Conv3d<T>>(c[1], c[2], 3, same, rng, bias, init));
  add_norm_act<T>(*this, "conv2", config.norm, config.activation, c[2], size);
  auto* d2 = this->add("deconv2", std::make_unique<ConvTranspose3d<T>>(c[2], c[3], 4, up, rng, bias, init));
  size = d2->output_size(size);
  add_norm_act<T>(*this, "deconv2", config.norm, config.activation, c[3], size);
  VG_CHECK(size == config.grid, "decoder: output " << size << ", expected " << config.grid);
  this->add("out", std::make_unique<Conv3d<T>>(c[3], 1, 3, same, rng, true, InitKind::Xavier));
}

template <typename T>
Var<T> VoxelDecoder<T>::forward(const Var<T>& latent) {
  VG_CHECK(latent.ndim() == 2 && latent.dim(1) == config_.latent,
           "decoder: input " << latent.shape() << ", expected [B," << config_.latent << "]");
  return Sequential<T>::forward(latent);
}

template <typename T>
VoxelAutoencoder<T>::VoxelAutoencoder(const AutoencoderConfig& config) : config_(config) {
  config.validate();
  encoder_ = this->add_module("encoder", std::make_unique<VoxelEncoder<T>>(config.encoder));
  decoder_ = this->add_module("decoder", std::make_unique<VoxelDecoder<T>>(config.decoder));
}

template <typename T>
Var<T> VoxelAutoencoder<T>::forward(const Var<T>& voxels) {
  return decoder_->forward(encoder_->forward(voxels));
}

template <typename T>
Var<T> VoxelAutoencoder<T>::loss(const Var<T>& voxels, const Var<T>& target) {
  Var<T> logits = forward(voxels);
  VG_CHECK(target.shape() == logits.shape(),
           "autoencoder loss: target " << target.shape() << ", expected " << logits.shape());
  return sigmoid_cross_entropy(logits, target, Reduction::Mean, config_.pos_weight);
}

template class VoxelEncoder<float>;
template class VoxelEncoder<double>;
template class VoxelDecoder<float>;
template class VoxelDecoder<double>;
template class VoxelAutoencoder<float>;
template class VoxelAutoencoder<double>;

}  // namespace voxgrasp
