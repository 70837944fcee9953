// Grasp success network.
#include "nn/grasp_net.h"

#include "core/error.h"
#include "core/ops_elementwise.h"
#include "core/ops_loss.h"
#include "core/ops_reduce.h"
#include "core/ops_shape.h"

namespace voxgrasp {

template <typename T>
GraspSuccessNet<T>::GraspSuccessNet(const GraspNetConfig& config) : config_(config) {
  config.validate();
  Rng rng(config.seed);
  encoder_ = this->add_module("encoder", std::make_unique<VoxelEncoder<T>>(config.encoder));
  object_ = this->add_module("object", std::make_unique<Sequential<T>>());
  config_branch_ = this->add_module("config", std::make_unique<Sequential<T>>());
  head_ = this->add_module("head", std::make_unique<Sequential<T>>());
  if (config.standardize_inputs) {
    object_input_ =
        object_->add("input", std::make_unique<Standardize<T>>(config.encoder.latent + config.condition_dim()));
    theta_input_ = config_branch_->add("input", std::make_unique<Standardize<T>>(config.theta_dim));
  }
  const Index obj = add_mlp_blocks<T>(*object_, "", config.encoder.latent + config.condition_dim(),
                                      config.object_widths, config.norm, config.activation, rng);
  const Index cfg = add_mlp_blocks<T>(*config_branch_, "", config.theta_dim, config.config_widths, config.norm,
                                      config.activation, rng);
  const Index h = add_mlp_blocks<T>(*head_, "", obj + cfg, config.head_widths, config.norm, config.activation, rng);
  head_->add("logit", std::make_unique<Linear<T>>(h, 1, rng, true, InitKind::Xavier));
  encoder_->train(false);
  encoder_->set_requires_grad(false);
}

template <typename T>
Var<T> GraspSuccessNet<T>::forward_features(const Var<T>& features, const Var<T>& size, const Var<T>& theta) {
  const Index b = features.dim(0);
  VG_CHECK(features.ndim() == 2 && features.dim(1) == config_.encoder.latent,
           "classifier: features " << features.shape() << ", expected [B," << config_.encoder.latent << "]");
  VG_CHECK(size.ndim() == 2 && size.dim(0) == b && size.dim(1) == config_.condition_dim(),
           "classifier: size " << size.shape() << ", expected [" << b << "," << config_.condition_dim() << "]");
  VG_CHECK(theta.ndim() == 2 && theta.dim(0) == b && theta.dim(1) == config_.theta_dim,
           "classifier: theta " << theta.shape() << ", expected [" << b << "," << config_.theta_dim << "]");
  Var<T> obj_in = config_.condition_dim() > 0 ? concat<T>({features, size}, 1) : features;
  Var<T> obj = object_->forward(obj_in);
  Var<T> cfg = config_branch_->forward(theta);
  return head_->forward(concat<T>({obj, cfg}, 1));
}

template <typename T>
void GraspSuccessNet<T>::set_statistics(const Tensor<T>& object_mean, const Tensor<T>& object_std,
                                        const Tensor<T>& theta_mean, const Tensor<T>& theta_std) {
  VG_CHECK(object_input_ && theta_input_, "classifier: set_statistics needs standardize_inputs: true");
  object_input_->set_statistics(object_mean, object_std);
  theta_input_->set_statistics(theta_mean, theta_std);
}

template <typename T>
Var<T> GraspSuccessNet<T>::encode(const Var<T>& voxels) {
  NoGradGuard<T> guard(voxels.tape());
  encoder_->train(false);
  return encoder_->forward(voxels);
}

template <typename T>
Var<T> GraspSuccessNet<T>::forward(const Var<T>& voxels, const Var<T>& size, const Var<T>& theta) {
  return forward_features(encode(voxels), size, theta);
}

template <typename T>
Var<T> GraspSuccessNet<T>::log_success(const Var<T>& logits) {
  VG_CHECK(logits.ndim() == 2 && logits.dim(1) == 1,
           "classifier log_success: logits " << logits.shape() << ", expected [B,1]");
  return reshape(-softplus(-logits), Shape{logits.dim(0)});
}

template <typename T>
Var<T> GraspSuccessNet<T>::loss(const Var<T>& logits, const Var<T>& labels) {
  Var<T> y = labels.ndim() == 1 ? reshape(labels, Shape{labels.dim(0), 1}) : labels;
  VG_CHECK(y.shape() == logits.shape(),
           "classifier loss: labels " << labels.shape() << ", expected " << logits.shape());
  return sigmoid_cross_entropy(logits, y, Reduction::Mean, config_.pos_weight);
}

template <typename T>
Tensor<T> GraspSuccessNet<T>::logit_gradient(Tape<T>& tape, const Tensor<T>& features, const Tensor<T>& size,
                                             const Tensor<T>& theta, Tensor<T>* logits) {
  tape.clear();
  Var<T> th = tape.input(theta, true);
  Var<T> out = forward_features(tape.constant(features), tape.constant(size), th);
  // Rows are independent (eval-mode norms), so d Σ_b logit_b / dθ gives every row's gradient.
  Var<T> total = sum(out);
  tape.backward(total);
  if (logits) {
    *logits = out.value();
    logits->reshape(Shape{out.dim(0)});
  }
  return tape.grad(th);
}

template <typename T>
std::vector<Parameter<T>*> GraspSuccessNet<T>::trainable_parameters() {
  std::vector<Parameter<T>*> out;
  for (Sequential<T>* m : {object_, config_branch_, head_}) {
    auto p = m->parameters();
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

template <typename T>
void GraspSuccessNet<T>::train(bool on) {
  Module<T>::train(on);
  encoder_->train(false);
}

template <typename T>
bool GraspSuccessNet<T>::same_encoder(GraspSuccessNet& other) {
  const auto pa = encoder_->parameters(), pb = other.encoder().parameters();
  const auto ba = encoder_->buffers(), bb = other.encoder().buffers();
  if (pa.size() != pb.size() || ba.size() != bb.size()) return false;
  auto same = [](const Tensor<T>& x, const Tensor<T>& y) {
    if (x.shape() != y.shape()) return false;
    for (Index i = 0; i < x.size(); ++i)
      if (x[i] != y[i]) return false;
    return true;
  };
  for (size_t i = 0; i < pa.size(); ++i)
    if (!same(pa[i]->value, pb[i]->value)) return false;
  for (size_t i = 0; i < ba.size(); ++i)
    if (!same(ba[i]->value, bb[i]->value)) return false;
  return true;
}

template class GraspSuccessNet<float>;
template class GraspSuccessNet<double>;

}  // namespace voxgrasp
