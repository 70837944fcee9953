// Mixture density network prior.
#include "nn/mdn.h"

#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/ops_elementwise.h"
#include "core/ops_fused.h"
#include "core/ops_loss.h"
#include "core/ops_reduce.h"
#include "core/ops_shape.h"

namespace voxgrasp {

double DiagonalMixture::log_density(const Eigen::VectorXd& theta) const {
  VG_CHECK(theta.size() == means.cols(),
           "mdn mixture: theta has " << theta.size() << " dims, expected " << means.cols());
  const double c = 0.5 * std::log(2.0 * M_PI);
  Eigen::VectorXd lp(components());
  for (int k = 0; k < components(); ++k) {
    const Eigen::ArrayXd z = (theta - means.row(k).transpose()).array() / scales.row(k).transpose().array();
    lp[k] = std::log(weights[k]) - 0.5 * z.square().sum() - scales.row(k).array().log().sum() -
            c * static_cast<double>(theta.size());
  }
  const double m = lp.maxCoeff();
  return m + std::log((lp.array() - m).exp().sum());
}

Eigen::VectorXd DiagonalMixture::sample(int component, Rng& rng) const {
  VG_CHECK(component >= 0 && component < components(),
           "mdn mixture: component " << component << " out of range [0, " << components() << ")");
  Eigen::VectorXd x(means.cols());
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = means(component, i) + scales(component, i) * rng.normal();
  return x;
}

int DiagonalMixture::overhead_component(int index) const {
  VG_CHECK(index >= 0 && index < means.cols(),
           "mdn mixture: index " << index << " out of range [0, " << means.cols() << ")");
  Eigen::Index k;
  means.col(index).maxCoeff(&k);
  return static_cast<int>(k);
}

int DiagonalMixture::side_component(int index) const {
  VG_CHECK(index >= 0 && index < means.cols(),
           "mdn mixture: index " << index << " out of range [0, " << means.cols() << ")");
  Eigen::Index k;
  means.col(index).minCoeff(&k);
  return static_cast<int>(k);
}

int DiagonalMixture::draw_component(bool upper, Rng& rng, int index) const {
  VG_CHECK(index >= 0 && index < means.cols(),
           "mdn mixture: index " << index << " out of range [0, " << means.cols() << ")");
  const double mid = 0.5 * (means.col(index).minCoeff() + means.col(index).maxCoeff());
  std::vector<int> group;
  for (int k = 0; k < components(); ++k)
    if ((means(k, index) > mid) == upper) group.push_back(k);
  const int k = draw_weighted(group, rng);
  if (k < 0) return upper ? overhead_component(index) : side_component(index);  // all means equal
  return k;
}

int DiagonalMixture::draw_weighted(const std::vector<int>& group, Rng& rng) const {
  double total = 0.0;
  for (int k : group) total += weights[k];
  if (group.empty() || !(total > 0.0)) return -1;
  double u = rng.uniform(0.0, total);
  for (int k : group) {
    u -= weights[k];
    if (u <= 0.0) return k;
  }
  return group.back();
}

template <typename T>
Mdn<T>::Mdn(const MdnConfig& config) : config_(config) {
  config.validate();
  Rng rng(config.seed);
  encoder_ = this->add_module("encoder", std::make_unique<VoxelEncoder<T>>(config.encoder));
  object_ = this->add_module("object", std::make_unique<Sequential<T>>());
  const Index k = config.components, d = config.theta_dim;
  if (config.standardize) {
    object_input_ = object_->add("input", std::make_unique<Standardize<T>>(config.object_input_dim()));
    theta_ = this->add_module("theta", std::make_unique<Standardize<T>>(k * d));
  }
  const Index w = add_mlp_blocks<T>(*object_, "", config.object_input_dim(), config.object_widths, config.norm,
                                    config.activation, rng);
  logits_ = this->add_module("logits", std::make_unique<Linear<T>>(w, k, rng, true, InitKind::Xavier));
  means_ = this->add_module("means", std::make_unique<Linear<T>>(w, k * d, rng, true, InitKind::Xavier));
  log_scales_ = this->add_module("log_scales", std::make_unique<Linear<T>>(w, k * d, rng, true, InitKind::Xavier));
  encoder_->train(false);
  encoder_->set_requires_grad(false);
}

template <typename T>
MdnOutput<T> Mdn<T>::forward_features(const Var<T>& features, const Var<T>& size) {
  VG_CHECK(features.ndim() == 2 && features.dim(1) == config_.encoder.latent,
           "mdn: features " << features.shape() << ", expected [B," << config_.encoder.latent << "]");
  VG_CHECK(size.ndim() == 2 && size.dim(0) == features.dim(0) && size.dim(1) == config_.condition_dim(),
           "mdn: size " << size.shape() << ", expected [" << features.dim(0) << "," << config_.condition_dim() << "]");
  Var<T> in;  // the object branch's input: the columns of [latent ‖ condition] that config_.inputs keeps
  switch (config_.inputs) {
    case MdnInputs::kObject: in = config_.condition_dim() > 0 ? concat<T>({features, size}, 1) : features; break;
    case MdnInputs::kSize: in = size; break;
    case MdnInputs::kType: in = slice_cols(size, config_.size_dim, 1); break;
  }
  Var<T> h = object_->forward(in);
  if (!theta_) return MdnOutput<T>{logits_->forward(h), means_->forward(h), log_scales_->forward(h)};
  // Standardised units back to θ's: μ = mean + std · m̂, log σ = log std + ŝ.
  Tensor<T> log_std(theta_->std().shape());
  for (Index i = 0; i < log_std.size(); ++i)
    log_std[i] = static_cast<T>(std::log(static_cast<double>(theta_->std()[i])));
  return MdnOutput<T>{logits_->forward(h), theta_->inverse(means_->forward(h)),
                      log_scales_->forward(h) + h.tape().constant(log_std)};
}

template <typename T>
void Mdn<T>::set_statistics(const Tensor<T>& object_mean, const Tensor<T>& object_std, const Tensor<T>& theta_mean,
                            const Tensor<T>& theta_std) {
  VG_CHECK(object_input_ && theta_, "mdn: set_statistics needs standardize: true");
  const Index k = config_.components, d = config_.theta_dim;
  VG_CHECK(
      theta_mean.shape() == Shape{d} && theta_std.shape() == Shape{d},
      "mdn: theta statistics " << theta_mean.shape() << " and " << theta_std.shape() << ", expected [" << d << "]");
  // The statistics of [latent ‖ condition]; the object branch keeps the columns config_.inputs names.
  const Index full = config_.encoder.latent + config_.condition_dim();
  VG_CHECK(object_mean.shape() == Shape{full} && object_std.shape() == Shape{full},
           "mdn: object statistics " << object_mean.shape() << " and " << object_std.shape() << ", expected [" << full
                                     << "]");
  const Index start = config_.object_input_start(), width = config_.object_input_dim();
  Tensor<T> in_mean(Shape{width}), in_std(Shape{width});
  for (Index j = 0; j < width; ++j) {
    in_mean[j] = object_mean[start + j];
    in_std[j] = object_std[start + j];
  }
  object_input_->set_statistics(in_mean, in_std);
  // The θ statistics, tiled over the K components.
  Tensor<T> mean(Shape{k * d}), stddev(Shape{k * d});
  for (Index c = 0; c < k; ++c)
    for (Index j = 0; j < d; ++j) {
      mean[c * d + j] = theta_mean[j];
      stddev[c * d + j] = theta_std[j];
    }
  theta_->set_statistics(mean, stddev);
}

template <typename T>
Var<T> Mdn<T>::encode(const Var<T>& voxels) {
  NoGradGuard<T> guard(voxels.tape());
  encoder_->train(false);
  return encoder_->forward(voxels);
}

template <typename T>
MdnOutput<T> Mdn<T>::forward(const Var<T>& voxels, const Var<T>& size) {
  return forward_features(encode(voxels), size);
}

template <typename T>
Var<T> Mdn<T>::log_density(const MdnOutput<T>& out, const Var<T>& theta) {
  const Index k_count = config_.components, d = config_.theta_dim;
  const Index b = out.logits.dim(0);
  VG_CHECK(theta.ndim() == 2 && theta.dim(0) == b && theta.dim(1) == d,
           "mdn: theta " << theta.shape() << ", expected [" << b << "," << d << "]");
  VG_CHECK(out.means.dim(1) == k_count * d && out.log_scales.dim(1) == k_count * d,
           "mdn: means " << out.means.shape() << " / log_scales " << out.log_scales.shape() << ", expected [" << b
                         << "," << k_count * d << "]");
  return gaussian_mixture_diag_log_density(theta, out.logits, out.means, out.log_scales);  // [B]
}

template <typename T>
Var<T> Mdn<T>::nll(const MdnOutput<T>& out, const Var<T>& theta) {
  return -mean(log_density(out, theta));
}

template <typename T>
std::vector<DiagonalMixture> Mdn<T>::mixtures(Tape<T>& tape, const Tensor<T>& features, const Tensor<T>& size) {
  tape.clear();
  NoGradGuard<T> guard(tape);
  MdnOutput<T> out = forward_features(tape.constant(features), tape.constant(size));
  const Index b = features.dim(0), k_count = config_.components, d = config_.theta_dim;
  const Tensor<T>& lg = out.logits.value();
  const Tensor<T>& mu = out.means.value();
  const Tensor<T>& ls = out.log_scales.value();
  std::vector<DiagonalMixture> mixes(static_cast<size_t>(b));
  for (Index i = 0; i < b; ++i) {
    DiagonalMixture& m = mixes[static_cast<size_t>(i)];
    m.weights.resize(k_count);
    m.means.resize(k_count, d);
    m.scales.resize(k_count, d);
    double mx = -1e300;
    for (Index k = 0; k < k_count; ++k) mx = std::max(mx, double(lg[i * k_count + k]));
    for (Index k = 0; k < k_count; ++k) m.weights[k] = std::exp(double(lg[i * k_count + k]) - mx);
    m.weights /= m.weights.sum();
    for (Index k = 0; k < k_count; ++k)
      for (Index j = 0; j < d; ++j) {
        const Index idx = i * k_count * d + k * d + j;
        m.means(k, j) = mu[idx];
        m.scales(k, j) = std::exp(double(ls[idx]));
      }
  }
  return mixes;
}

template <typename T>
std::vector<Parameter<T>*> Mdn<T>::trainable_parameters() {
  std::vector<Parameter<T>*> out;
  for (Module<T>* m : std::initializer_list<Module<T>*>{object_, logits_, means_, log_scales_}) {
    auto p = m->parameters();
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

template <typename T>
void Mdn<T>::train(bool on) {
  Module<T>::train(on);
  encoder_->train(false);
}

template class Mdn<float>;
template class Mdn<double>;

}  // namespace voxgrasp
