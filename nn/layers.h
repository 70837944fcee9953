// Layers: linear, conv3d, conv-transpose3d, batch norm, layer norm, activation, flatten,
// reshape, and sequential composition. Each owns its parameters ("weight", "bias", "gamma",
// "beta") and buffers ("running_mean", "running_var"), and puts them on the input's tape.
//
//   Rng rng(seed);
//   auto seq = std::make_unique<Sequential<float>>();
//   seq->add("fc1", std::make_unique<Linear<float>>(73, 64, rng));
//   seq->add("bn1", std::make_unique<BatchNorm<float>>(64));
//   seq->add("act1", std::make_unique<Activation<float>>(ActivationKind::Elu));
//   Var<float> y = seq->forward(x);          // x [N, 73] -> y [N, 64]
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/ops_conv.h"
#include "core/random.h"
#include "nn/activation.h"
#include "nn/init.h"
#include "nn/module.h"

namespace voxgrasp {

// y = x·Wᵀ + b: x [N, in] -> [N, out]; weight [out, in], bias [out] (optional).
template <typename T>
class Linear : public Layer<T> {
 public:
  Linear(Index in, Index out, Rng& rng, bool bias = true, InitKind init = InitKind::He);
  Var<T> forward(const Var<T>& x) override;
  Index in_features() const { return in_; }
  Index out_features() const { return out_; }
  Parameter<T>& weight() { return *weight_; }
  Parameter<T>* bias() { return bias_; }

 private:
  Index in_, out_;
  Parameter<T>* weight_;
  Parameter<T>* bias_ = nullptr;
};

// 3-D convolution, cubic kernel: x [B, Cin, D, H, W] -> [B, Cout, D', H', W'];
// weight [Cout, Cin, k, k, k], bias [Cout] (optional). Padding and stride per core/ops_conv.h.
template <typename T>
class Conv3d : public Layer<T> {
 public:
  Conv3d(Index in_channels, Index out_channels, int kernel, const Conv3dOptions& opt, Rng& rng, bool bias = true,
         InitKind init = InitKind::He);
  Var<T> forward(const Var<T>& x) override;
  // Output spatial size for an input of spatial size `in`.
  Index output_size(Index in) const;
  Parameter<T>& weight() { return *weight_; }

 private:
  Index cin_, cout_;
  int kernel_;
  Conv3dOptions opt_;
  Parameter<T>* weight_;
  Parameter<T>* bias_ = nullptr;
};

// Transposed 3-D convolution: x [B, Cin, D, H, W] -> [B, Cout, (D−1)·s + k − 2·pad, ...];
// weight [Cin, Cout, k, k, k], bias [Cout] (optional).
template <typename T>
class ConvTranspose3d : public Layer<T> {
 public:
  ConvTranspose3d(Index in_channels, Index out_channels, int kernel, const ConvTranspose3dOptions& opt, Rng& rng,
                  bool bias = true, InitKind init = InitKind::He);
  Var<T> forward(const Var<T>& x) override;
  Index output_size(Index in) const;

 private:
  Index cin_, cout_;
  int kernel_;
  ConvTranspose3dOptions opt_;
  Parameter<T>* weight_;
  Parameter<T>* bias_ = nullptr;
};

// Batch norm over axis 1 of [N, F] (features) or [B, C, D, H, W] (channels): gamma, beta [C]
// (initialised to 1 and 0), buffers running_mean (0), running_var (1). Training mode uses batch
// statistics and updates the running ones; eval mode uses the running statistics.
template <typename T>
class BatchNorm : public Layer<T> {
 public:
  explicit BatchNorm(Index channels, double momentum = 0.1, double eps = 1e-5);
  Var<T> forward(const Var<T>& x) override;
  const Parameter<T>& gamma() const { return *gamma_; }
  const Parameter<T>& beta() const { return *beta_; }
  const Tensor<T>& running_mean() const { return running_mean_->value; }
  const Tensor<T>& running_var() const { return running_var_->value; }
  double eps() const { return eps_; }

 private:
  Index channels_;
  double momentum_, eps_;
  Parameter<T>* gamma_;
  Parameter<T>* beta_;
  Buffer<T>* running_mean_;
  Buffer<T>* running_var_;
};

// Layer norm over every axis but the first: gamma, beta of the per-sample shape (e.g. [F] for
// [N, F], [C, D, H, W] for volumes), initialised to 1 and 0.
template <typename T>
class LayerNorm : public Layer<T> {
 public:
  explicit LayerNorm(const Shape& sample_shape, double eps = 1e-5);
  Var<T> forward(const Var<T>& x) override;

 private:
  Shape sample_shape_;
  double eps_;
  Parameter<T>* gamma_;
  Parameter<T>* beta_;
};

template <typename T>
class Activation : public Layer<T> {
 public:
  explicit Activation(ActivationKind kind) : kind_(kind) {}
  Var<T> forward(const Var<T>& x) override { return apply_activation(x, kind_); }
  ActivationKind kind() const { return kind_; }

 private:
  ActivationKind kind_;
};

// Fixed per-feature standardisation of x [N, F]: (x − mean) / std, with buffers mean (0) and
// std (1) of shape [F] set from training data (set_statistics) and saved in checkpoints. Gives
// inputs of very different units (metres, radians) the same scale. Gradients flow to x only.
// A feature whose training std is below min_std is only centred (its std is stored as 1), so a
// feature that barely varied in training is not blown up where it varies.
template <typename T>
class Standardize : public Layer<T> {
 public:
  explicit Standardize(Index features);
  Var<T> forward(const Var<T>& x) override;
  // y [N, F] -> y · std + mean (back to the data's units).
  Var<T> inverse(const Var<T>& y);
  // mean, stddev [F]; stddev entries below min_std are stored as 1.
  void set_statistics(const Tensor<T>& mean, const Tensor<T>& stddev, double min_std = 1e-4);
  const Tensor<T>& mean() const { return mean_->value; }
  const Tensor<T>& std() const { return std_->value; }

 private:
  std::string layer_name() const;  // "config.input" for buffers "config.input.mean" / ".std"
  Index features_;
  Buffer<T>* mean_;
  Buffer<T>* std_;
};

// [N, ...] -> [N, prod(...)].
template <typename T>
class Flatten : public Layer<T> {
 public:
  Var<T> forward(const Var<T>& x) override;
};

// [N, ...] -> [N, sample_shape...] (same element count per sample).
template <typename T>
class Reshape : public Layer<T> {
 public:
  explicit Reshape(std::vector<Index> sample_shape) : sample_shape_(std::move(sample_shape)) {}
  Var<T> forward(const Var<T>& x) override;

 private:
  std::vector<Index> sample_shape_;
};

// Layers applied in order; each is a named submodule.
template <typename T>
class Sequential : public Layer<T> {
 public:
  template <typename L>
  L* add(const std::string& name, std::unique_ptr<L> layer) {
    L* raw = this->add_module(name, std::move(layer));
    layers_.push_back(raw);
    return raw;
  }
  Var<T> forward(const Var<T>& x) override;
  size_t size() const { return layers_.size(); }
  Layer<T>& operator[](size_t i) { return *layers_[i]; }

 private:
  std::vector<Layer<T>*> layers_;
};

// A norm layer of the given kind for features [N, F] (sample shape {F}) or volumes (sample shape
// {C, D, H, W}); nullptr for NormKind::None.
template <typename T>
std::unique_ptr<Layer<T>> make_norm(NormKind kind, const Shape& sample_shape);

// Appends a linear (+ norm) + activation block to `seq` for each width of `widths`, named
// "<prefix>fc1", "<prefix>fc1_norm", "<prefix>fc1_act", "<prefix>fc2", ... Linear layers carry a bias
// only without a norm; weights are initialised for the activation (init_for).
// Returns the last width (or `in` if widths is empty).
template <typename T>
Index add_mlp_blocks(Sequential<T>& seq, const std::string& prefix, Index in, const std::vector<int>& widths,
                     NormKind norm, ActivationKind act, Rng& rng);

extern template class Linear<float>;
extern template class Linear<double>;
extern template class Conv3d<float>;
extern template class Conv3d<double>;
extern template class ConvTranspose3d<float>;
extern template class ConvTranspose3d<double>;
extern template class BatchNorm<float>;
extern template class BatchNorm<double>;
extern template class LayerNorm<float>;
extern template class LayerNorm<double>;
extern template class Standardize<float>;
extern template class Standardize<double>;
extern template class Flatten<float>;
extern template class Flatten<double>;
extern template class Reshape<float>;
extern template class Reshape<double>;
extern template class Sequential<float>;
extern template class Sequential<double>;

}  // namespace voxgrasp
