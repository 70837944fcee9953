// The MAP planning objective on the tape.
#include "plan/objective.h"

#include <cmath>
#include <type_traits>

#include "core/error.h"
#include "core/ops_elementwise.h"
#include "core/ops_reduce.h"
#include "core/ops_shape.h"

namespace voxgrasp {

bool ObjectiveOptions::IsValid(std::string* why) const {
  if (!(prior_weight >= 0.0) || !std::isfinite(prior_weight)) {
    if (why) *why = "objective: prior_weight is " + std::to_string(prior_weight) + ", expected >= 0";
    return false;
  }
  return true;
}

namespace {
template <typename T>
Layer<T>* child_layer(Module<T>& m, const std::string& name) {
  for (auto& [n, child] : m.children()) {
    if (n == name) {
      auto* layer = dynamic_cast<Layer<T>*>(child.get());
      VG_CHECK(layer, "objective: classifier submodule '" << name << "' is not a layer");
      return layer;
    }
  }
  VG_FAIL("objective: classifier has no submodule '" << name << "'");
}
}  // namespace

template <typename T>
PlanningObjective<T>::PlanningObjective(GraspSuccessNet<T>& net, const GraspPrior<T>& prior,
                                        const ObjectiveOptions& options)
    : net_(&net), prior_(&prior), options_(options), dims_(net.config().theta_dim) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  net.eval();
  net.set_requires_grad(false);
  object_branch_ = child_layer(net, "object");
  config_branch_ = child_layer(net, "config");
  head_ = child_layer(net, "head");
  theta_ = Tensor<T>(Shape{1, dims_});
  fusable_ = build_fused();
}

template <typename T>
void PlanningObjective<T>::set_object(const Tensor<T>& features, const Tensor<T>& size) {
  const auto& cfg = net_->config();
  VG_CHECK(features.ndim() == 2 && features.dim(0) == 1 && features.dim(1) == cfg.encoder.latent,
           "objective: features " << features.shape() << ", expected [1," << cfg.encoder.latent << "]");
  VG_CHECK(size.size() == cfg.size_dim, "objective: size has " << size.size() << " values, expected " << cfg.size_dim);
  Tensor<T> sz = size;
  sz.reshape(Shape{1, size.size()});
  Tape<T> tape;
  NoGradGuard<T> guard(tape);
  Var<T> f = tape.constant(features);
  Var<T> in = cfg.size_dim > 0 ? concat<T>({f, tape.constant(sz)}, 1) : f;
  object_out_ = object_branch_->forward(in).value();
  ready_ = true;
  fused_ok_ = false;
  if (!fusable_) return;
  // Object columns of the first head layer times the cached object output, once per object.
  Eigen::VectorXd obj(object_out_.size());
  for (Index i = 0; i < object_out_.size(); ++i) obj[i] = static_cast<double>(object_out_[i]);
  head_object_bias_ = head_first_obj_w_ * obj;
  // Probe: the fused path must reproduce the tape at a generic θ, else the tape is used.
  Eigen::VectorXd probe(dims_), g_tape, g_fused;
  for (int i = 0; i < dims_; ++i) probe[i] = 0.05 * std::sin(1.7 * i + 0.3);
  const double c_tape = evaluate_on_tape(probe, &g_tape);
  fused_ok_ = true;
  const double c_fused = evaluate(probe, &g_fused);
  evaluations_ -= 2;
  const double tol = std::is_same<T, float>::value ? 1e-3 : 1e-8;
  fused_ok_ = std::abs(c_tape - c_fused) <= tol * (1.0 + std::abs(c_tape)) &&
              (g_tape - g_fused).lpNorm<Eigen::Infinity>() <= tol * (1.0 + g_tape.lpNorm<Eigen::Infinity>());
}

namespace {
// Activation value and derivative (from z and a = act(z)).
inline double act_value(ActivationKind k, double z) {
  switch (k) {
    case ActivationKind::Elu: return z > 0 ? z : std::expm1(z);
    case ActivationKind::Relu: return z > 0 ? z : 0.0;
    case ActivationKind::Sigmoid: return 1.0 / (1.0 + std::exp(-z));
    case ActivationKind::Tanh: return std::tanh(z);
    case ActivationKind::Softplus: return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z));
    case ActivationKind::Identity: return z;
  }
  return z;
}
inline double act_derivative(ActivationKind k, double z, double a) {
  switch (k) {
    case ActivationKind::Elu: return z > 0 ? 1.0 : a + 1.0;
    case ActivationKind::Relu: return z > 0 ? 1.0 : 0.0;
    case ActivationKind::Sigmoid: return a * (1.0 - a);
    case ActivationKind::Tanh: return 1.0 - a * a;
    case ActivationKind::Softplus: return 1.0 / (1.0 + std::exp(-z));
    case ActivationKind::Identity: return 1.0;
  }
  return 1.0;
}
}  // namespace

// Reads a Sequential of [(Standardize)] [Linear, (BatchNorm), (Activation)]* into fused layers
// (a leading Standardize folds into the first Linear); false when the structure is anything else.
template <typename T>
bool PlanningObjective<T>::build_fused() {
  fused_.clear();
  for (Layer<T>* seq : {config_branch_, head_}) {
    const size_t before = fused_.size();
    const Standardize<T>* input = nullptr;
    for (auto& [name, child] : seq->children()) {
      Module<T>* m = child.get();
      if (auto* st = dynamic_cast<Standardize<T>*>(m)) {
        if (fused_.size() != before || input) return false;
        input = st;
      } else if (auto* lin = dynamic_cast<Linear<T>*>(m)) {
        FusedLayer f;
        const Tensor<T>& w = lin->weight().value;
        f.w.resize(lin->out_features(), lin->in_features());
        for (Index r = 0; r < lin->out_features(); ++r)
          for (Index c = 0; c < lin->in_features(); ++c) f.w(r, c) = static_cast<double>(w[r * lin->in_features() + c]);
        f.b = Eigen::VectorXd::Zero(lin->out_features());
        if (lin->bias())
          for (Index r = 0; r < lin->out_features(); ++r) f.b[r] = static_cast<double>(lin->bias()->value[r]);
        if (input && fused_.size() == before) {
          // W·((x − m) / s) + b = (W·diag(1/s))·x + (b − W·(m / s)).
          if (input->mean().size() != lin->in_features()) return false;
          for (Index c = 0; c < lin->in_features(); ++c) {
            const double inv = 1.0 / static_cast<double>(input->std()[c]);
            f.w.col(c) *= inv;
            f.b -= f.w.col(c) * static_cast<double>(input->mean()[c]);
          }
        }
        fused_.push_back(std::move(f));
      } else if (dynamic_cast<BatchNorm<T>*>(m)) {
        if (fused_.size() == before) return false;
        auto params = m->parameters();
        auto bufs = m->buffers();
        if (params.size() != 2 || bufs.size() != 2) return false;
        FusedLayer& f = fused_.back();
        const double eps = 1e-5;  // BatchNorm's default (make_norm); verified by the probe
        for (Index r = 0; r < f.w.rows(); ++r) {
          const double sc =
              static_cast<double>(params[0]->value[r]) / std::sqrt(static_cast<double>(bufs[1]->value[r]) + eps);
          f.w.row(r) *= sc;
          f.b[r] = sc * (f.b[r] - static_cast<double>(bufs[0]->value[r])) + static_cast<double>(params[1]->value[r]);
        }
      } else if (auto* act = dynamic_cast<Activation<T>*>(m)) {
        if (fused_.size() == before) return false;
        fused_.back().act = act->kind();
      } else {
        return false;
      }
    }
    if (seq == config_branch_) config_layers_ = static_cast<int>(fused_.size());
  }
  if (config_layers_ < 1 || fused_.size() < static_cast<size_t>(config_layers_) + 1) return false;
  FusedLayer& first = fused_[static_cast<size_t>(config_layers_)];
  const Index cfg_out = fused_[static_cast<size_t>(config_layers_ - 1)].w.rows();
  const Index obj_cols = first.w.cols() - cfg_out;
  if (obj_cols < 0 || fused_.back().w.rows() != 1) return false;
  head_first_obj_w_ = first.w.leftCols(obj_cols);
  Eigen::MatrixXd cfg_w = first.w.rightCols(cfg_out);
  first.w = cfg_w;
  for (FusedLayer& f : fused_) {
    f.z.resize(f.w.rows());
    f.a.resize(f.w.rows());
    f.g.resize(f.w.rows());
  }
  prior_grad_.resize(dims_);
  dlogit_.resize(dims_);
  return true;
}

template <typename T>
double PlanningObjective<T>::fused_logit(const Eigen::VectorXd& theta, Eigen::VectorXd* dlogit) {
  const Eigen::VectorXd* x = &theta;
  for (size_t l = 0; l < fused_.size(); ++l) {
    FusedLayer& f = fused_[l];
    f.z.noalias() = f.w * *x;
    f.z += f.b;
    if (l == static_cast<size_t>(config_layers_)) f.z += head_object_bias_;
    for (Index i = 0; i < f.z.size(); ++i) f.a[i] = act_value(f.act, f.z[i]);
    x = &f.a;
  }
  const double logit = fused_.back().a[0];
  if (!dlogit) return logit;
  // Backward: g = d logit / d a of each layer, pushed through act' and Wᵀ.
  fused_.back().g.setOnes();
  for (size_t l = fused_.size(); l-- > 0;) {
    FusedLayer& f = fused_[l];
    for (Index i = 0; i < f.z.size(); ++i) f.g[i] *= act_derivative(f.act, f.z[i], f.a[i]);
    if (l > 0) {
      fused_[l - 1].g.noalias() = f.w.transpose() * f.g;
    } else {
      dlogit->noalias() = f.w.transpose() * f.g;
    }
  }
  return logit;
}

template <typename T>
Var<T> PlanningObjective<T>::logit(const Var<T>& theta) {
  VG_CHECK(ready_, "objective: set_object() was not called");
  VG_CHECK(theta.ndim() == 2 && theta.dim(0) == 1 && theta.dim(1) == dims_,
           "objective: theta " << theta.shape() << ", expected [1," << dims_ << "]");
  Tape<T>& tape = theta.tape();
  Var<T> obj = tape.constant(object_out_);
  Var<T> cfg = config_branch_->forward(theta);
  return head_->forward(concat<T>({obj, cfg}, 1));
}

template <typename T>
Var<T> PlanningObjective<T>::cost(const Var<T>& theta) {
  Var<T> nll = sum(softplus(neg(logit(theta))));  // −log σ(logit)
  if (options_.prior_weight == 0.0) return nll;
  Var<T> lp = sum(prior_->log_density(theta));
  return nll - lp * options_.prior_weight;
}

template <typename T>
void PlanningObjective<T>::load_theta(const Eigen::VectorXd& theta) {
  VG_CHECK(theta.size() == dims_, "objective: theta has " << theta.size() << " values, expected " << dims_);
  for (int i = 0; i < dims_; ++i) theta_[i] = static_cast<T>(theta[i]);
}

template <typename T>
double PlanningObjective<T>::evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  if (!fused_ok_) return evaluate_on_tape(theta, grad);
  VG_CHECK(theta.size() == dims_, "objective: theta has " << theta.size() << " values, expected " << dims_);
  ++evaluations_;
  const double l = fused_logit(theta, grad ? &dlogit_ : nullptr);
  // softplus(−l) = −log σ(l); d/dl = −σ(−l).
  const double nll = l > 0 ? std::log1p(std::exp(-l)) : -l + std::log1p(std::exp(l));
  const double lambda = options_.prior_weight;
  if (!grad) return nll - (lambda != 0.0 ? lambda * prior_->log_density(theta) : 0.0);
  double lp = 0.0;
  grad->resize(dims_);
  *grad = (-1.0 / (1.0 + std::exp(l))) * dlogit_;
  if (lambda != 0.0) {
    lp = prior_->log_density_gradient(theta, &prior_grad_);
    *grad -= lambda * prior_grad_;
  }
  return nll - lambda * lp;
}

template <typename T>
double PlanningObjective<T>::evaluate_on_tape(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  load_theta(theta);
  ++evaluations_;
  tape_.clear();
  if (!grad) {
    NoGradGuard<T> guard(tape_);
    return static_cast<double>(cost(tape_.input(theta_, false)).item());
  }
  Var<T> th = tape_.input(theta_, true);
  Var<T> c = cost(th);
  tape_.backward(c);
  const Tensor<T> g = tape_.grad(th);
  grad->resize(dims_);
  for (int i = 0; i < dims_; ++i) (*grad)[i] = static_cast<double>(g[i]);
  return static_cast<double>(c.item());
}

template <typename T>
double PlanningObjective<T>::logit(const Eigen::VectorXd& theta) {
  load_theta(theta);
  tape_.clear();
  NoGradGuard<T> guard(tape_);
  return static_cast<double>(logit(tape_.input(theta_, false)).item());
}

template <typename T>
double PlanningObjective<T>::success_probability(const Eigen::VectorXd& theta) {
  const double l = logit(theta);
  return 1.0 / (1.0 + std::exp(-l));
}

template class PlanningObjective<float>;
template class PlanningObjective<double>;

}  // namespace voxgrasp
