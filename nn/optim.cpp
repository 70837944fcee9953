// SGD with momentum / Nesterov and Adam.
#include "nn/optim.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "core/config_keys.h"
#include "core/error.h"

namespace voxgrasp {
namespace {

template <typename T>
void check_params(const std::vector<Parameter<T>*>& params, const char* who) {
  VG_CHECK(!params.empty(), who << ": no parameters to optimise");
  for (size_t i = 0; i < params.size(); ++i) VG_CHECK(params[i] != nullptr, who << ": parameter " << i << " is null");
}

template <typename T>
void check_grad(const Parameter<T>& p, const char* who) {
  VG_CHECK(p.grad.shape() == p.value.shape(),
           who << ": parameter '" << p.name << "' grad " << p.grad.shape() << ", value " << p.value.shape());
}

}  // namespace

template <typename T>
Optimizer<T>::Optimizer(std::vector<Parameter<T>*> params, double lr) : params_(std::move(params)), lr_(lr) {
  set_lr(lr);
}

template <typename T>
void Optimizer<T>::zero_grad() {
  for (Parameter<T>* p : params_) p->zero_grad();
}

template <typename T>
void Optimizer<T>::set_lr(double lr) {
  VG_CHECK(lr >= 0.0 && std::isfinite(lr), "optimizer: learning rate " << lr << ", expected >= 0");
  lr_ = lr;
}

bool SgdOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(lr >= 0.0)) os << "sgd: lr is " << lr << ", expected >= 0";
  else if (!(momentum >= 0.0 && momentum < 1.0)) os << "sgd: momentum is " << momentum << ", expected in [0, 1)";
  else if (nesterov && momentum == 0.0) os << "sgd: nesterov needs momentum > 0";
  else if (!(weight_decay >= 0.0)) os << "sgd: weight_decay is " << weight_decay << ", expected >= 0";
  if (os.tellp() > 0) {
    if (why) *why = os.str();
    return false;
  }
  return true;
}

template <typename T>
Sgd<T>::Sgd(std::vector<Parameter<T>*> params, const SgdOptions& options)
    : Optimizer<T>(std::move(params), options.lr), opt_(options) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  check_params(this->params_, "sgd");
  if (opt_.momentum > 0.0)
    for (Parameter<T>* p : this->params_) velocity_.push_back(Tensor<T>::zeros(p->value.shape()));
}

template <typename T>
void Sgd<T>::step() {
  const T lr = static_cast<T>(this->lr_), mu = static_cast<T>(opt_.momentum), wd = static_cast<T>(opt_.weight_decay);
  for (size_t i = 0; i < this->params_.size(); ++i) {
    Parameter<T>& p = *this->params_[i];
    check_grad(p, "sgd");
    T* w = p.value.data();
    const T* g = p.grad.data();
    const Index n = p.value.size();
    if (opt_.momentum == 0.0) {
      for (Index j = 0; j < n; ++j) w[j] -= lr * (g[j] + wd * w[j]);
      continue;
    }
    T* v = velocity_[i].data();
    for (Index j = 0; j < n; ++j) {
      const T gj = g[j] + wd * w[j];
      v[j] = mu * v[j] + gj;
      w[j] -= lr * (opt_.nesterov ? gj + mu * v[j] : v[j]);
    }
  }
  ++this->steps_;
}

template <typename T>
std::vector<Tensor<T>*> Sgd<T>::state() {
  std::vector<Tensor<T>*> s;
  for (auto& v : velocity_) s.push_back(&v);
  return s;
}

bool AdamOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(lr >= 0.0)) os << "adam: lr is " << lr << ", expected >= 0";
  else if (!(beta1 >= 0.0 && beta1 < 1.0)) os << "adam: beta1 is " << beta1 << ", expected in [0, 1)";
  else if (!(beta2 >= 0.0 && beta2 < 1.0)) os << "adam: beta2 is " << beta2 << ", expected in [0, 1)";
  else if (!(eps > 0.0)) os << "adam: eps is " << eps << ", expected > 0";
  else if (!(weight_decay >= 0.0)) os << "adam: weight_decay is " << weight_decay << ", expected >= 0";
  if (os.tellp() > 0) {
    if (why) *why = os.str();
    return false;
  }
  return true;
}

template <typename T>
Adam<T>::Adam(std::vector<Parameter<T>*> params, const AdamOptions& options)
    : Optimizer<T>(std::move(params), options.lr), opt_(options) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  check_params(this->params_, "adam");
  for (Parameter<T>* p : this->params_) {
    m_.push_back(Tensor<T>::zeros(p->value.shape()));
    v_.push_back(Tensor<T>::zeros(p->value.shape()));
  }
}

template <typename T>
void Adam<T>::step() {
  ++this->steps_;
  const double t = static_cast<double>(this->steps_);
  const double bc1 = 1.0 - std::pow(opt_.beta1, t), bc2 = 1.0 - std::pow(opt_.beta2, t);
  const T step = static_cast<T>(this->lr_ / bc1);
  const T b1 = static_cast<T>(opt_.beta1), b2 = static_cast<T>(opt_.beta2);
  const T inv_sqrt_bc2 = static_cast<T>(1.0 / std::sqrt(bc2));
  const T eps = static_cast<T>(opt_.eps), wd = static_cast<T>(opt_.weight_decay);
  const T decay = static_cast<T>(this->lr_ * opt_.weight_decay);
  for (size_t i = 0; i < this->params_.size(); ++i) {
    Parameter<T>& p = *this->params_[i];
    check_grad(p, "adam");
    T* w = p.value.data();
    const T* g = p.grad.data();
    T* m = m_[i].data();
    T* v = v_[i].data();
    const Index n = p.value.size();
    for (Index j = 0; j < n; ++j) {
      const T gj = opt_.decoupled ? g[j] : g[j] + wd * w[j];
      if (opt_.decoupled) w[j] -= decay * w[j];
      m[j] = b1 * m[j] + (T(1) - b1) * gj;
      v[j] = b2 * v[j] + (T(1) - b2) * gj * gj;
      w[j] -= step * m[j] / (std::sqrt(v[j]) * inv_sqrt_bc2 + eps);
    }
  }
}

template <typename T>
std::vector<Tensor<T>*> Adam<T>::state() {
  std::vector<Tensor<T>*> s;
  for (auto& m : m_) s.push_back(&m);
  for (auto& v : v_) s.push_back(&v);
  return s;
}

template <typename T>
std::unique_ptr<Optimizer<T>> make_optimizer(const YAML::Node& node, std::vector<Parameter<T>*> params) {
  try {
    const std::string type = node["type"] ? node["type"].as<std::string>() : "sgd";
    const std::set<std::string> common{"type",       "lr",    "weight_decay", "schedule",  "step_size",
                                       "milestones", "gamma", "epochs",       "batch_size"};
    std::set<std::string> known = common;
    if (type == "sgd") known.insert({"momentum", "nesterov"});
    else if (type == "adam") known.insert({"beta1", "beta2", "eps", "decoupled"});
    else VG_FAIL("optimizer type '" << type << "' is unknown, expected sgd or adam");
    if (node.IsMap()) {
      std::vector<std::string> keys;
      for (const auto& kv : node) keys.push_back(kv.first.as<std::string>());
      check_known_keys(keys, known, "optimizer " + type);
    }
    auto get = [&](const char* key, double def) { return node[key] ? node[key].as<double>() : def; };
    if (type == "sgd") {
      SgdOptions o;
      o.lr = get("lr", o.lr);
      o.momentum = get("momentum", o.momentum);
      o.nesterov = node["nesterov"] ? node["nesterov"].as<bool>() : o.nesterov;
      o.weight_decay = get("weight_decay", o.weight_decay);
      return std::make_unique<Sgd<T>>(std::move(params), o);
    }
    AdamOptions o;
    o.lr = get("lr", o.lr);
    o.beta1 = get("beta1", o.beta1);
    o.beta2 = get("beta2", o.beta2);
    o.eps = get("eps", o.eps);
    o.weight_decay = get("weight_decay", o.weight_decay);
    o.decoupled = node["decoupled"] ? node["decoupled"].as<bool>() : o.decoupled;
    return std::make_unique<Adam<T>>(std::move(params), o);
  } catch (const YAML::Exception& e) {
    VG_FAIL("optimizer config: " << e.what());
  }
}

template std::unique_ptr<Optimizer<float>> make_optimizer(const YAML::Node&, std::vector<Parameter<float>*>);
template std::unique_ptr<Optimizer<double>> make_optimizer(const YAML::Node&, std::vector<Parameter<double>*>);

template class Optimizer<float>;
template class Optimizer<double>;
template class Sgd<float>;
template class Sgd<double>;
template class Adam<float>;
template class Adam<double>;

}  // namespace voxgrasp
