// The MAP planning objective on the tape.
#include "plan/objective.h"

#include <cmath>
#include <type_traits>

#include "core/error.h"
#include "core/ops_elementwise.h"
#include "core/ops_fused.h"
#include "core/ops_reduce.h"
#include "core/ops_shape.h"
#include "nn/grasp_condition.h"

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
    : PlanningObjective(net, {}, prior, options) {}

template <typename T>
PlanningObjective<T>::PlanningObjective(GraspSuccessNet<T>& net, const std::vector<GraspSuccessNet<T>*>& others,
                                        const GraspPrior<T>& prior, const ObjectiveOptions& options)
    : prior_(&prior), options_(options), dims_(net.config().theta_dim) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  std::vector<GraspSuccessNet<T>*> nets{&net};
  nets.insert(nets.end(), others.begin(), others.end());
  for (size_t k = 0; k < nets.size(); ++k) {
    GraspSuccessNet<T>* n = nets[k];
    VG_CHECK(n != nullptr, "objective: ensemble member " << k + 1 << " of " << nets.size() << " is null");
    const auto& a = n->config();
    const auto& b = net.config();
    VG_CHECK(a.theta_dim == b.theta_dim && a.encoder.latent == b.encoder.latent && a.size_dim == b.size_dim &&
                 a.grasp_vector_version == b.grasp_vector_version,
             "objective: ensemble member " << k + 1 << " of " << nets.size() << " takes " << a.theta_dim
                                           << "-D grasps (version " << a.grasp_vector_version << "), latent "
                                           << a.encoder.latent << ", condition " << a.size_dim << "; member 1 takes "
                                           << b.theta_dim << " (version " << b.grasp_vector_version << "), "
                                           << b.encoder.latent << ", " << b.size_dim);
    n->eval();
    n->set_requires_grad(false);
    Member m;
    m.net = n;
    m.object_branch = child_layer(*n, "object");
    m.config_branch = child_layer(*n, "config");
    m.head = child_layer(*n, "head");
    members_.push_back(std::move(m));
  }
  classifier_graphs_.resize(members_.size());
  theta_ = Tensor<T>(Shape{1, dims_});
  graph_theta_value_ = Tensor<double>(Shape{1, dims_});
}

template <typename T>
void PlanningObjective<T>::set_object(const Tensor<T>& features, const Tensor<T>& size, GraspType type) {
  const auto& cfg = members_.front().net->config();
  VG_CHECK(features.ndim() == 2 && features.dim(0) == 1 && features.dim(1) == cfg.encoder.latent,
           "objective: features " << features.shape() << ", expected [1," << cfg.encoder.latent << "]");
  VG_CHECK(size.size() == cfg.size_dim, "objective: size has " << size.size() << " values, expected " << cfg.size_dim);
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
  for (Index i = 0; i < size.size(); ++i) extent[i] = static_cast<double>(size[i]);
  const Tensor<T> sz = grasp_condition<T>(extent, static_cast<int>(type), cfg.size_dim, cfg.grasp_vector_version);
  for (Member& m : members_) {
    Tape<T> tape;
    NoGradGuard<T> guard(tape);
    Var<T> f = tape.constant(features);
    Var<T> in = sz.size() > 0 ? concat<T>({f, tape.constant(sz)}, 1) : f;
    m.object_out = m.object_branch->forward(in).value();
  }
  ready_ = true;
  record();
}

// Records cost(θ) for the current object at a generic θ (any value will do: the graph has no
// branch on θ), as the fused double graph when the net's structure allows it.
template <typename T>
void PlanningObjective<T>::record() {
  for (int i = 0; i < dims_; ++i) graph_theta_value_[i] = 0.05 * std::sin(1.7 * i + 0.3);
  graph_.clear();
  graph_theta_ = graph_.input(graph_theta_value_, true);
  // The members' logits, averaged (one member: its logit).
  fused_ = true;
  for (size_t k = 0; k < members_.size() && fused_; ++k) {
    const Var<double> l = classifier_graphs_[k].record(*members_[k].net, members_[k].object_out, graph_theta_);
    fused_ = l.valid();
    if (fused_) graph_logit_ = k == 0 ? l : graph_logit_ + l;
  }
  if (fused_ && members_.size() > 1) graph_logit_ = graph_logit_ * (1.0 / static_cast<double>(members_.size()));
  if (fused_) {
    // One node: −log σ(logit) − λ · log p(θ | z) (λ = 0: no prior node; a uniform prior's
    // log-density is a constant node).
    const Var<double> lp = options_.prior_weight == 0.0 ? graph_.constant(Tensor<double>(Shape{1}, 0.0))
                                                        : prior_->planning_log_density(graph_theta_);
    graph_cost_ = neg_log_posterior(graph_logit_, lp, options_.prior_weight);
    return;
  }
  graph_.clear();
  for (int i = 0; i < dims_; ++i) theta_[i] = static_cast<T>(graph_theta_value_[i]);
  tape_.clear();
  tape_theta_ = tape_.input(theta_, true);
  tape_logit_ = logit(tape_theta_);
  Var<T> nll = sum(softplus(neg(tape_logit_)));
  tape_cost_ = options_.prior_weight == 0.0 ? nll : nll - sum(prior_->log_density(tape_theta_)) * options_.prior_weight;
}

template <typename T>
void PlanningObjective<T>::replay(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  VG_CHECK(ready_, "objective: set_object() was not called");
  VG_CHECK(theta.size() == dims_, "objective: theta has " << theta.size() << " values, expected " << dims_);
  if (fused_) {
    for (int i = 0; i < dims_; ++i) graph_theta_value_[i] = theta[i];
    graph_.set_value(graph_theta_, graph_theta_value_);
    graph_.replay();
    if (!grad) return;
    graph_.backward(graph_cost_);
    grad->resize(dims_);
    graph_.copy_grad(graph_theta_, grad->data(), dims_);
    return;
  }
  load_theta(theta);
  tape_.set_value(tape_theta_, theta_);
  tape_.replay();
  if (!grad) return;
  tape_.backward(tape_cost_);
  grad->resize(dims_);
  const Tensor<T>& g = tape_.grad_buffer(tape_theta_.id());
  for (int i = 0; i < dims_; ++i) (*grad)[i] = static_cast<double>(g[i]);
}

template <typename T>
Var<T> PlanningObjective<T>::logit(const Var<T>& theta) {
  VG_CHECK(ready_, "objective: set_object() was not called");
  VG_CHECK(theta.ndim() == 2 && theta.dim(0) == 1 && theta.dim(1) == dims_,
           "objective: theta " << theta.shape() << ", expected [1," << dims_ << "]");
  Var<T> sum_logits = member_logit(members_[0], theta);
  for (size_t k = 1; k < members_.size(); ++k) sum_logits = sum_logits + member_logit(members_[k], theta);
  return members_.size() == 1 ? sum_logits : sum_logits * (1.0 / static_cast<double>(members_.size()));
}

template <typename T>
Var<T> PlanningObjective<T>::member_logit(const Member& m, const Var<T>& theta) {
  Tape<T>& tape = theta.tape();
  Var<T> obj = tape.constant(m.object_out);
  Var<T> cfg = m.config_branch->forward(theta);
  return m.head->forward(concat<T>({obj, cfg}, 1));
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
  replay(theta, grad);
  ++evaluations_;
  return fused_ ? graph_cost_.item() : static_cast<double>(tape_cost_.item());
}

template <typename T>
double PlanningObjective<T>::evaluate_on_tape(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  VG_CHECK(ready_, "objective: set_object() was not called");
  load_theta(theta);
  ++evaluations_;
  reference_.clear();
  if (!grad) {
    NoGradGuard<T> guard(reference_);
    return static_cast<double>(cost(reference_.input(theta_, false)).item());
  }
  Var<T> th = reference_.input(theta_, true);
  Var<T> c = cost(th);
  reference_.backward(c);
  const Tensor<T> g = reference_.grad(th);
  grad->resize(dims_);
  for (int i = 0; i < dims_; ++i) (*grad)[i] = static_cast<double>(g[i]);
  return static_cast<double>(c.item());
}

template <typename T>
double PlanningObjective<T>::logit(const Eigen::VectorXd& theta) {
  replay(theta, nullptr);
  return fused_ ? graph_logit_.item() : static_cast<double>(tape_logit_.item());
}

template <typename T>
double PlanningObjective<T>::success_probability(const Eigen::VectorXd& theta) {
  const double l = logit(theta);
  return 1.0 / (1.0 + std::exp(-l));
}

template class PlanningObjective<float>;
template class PlanningObjective<double>;

}  // namespace voxgrasp
