// Grasp success network p(y = 1 | θ, z): object branch [latent ‖ size] → 128 → 64, config
// branch θ → 14 → 8, head concat(72) → 64 → 32 → 1 logit (DESIGN.md "The networks"); with
// standardize_inputs each branch first standardises its input by training-set statistics
// (set_statistics, saved in the checkpoint). It holds a
// frozen voxel encoder ("encoder.*", always in eval mode, never on the gradient path) whose weights
// are copied from the trained autoencoder; training uses precomputed encoder features.
//
//   GraspSuccessNet<float> net(GraspNetConfig{});
//   net.encoder().copy_state_from(autoencoder.encoder());
//   Var<float> logits = net.forward_features(tape.constant(feat), tape.constant(size),
//                                            tape.constant(theta));   // [B, 1]
//   Var<float> loss = net.loss(logits, tape.constant(labels));        // labels [B, 1] in {0, 1}
//   Adam<float> opt(net.trainable_parameters(), {});
//
// Planner: theta = tape.input(θ) (requires grad) and tape.backward(logit) gives d logit / dθ;
// logit_gradient() wraps exactly that. For planning call eval() and set_requires_grad(false):
// no parameter gradients are computed, and threads may share the net, one tape each.
#pragma once

#include "nn/layers.h"
#include "nn/model_config.h"
#include "nn/voxel_autoencoder.h"

namespace voxgrasp {

template <typename T>
class GraspSuccessNet : public Module<T> {
 public:
  static constexpr const char* kKind = "classifier";
  explicit GraspSuccessNet(const GraspNetConfig& config);

  // features [B, latent] (encoder output), size [B, size_dim] (object extent, metres),
  // theta [B, theta_dim] (grasp configuration, object frame) -> logits [B, 1].
  Var<T> forward_features(const Var<T>& features, const Var<T>& size, const Var<T>& theta);
  // voxels [B, 1, G, G, G] through the frozen encoder (no gradient), then forward_features.
  Var<T> forward(const Var<T>& voxels, const Var<T>& size, const Var<T>& theta);
  // Frozen-encoder features [B, latent] of voxels (no gradient, eval mode).
  Var<T> encode(const Var<T>& voxels);
  // log p(y = 1 | θ, z) = −softplus(−logit) for logits [B, 1] -> [B] (the planner's objective term).
  static Var<T> log_success(const Var<T>& logits);
  // Mean sigmoid cross-entropy of logits [B, 1] against labels [B, 1] (or [B]) in {0, 1}.
  Var<T> loss(const Var<T>& logits, const Var<T>& labels);

  // Clears `tape`, evaluates logits for B configurations and backpropagates: returns
  // d logit_b / d θ_b [B, theta_dim]; logits [B] into *logits when given. Eval mode expected.
  Tensor<T> logit_gradient(Tape<T>& tape, const Tensor<T>& features, const Tensor<T>& size, const Tensor<T>& theta,
                           Tensor<T>* logits = nullptr);

  // Training-set mean and std of the object input [latent + size_dim] and of θ [theta_dim];
  // requires config().standardize_inputs.
  void set_statistics(const Tensor<T>& object_mean, const Tensor<T>& object_std, const Tensor<T>& theta_mean,
                      const Tensor<T>& theta_std);

  // Every parameter but the encoder's (what the optimizer trains).
  std::vector<Parameter<T>*> trainable_parameters();
  // Keeps the encoder in eval mode whatever `on` is.
  void train(bool on = true) override;

  VoxelEncoder<T>& encoder() { return *encoder_; }
  // Whether `other`'s encoder holds the same weights and statistics, bit for bit (the members of an
  // ensemble share one encoder's features).
  bool same_encoder(GraspSuccessNet& other);
  const GraspNetConfig& config() const { return config_; }
  std::string config_yaml() const { return to_yaml(config_); }

 private:
  GraspNetConfig config_;
  VoxelEncoder<T>* encoder_;
  Sequential<T>* object_;
  Sequential<T>* config_branch_;
  Sequential<T>* head_;
  Standardize<T>* object_input_ = nullptr;  // null without standardize_inputs
  Standardize<T>* theta_input_ = nullptr;
};

extern template class GraspSuccessNet<float>;
extern template class GraspSuccessNet<double>;

}  // namespace voxgrasp
