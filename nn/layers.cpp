// Layers over core's ops.
#include "nn/layers.h"

#include <cmath>

#include "core/error.h"
#include "core/ops_elementwise.h"
#include "core/ops_linalg.h"
#include "core/ops_norm.h"
#include "core/ops_shape.h"

namespace voxgrasp {

// ---- Linear ----
template <typename T>
Linear<T>::Linear(Index in, Index out, Rng& rng, bool bias, InitKind init) : in_(in), out_(out) {
  VG_CHECK(in > 0 && out > 0, "linear: sizes " << in << " -> " << out << ", expected > 0");
  weight_ = &this->add_parameter("weight", init_weight<T>(init, Shape{out, in}, in, out, rng));
  if (bias) bias_ = &this->add_parameter("bias", Tensor<T>::zeros(Shape{out}));
}

template <typename T>
Var<T> Linear<T>::forward(const Var<T>& x) {
  VG_CHECK(x.ndim() == 2 && x.dim(1) == in_,
           "linear " << weight_->name << ": input " << x.shape() << ", expected [N," << in_ << "]");
  Tape<T>& tape = x.tape();
  if (bias_) return linear(x, this->leaf(tape, *weight_), this->leaf(tape, *bias_));
  return linear(x, this->leaf(tape, *weight_));
}

// ---- Conv3d ----
template <typename T>
Conv3d<T>::Conv3d(Index in_channels, Index out_channels, int kernel, const Conv3dOptions& opt, Rng& rng, bool bias,
                  InitKind init)
    : cin_(in_channels), cout_(out_channels), kernel_(kernel), opt_(opt) {
  VG_CHECK(cin_ > 0 && cout_ > 0 && kernel > 0,
           "conv3d: channels " << cin_ << " -> " << cout_ << ", kernel " << kernel << ", expected > 0");
  const Index k3 = static_cast<Index>(kernel) * kernel * kernel;
  weight_ = &this->add_parameter(
      "weight", init_weight<T>(init, Shape{cout_, cin_, kernel, kernel, kernel}, cin_ * k3, cout_ * k3, rng));
  if (bias) bias_ = &this->add_parameter("bias", Tensor<T>::zeros(Shape{cout_}));
}

template <typename T>
Var<T> Conv3d<T>::forward(const Var<T>& x) {
  VG_CHECK(x.ndim() == 5 && x.dim(1) == cin_,
           "conv3d " << weight_->name << ": input " << x.shape() << ", expected [B," << cin_ << ",D,H,W]");
  Tape<T>& tape = x.tape();
  if (bias_) return conv3d(x, this->leaf(tape, *weight_), this->leaf(tape, *bias_), opt_);
  return conv3d(x, this->leaf(tape, *weight_), opt_);
}

template <typename T>
Index Conv3d<T>::output_size(Index in) const {
  return conv_output_dim(in, kernel_, opt_).out;
}

// ---- ConvTranspose3d ----
template <typename T>
ConvTranspose3d<T>::ConvTranspose3d(Index in_channels, Index out_channels, int kernel,
                                    const ConvTranspose3dOptions& opt, Rng& rng, bool bias, InitKind init)
    : cin_(in_channels), cout_(out_channels), kernel_(kernel), opt_(opt) {
  VG_CHECK(cin_ > 0 && cout_ > 0 && kernel > 0 && opt.stride > 0,
           "conv_transpose3d: channels " << cin_ << " -> " << cout_ << ", kernel " << kernel << ", stride "
                                         << opt.stride << ", expected > 0");
  const Index k3 = static_cast<Index>(kernel) * kernel * kernel;
  const Index s3 = static_cast<Index>(opt.stride) * opt.stride * opt.stride;
  // Each output voxel receives about cin·k³/s³ input contributions.
  const Index fan_in = std::max<Index>(1, cin_ * k3 / s3);
  const Index fan_out = std::max<Index>(1, cout_ * k3 / s3);
  weight_ = &this->add_parameter(
      "weight", init_weight<T>(init, Shape{cin_, cout_, kernel, kernel, kernel}, fan_in, fan_out, rng));
  if (bias) bias_ = &this->add_parameter("bias", Tensor<T>::zeros(Shape{cout_}));
}

template <typename T>
Var<T> ConvTranspose3d<T>::forward(const Var<T>& x) {
  VG_CHECK(x.ndim() == 5 && x.dim(1) == cin_,
           "conv_transpose3d " << weight_->name << ": input " << x.shape() << ", expected [B," << cin_ << ",D,H,W]");
  Tape<T>& tape = x.tape();
  if (bias_) return conv_transpose3d(x, this->leaf(tape, *weight_), this->leaf(tape, *bias_), opt_);
  return conv_transpose3d(x, this->leaf(tape, *weight_), opt_);
}

template <typename T>
Index ConvTranspose3d<T>::output_size(Index in) const {
  return (in - 1) * opt_.stride + kernel_ - 2 * opt_.pad;
}

// ---- BatchNorm ----
template <typename T>
BatchNorm<T>::BatchNorm(Index channels, double momentum, double eps)
    : channels_(channels), momentum_(momentum), eps_(eps) {
  VG_CHECK(channels > 0, "batch_norm: " << channels << " channels, expected > 0");
  VG_CHECK(momentum > 0.0 && momentum <= 1.0, "batch_norm: momentum " << momentum << ", expected in (0, 1]");
  gamma_ = &this->add_parameter("gamma", Tensor<T>::ones(Shape{channels}));
  beta_ = &this->add_parameter("beta", Tensor<T>::zeros(Shape{channels}));
  running_mean_ = &this->add_buffer("running_mean", Tensor<T>::zeros(Shape{channels}));
  running_var_ = &this->add_buffer("running_var", Tensor<T>::ones(Shape{channels}));
}

template <typename T>
Var<T> BatchNorm<T>::forward(const Var<T>& x) {
  VG_CHECK((x.ndim() == 2 || x.ndim() == 5) && x.dim(1) == channels_,
           "batch_norm " << gamma_->name << ": input " << x.shape() << ", expected [N," << channels_ << "] or [B,"
                         << channels_ << ",D,H,W]");
  BatchNormOptions opt;
  opt.training = this->is_training();
  opt.momentum = momentum_;
  opt.eps = eps_;
  Tape<T>& tape = x.tape();
  return batch_norm(x, this->leaf(tape, *gamma_), this->leaf(tape, *beta_), &running_mean_->value, &running_var_->value,
                    opt);
}

// ---- Standardize ----
template <typename T>
Standardize<T>::Standardize(Index features) : features_(features) {
  VG_CHECK(features > 0, "standardize: " << features << " features, expected > 0");
  mean_ = &this->add_buffer("mean", Tensor<T>::zeros(Shape{features}));
  std_ = &this->add_buffer("std", Tensor<T>::ones(Shape{features}));
}

template <typename T>
std::string Standardize<T>::layer_name() const {
  const std::string& n = mean_->name;
  return n.size() > 5 ? n.substr(0, n.size() - 5) : std::string("standardize");
}

template <typename T>
Var<T> Standardize<T>::forward(const Var<T>& x) {
  VG_CHECK(x.ndim() == 2 && x.dim(1) == features_,
           layer_name() << ": input " << x.shape() << ", expected [N," << features_ << "]");
  Tape<T>& tape = x.tape();
  return (x - tape.constant(mean_->value)) / tape.constant(std_->value);
}

template <typename T>
Var<T> Standardize<T>::inverse(const Var<T>& y) {
  VG_CHECK(y.ndim() == 2 && y.dim(1) == features_,
           layer_name() << ": inverse of " << y.shape() << ", expected [N," << features_ << "]");
  Tape<T>& tape = y.tape();
  return y * tape.constant(std_->value) + tape.constant(mean_->value);
}

template <typename T>
void Standardize<T>::set_statistics(const Tensor<T>& mean, const Tensor<T>& stddev, double min_std) {
  VG_CHECK(mean.shape() == Shape{features_} && stddev.shape() == Shape{features_},
           layer_name() << ": statistics " << mean.shape() << " and " << stddev.shape() << ", expected [" << features_
                        << "]");
  for (Index i = 0; i < features_; ++i) {
    const double m = static_cast<double>(mean[i]), s = static_cast<double>(stddev[i]);
    VG_CHECK(std::isfinite(m) && std::isfinite(s), layer_name() << ": non-finite statistic for feature " << i);
    mean_->value[i] = mean[i];
    std_->value[i] = s < min_std ? T(1) : stddev[i];
  }
}

// ---- LayerNorm ----
template <typename T>
LayerNorm<T>::LayerNorm(const Shape& sample_shape, double eps) : sample_shape_(sample_shape), eps_(eps) {
  VG_CHECK(sample_shape.ndim() >= 1 && sample_shape.numel() > 1,
           "layer_norm: sample shape " << sample_shape << ", expected at least 2 elements");
  gamma_ = &this->add_parameter("gamma", Tensor<T>::ones(sample_shape));
  beta_ = &this->add_parameter("beta", Tensor<T>::zeros(sample_shape));
}

template <typename T>
Var<T> LayerNorm<T>::forward(const Var<T>& x) {
  bool ok = x.ndim() == sample_shape_.ndim() + 1;
  for (int i = 0; ok && i < sample_shape_.ndim(); ++i) ok = x.dim(i + 1) == sample_shape_[i];
  VG_CHECK(ok, "layer_norm " << gamma_->name << ": input " << x.shape() << ", expected [N] + " << sample_shape_);
  Tape<T>& tape = x.tape();
  return layer_norm(x, this->leaf(tape, *gamma_), this->leaf(tape, *beta_), eps_);
}

// ---- shape layers ----
template <typename T>
Var<T> Flatten<T>::forward(const Var<T>& x) {
  return flatten(x);
}

template <typename T>
Var<T> Reshape<T>::forward(const Var<T>& x) {
  std::vector<Index> dims{x.dim(0)};
  dims.insert(dims.end(), sample_shape_.begin(), sample_shape_.end());
  return reshape(x, Shape(dims));
}

template <typename T>
Var<T> Sequential<T>::forward(const Var<T>& x) {
  Var<T> h = x;
  for (Layer<T>* l : layers_) h = l->forward(h);
  return h;
}

template <typename T>
std::unique_ptr<Layer<T>> make_norm(NormKind kind, const Shape& sample_shape) {
  switch (kind) {
    case NormKind::Batch: return std::make_unique<BatchNorm<T>>(sample_shape[0]);
    case NormKind::Layer: return std::make_unique<LayerNorm<T>>(sample_shape);
    case NormKind::None: return nullptr;
  }
  return nullptr;
}

template <typename T>
Index add_mlp_blocks(Sequential<T>& seq, const std::string& prefix, Index in, const std::vector<int>& widths,
                     NormKind norm, ActivationKind act, Rng& rng) {
  Index width = in;
  for (size_t i = 0; i < widths.size(); ++i) {
    const std::string n = prefix + "fc" + std::to_string(i + 1);
    VG_CHECK(widths[i] > 0, "mlp " << prefix << ": width " << i << " is " << widths[i] << ", expected > 0");
    seq.add(n, std::make_unique<Linear<T>>(width, widths[i], rng, norm == NormKind::None, init_for(act)));
    width = widths[i];
    if (auto nl = make_norm<T>(norm, Shape{width})) seq.add(n + "_norm", std::move(nl));
    if (act != ActivationKind::Identity) seq.add(n + "_act", std::make_unique<Activation<T>>(act));
  }
  return width;
}

#define VG_NN_LAYERS(T)                                                                                          \
  template class Linear<T>;                                                                                      \
  template class Conv3d<T>;                                                                                      \
  template class ConvTranspose3d<T>;                                                                             \
  template class BatchNorm<T>;                                                                                   \
  template class LayerNorm<T>;                                                                                   \
  template class Standardize<T>;                                                                                 \
  template class Flatten<T>;                                                                                     \
  template class Reshape<T>;                                                                                     \
  template class Sequential<T>;                                                                                  \
  template std::unique_ptr<Layer<T>> make_norm<T>(NormKind, const Shape&);                                       \
  template Index add_mlp_blocks<T>(Sequential<T>&, const std::string&, Index, const std::vector<int>&, NormKind, \
                                   ActivationKind, Rng&);
VG_NN_LAYERS(float)
VG_NN_LAYERS(double)
#undef VG_NN_LAYERS

}  // namespace voxgrasp
