// Mixture density network prior p(θ | z): object branch [latent ‖ size] → 128 → 32 (ReLU) (or only
// the size, or only the grasp type: MdnConfig::inputs), then
// K logits, K×D means and K×D log-scales of diagonal Gaussians over the grasp configuration θ
// (DESIGN.md "The networks"). With standardize the input is standardised and the output layers
// predict standardised values, which forward_features turns back into θ units (statistics from
// set_statistics, saved in the checkpoint). Like the grasp success net it holds a frozen encoder
// ("encoder.*").
//
//   Mdn<float> mdn(MdnConfig{});
//   MdnOutput<float> out = mdn.forward_features(tape.constant(feat), tape.constant(size));
//   Var<float> loss = mdn.nll(out, tape.constant(theta));      // mean −log p(θ | z)
//   Var<float> lp = mdn.log_density(out, tape.input(theta));   // [B], differentiable in θ
//   auto mix = mdn.mixtures(tape, feat, size);                  // plain numbers, one per object
//   Eigen::VectorXd theta0 = mix[0].sample(mix[0].overhead_component(), rng);
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/random.h"
#include "nn/layers.h"
#include "nn/model_config.h"
#include "nn/voxel_autoencoder.h"

namespace voxgrasp {

// The MDN's outputs for a batch: logits [B, K] (mixture weights = softmax), means [B, K·D] and
// log_scales [B, K·D] (component k in columns [k·D, (k+1)·D)), in θ units (radians, metres).
template <typename T>
struct MdnOutput {
  Var<T> logits;
  Var<T> means;
  Var<T> log_scales;
};

// One object's mixture of K diagonal Gaussians as plain numbers.
struct DiagonalMixture {
  Eigen::VectorXd weights;  // [K], sum 1
  Eigen::MatrixXd means;    // [K, D]
  Eigen::MatrixXd scales;   // [K, D] standard deviations

  int components() const { return static_cast<int>(weights.size()); }
  double log_density(const Eigen::VectorXd& theta) const;
  // One draw from component k.
  Eigen::VectorXd sample(int component, Rng& rng) const;
  // The component whose mean at `index` (palm z by default) is largest / smallest.
  int overhead_component(int index = 2) const;
  int side_component(int index = 2) const;
  // A component of the upper (overhead) or lower (side) group, drawn by weight within the group:
  // the groups split the components at the midpoint of the smallest and largest mean at `index`
  // (with K = 2: overhead_component() / side_component()).
  int draw_component(bool upper, Rng& rng, int index = 2) const;
  // One of `group` (component indices) drawn by weight; -1 when the group is empty or weighs 0.
  int draw_weighted(const std::vector<int>& group, Rng& rng) const;
};

template <typename T>
class Mdn : public Module<T> {
 public:
  static constexpr const char* kKind = "mdn";
  explicit Mdn(const MdnConfig& config);

  // features [B, latent], size [B, size_dim] -> the mixture parameters.
  MdnOutput<T> forward_features(const Var<T>& features, const Var<T>& size);
  // voxels [B, 1, G, G, G] through the frozen encoder (no gradient).
  MdnOutput<T> forward(const Var<T>& voxels, const Var<T>& size);
  Var<T> encode(const Var<T>& voxels);
  // log p(θ_b | z_b) for theta [B, D] -> [B].
  Var<T> log_density(const MdnOutput<T>& out, const Var<T>& theta);
  // Mean negative log-likelihood (scalar).
  Var<T> nll(const MdnOutput<T>& out, const Var<T>& theta);

  // Clears `tape` and evaluates the mixtures without gradients: one per row of features/size.
  std::vector<DiagonalMixture> mixtures(Tape<T>& tape, const Tensor<T>& features, const Tensor<T>& size);

  // Training-set mean and std of [latent ‖ condition] (the columns config().inputs keeps are used)
  // and of θ [theta_dim];
  // requires config().standardize.
  void set_statistics(const Tensor<T>& object_mean, const Tensor<T>& object_std, const Tensor<T>& theta_mean,
                      const Tensor<T>& theta_std);

  std::vector<Parameter<T>*> trainable_parameters();
  void train(bool on = true) override;

  VoxelEncoder<T>& encoder() { return *encoder_; }
  const MdnConfig& config() const { return config_; }
  std::string config_yaml() const { return to_yaml(config_); }

 private:
  MdnConfig config_;
  VoxelEncoder<T>* encoder_;
  Sequential<T>* object_;
  Linear<T>* logits_;
  Linear<T>* means_;
  Linear<T>* log_scales_;
  Standardize<T>* object_input_ = nullptr;  // null without standardize
  Standardize<T>* theta_ = nullptr;         // θ statistics tiled over the K components [K·D]
};

extern template class Mdn<float>;
extern template class Mdn<double>;

}  // namespace voxgrasp
