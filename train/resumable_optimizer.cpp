#include "train/resumable_optimizer.h"

#include <cmath>

#include "core/error.h"

namespace voxgrasp {
namespace {

void check_grad(const Parameter<float>& p, const char* who) {
  VG_CHECK(p.grad.shape() == p.value.shape(), who << ": parameter '" << p.name << "' has grad shape "
                                                  << p.grad.shape() << ", value shape " << p.value.shape());
}

}  // namespace

bool OptimizerSettings::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (type != "sgd" && type != "adam") return fail("optimizer.type is '" + type + "', expected sgd or adam");
  if (!(lr > 0)) return fail("optimizer.lr must be > 0");
  if (!(momentum >= 0 && momentum < 1)) return fail("optimizer.momentum must be in [0, 1)");
  if (nesterov && momentum == 0) return fail("optimizer.nesterov needs momentum > 0");
  if (!(beta1 >= 0 && beta1 < 1 && beta2 >= 0 && beta2 < 1)) return fail("optimizer.beta1/beta2 must be in [0, 1)");
  if (!(eps > 0)) return fail("optimizer.eps must be > 0");
  if (!(weight_decay >= 0)) return fail("optimizer.weight_decay must be >= 0");
  if (schedule != "constant" && schedule != "step" && schedule != "multistep")
    return fail("optimizer.schedule is '" + schedule + "', expected constant, step or multistep");
  if (schedule == "step" && step_size < 1) return fail("optimizer.step_size must be >= 1");
  if (!(gamma > 0)) return fail("optimizer.gamma must be > 0");
  return true;
}

void OptimizerSettings::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

std::unique_ptr<LrSchedule> OptimizerSettings::make_schedule() const {
  validate();
  if (schedule == "step") return std::make_unique<StepLr>(lr, step_size, gamma);
  if (schedule == "multistep") return std::make_unique<MultiStepLr>(lr, milestones, gamma);
  return std::make_unique<ConstantLr>(lr);
}

ResumableSgd::ResumableSgd(std::vector<Parameter<float>*> params, const SgdOptions& options)
    : ResumableOptimizer(std::move(params), options.lr), opt_(options) {
  for (auto* p : params_) velocity_.emplace_back(Tensor<float>::zeros(p->value.shape()));
}

void ResumableSgd::step() {
  const float lr = static_cast<float>(lr_), mu = static_cast<float>(opt_.momentum),
              wd = static_cast<float>(opt_.weight_decay);
  for (size_t i = 0; i < params_.size(); ++i) {
    Parameter<float>& p = *params_[i];
    check_grad(p, "sgd");
    float* w = p.value.data();
    const float* g = p.grad.data();
    float* v = velocity_[i].data();
    const Index n = p.value.size();
    for (Index j = 0; j < n; ++j) {
      const float gj = g[j] + wd * w[j];
      v[j] = mu * v[j] + gj;
      w[j] -= lr * (opt_.nesterov ? gj + mu * v[j] : v[j]);
    }
  }
  ++steps_;
}

std::vector<Tensor<float>*> ResumableSgd::state() {
  std::vector<Tensor<float>*> s;
  for (auto& v : velocity_) s.push_back(&v);
  return s;
}

ResumableAdam::ResumableAdam(std::vector<Parameter<float>*> params, const AdamOptions& options)
    : ResumableOptimizer(std::move(params), options.lr), opt_(options) {
  for (auto* p : params_) {
    m_.emplace_back(Tensor<float>::zeros(p->value.shape()));
    v_.emplace_back(Tensor<float>::zeros(p->value.shape()));
  }
}

void ResumableAdam::step() {
  ++steps_;
  const double t = static_cast<double>(steps_);
  const double bc1 = 1.0 - std::pow(opt_.beta1, t), bc2 = 1.0 - std::pow(opt_.beta2, t);
  const float step = static_cast<float>(lr_ / bc1);
  const float b1 = static_cast<float>(opt_.beta1), b2 = static_cast<float>(opt_.beta2);
  const float inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(bc2));
  const float eps = static_cast<float>(opt_.eps), wd = static_cast<float>(opt_.weight_decay);
  for (size_t i = 0; i < params_.size(); ++i) {
    Parameter<float>& p = *params_[i];
    check_grad(p, "adam");
    float* w = p.value.data();
    const float* g = p.grad.data();
    float* m = m_[i].data();
    float* v = v_[i].data();
    const Index n = p.value.size();
    for (Index j = 0; j < n; ++j) {
      const float gj = g[j] + wd * w[j];
      m[j] = b1 * m[j] + (1.0f - b1) * gj;
      v[j] = b2 * v[j] + (1.0f - b2) * gj * gj;
      w[j] -= step * m[j] / (std::sqrt(v[j]) * inv_sqrt_bc2 + eps);
    }
  }
}

std::vector<Tensor<float>*> ResumableAdam::state() {
  std::vector<Tensor<float>*> s;
  for (auto& m : m_) s.push_back(&m);
  for (auto& v : v_) s.push_back(&v);
  return s;
}

std::unique_ptr<ResumableOptimizer> make_resumable_optimizer(const OptimizerSettings& s,
                                                             std::vector<Parameter<float>*> params) {
  s.validate();
  if (s.type == "sgd") {
    SgdOptions o;
    o.lr = s.lr;
    o.momentum = s.momentum;
    o.nesterov = s.nesterov;
    o.weight_decay = s.weight_decay;
    return std::make_unique<ResumableSgd>(std::move(params), o);
  }
  AdamOptions o;
  o.lr = s.lr;
  o.beta1 = s.beta1;
  o.beta2 = s.beta2;
  o.eps = s.eps;
  o.weight_decay = s.weight_decay;
  return std::make_unique<ResumableAdam>(std::move(params), o);
}

}  // namespace voxgrasp
