// Uniform, GMM and MDN grasp priors.
#include "plan/priors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/enum_names.h"
#include "core/error.h"
#include "core/ops_elementwise.h"
#include "core/ops_fused.h"
#include "core/ops_loss.h"
#include "core/ops_reduce.h"
#include "core/ops_shape.h"
#include "nn/gmm_tape.h"
#include "nn/grasp_condition.h"

namespace voxgrasp {

namespace {

constexpr EnumName<PriorKind> kPriorKindNames[] = {
    {PriorKind::kUniform, "uniform"}, {PriorKind::kGmm, "gmm"}, {PriorKind::kMdn, "mdn"}};

}  // namespace

const char* prior_kind_name(PriorKind kind) { return enum_name(kind, kPriorKindNames); }

PriorKind prior_kind_from_string(const std::string& name) {
  return enum_from_name(name, kPriorKindNames, "prior: unknown kind");
}

template <typename T>
void GraspPrior<T>::support(const Eigen::VectorXd& theta0, Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  const double inf = std::numeric_limits<double>::infinity();
  *lower = Eigen::VectorXd::Constant(theta0.size(), -inf);
  *upper = Eigen::VectorXd::Constant(theta0.size(), inf);
}

// ---- uniform ----

bool UniformPriorOptions::IsValid(std::string* why) const {
  if (!(position_delta > 0.0) || !(angle_delta > 0.0)) {
    if (why) {
      *why = "uniform prior: position_delta " + std::to_string(position_delta) + " and angle_delta " +
             std::to_string(angle_delta) + " must be positive";
    }
    return false;
  }
  return true;
}

template <typename T>
UniformPrior<T>::UniformPrior(std::shared_ptr<const HandModel> hand, const HeuristicPlannerOptions& heuristic,
                              const UniformPriorOptions& options)
    : planner_(hand, heuristic), options_(options), dims_(hand->grasp_dims()) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  log_constant_ = -3.0 * std::log(2.0 * options.position_delta) -
                  static_cast<double>(dims_ - 3) * std::log(2.0 * options.angle_delta);
  constant_ = Tensor<T>(Shape{1}, static_cast<T>(log_constant_));
}

template <typename T>
void UniformPrior<T>::set_object(const Tensor<T>& /*features*/, const Tensor<T>& size, GraspType type) {
  type_ = type;
  VG_CHECK(size.size() == 3, "uniform prior: size has " << size.size() << " values, expected 3");
  for (int i = 0; i < 3; ++i) size_[i] = static_cast<double>(size[i]);
  VG_CHECK(size_.minCoeff() > 0.0, "uniform prior: object size [" << size_.transpose() << "] m, expected positive");
}

template <typename T>
Var<T> UniformPrior<T>::log_density(const Var<T>& theta) const {
  VG_CHECK(theta.ndim() == 2 && theta.dim(0) == 1 && theta.dim(1) == dims_,
           "uniform prior: theta " << theta.shape() << ", expected [1," << dims_ << "]");
  return theta.tape().constant(constant_);
}

template <typename T>
Var<double> UniformPrior<T>::planning_log_density(const Var<double>& theta) const {
  VG_CHECK(theta.ndim() == 2 && theta.dim(0) == 1 && theta.dim(1) == dims_,
           "uniform prior: theta " << theta.shape() << ", expected [1," << dims_ << "]");
  return theta.tape().constant(Tensor<double>(Shape{1}, log_constant_));
}

template <typename T>
Eigen::VectorXd UniformPrior<T>::sample(Rng& rng) const {
  VG_CHECK(size_.minCoeff() > 0.0, "uniform prior: set_object() was not called");
  return planner_.sample(size_, rng, static_cast<int>(type_)).theta;
}

template <typename T>
void UniformPrior<T>::support(const Eigen::VectorXd& theta0, Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  *lower = theta0;
  *upper = theta0;
  for (Eigen::Index i = 0; i < theta0.size(); ++i) {
    const double d = i < 3 ? options_.position_delta : options_.angle_delta;
    (*lower)[i] -= d;
    (*upper)[i] += d;
  }
}

// ---- GMM ----

template <typename T>
GmmPrior<T>::GmmPrior(GraspGmm gmm) : gmm_(std::move(gmm)) {
  VG_CHECK(gmm_.mixtures.size() == (gmm_.grasp_vector_version >= 2 ? 2u : 1u),
           "gmm prior: " << gmm_.mixtures.size() << " mixtures for grasp vector version " << gmm_.grasp_vector_version);
  for (const Gmm& g : gmm_.mixtures) VG_CHECK(!g.empty(), "gmm prior: empty mixture");
}

namespace {

GraspGmm version_1(Gmm gmm) {
  GraspGmm g;
  g.grasp_vector_version = 1;
  g.mixtures.push_back(std::move(gmm));
  return g;
}

}  // namespace

template <typename T>
GmmPrior<T>::GmmPrior(Gmm gmm) : GmmPrior(version_1(std::move(gmm))) {}

template <typename T>
Var<double> GmmPrior<T>::planning_log_density(const Var<double>& theta) const {
  VG_CHECK(theta.ndim() == 2 && theta.dim(0) == 1 && theta.dim(1) == gmm_.dim(),
           "gmm prior: theta " << theta.shape() << ", expected [1," << gmm_.dim() << "]");
  return gmm_log_density(mixture(), theta);
}

template <typename T>
Var<T> GmmPrior<T>::log_density(const Var<T>& theta) const {
  VG_CHECK(theta.ndim() == 2 && theta.dim(0) == 1 && theta.dim(1) == gmm_.dim(),
           "gmm prior: theta " << theta.shape() << ", expected [1," << gmm_.dim() << "]");
  return gmm_log_density(mixture(), theta);
}

template <typename T>
Eigen::VectorXd GmmPrior<T>::sample(Rng& rng) const {
  const Gmm& g = mixture();
  if (gmm_.grasp_vector_version >= 2) return g.sample(rng);  // a component by weight, then a draw
  return g.sample(type_ == GraspType::kOverhead ? g.overhead_component() : g.side_component(), rng);
}

// ---- MDN ----

template <typename T>
MdnPrior<T>::MdnPrior(Mdn<T>& mdn, const Eigen::Vector3d& palm_normal) : mdn_(&mdn), palm_normal_(palm_normal) {
  mdn_->eval();
  mdn_->set_requires_grad(false);
}

template <typename T>
void MdnPrior<T>::set_object(const Tensor<T>& features, const Tensor<T>& size, GraspType type) {
  VG_CHECK(features.ndim() == 2 && features.dim(0) == 1,
           "mdn prior: features " << features.shape() << ", expected [1, latent]");
  VG_CHECK(size.size() == 3, "mdn prior: size has " << size.size() << " values, expected 3");
  type_ = type;
  const MdnConfig& cfg = mdn_->config();
  const Tensor<T> sz = grasp_condition<T>(
      Eigen::Vector3d(static_cast<double>(size[0]), static_cast<double>(size[1]), static_cast<double>(size[2])),
      static_cast<int>(type), cfg.size_dim, cfg.grasp_vector_version);
  Tape<T> tape;
  {
    NoGradGuard<T> guard(tape);
    MdnOutput<T> out = mdn_->forward_features(tape.constant(features), tape.constant(sz));
    logits_ = out.logits.value();
    means_ = out.means.value();
    log_scales_ = out.log_scales.value();
  }
  mixture_ = mdn_->mixtures(tape, features, sz).at(0);
  // Version 1: components grouped by where their mean turns the palm normal (overhead:
  // downwards; version 1's angles are absolute).
  side_group_.clear();
  overhead_group_.clear();
  if (cfg.grasp_vector_version < 2 && palm_normal_.squaredNorm() > 0.0) {
    const Eigen::Vector3d n = palm_normal_.normalized();
    for (int k = 0; k < mixture_.components(); ++k) {
      const Eigen::VectorXd m = mixture_.means.row(k).transpose();
      const double down = (rotation_from_rpy(m[3], m[4], m[5]) * n).z();
      (down < -std::sqrt(0.5) ? overhead_group_ : side_group_).push_back(k);
    }
  }
  ready_ = true;
}

template <typename T>
Var<T> MdnPrior<T>::log_density(const Var<T>& theta) const {
  VG_CHECK(ready_, "mdn prior: set_object() was not called");
  Tape<T>& tape = theta.tape();
  MdnOutput<T> out{tape.constant(logits_), tape.constant(means_), tape.constant(log_scales_)};
  return mdn_->log_density(out, theta);
}

template <typename T>
double MdnPrior<T>::log_density(const Eigen::VectorXd& theta) const {
  VG_CHECK(ready_, "mdn prior: set_object() was not called");
  return mixture_.log_density(theta);
}

template <typename T>
Var<double> MdnPrior<T>::planning_log_density(const Var<double>& theta) const {
  VG_CHECK(ready_, "mdn prior: set_object() was not called");
  VG_CHECK(theta.ndim() == 2 && theta.dim(0) == 1 && theta.dim(1) == mdn_->config().theta_dim,
           "mdn prior: theta " << theta.shape() << ", expected [1," << mdn_->config().theta_dim << "]");
  Tape<double>& tape = theta.tape();
  auto constant = [&](const Tensor<T>& t) {
    Tensor<double> d(t.shape());
    for (Index i = 0; i < t.size(); ++i) d[i] = static_cast<double>(t[i]);
    return tape.constant(d);
  };
  return gaussian_mixture_diag_log_density(theta, constant(logits_), constant(means_), constant(log_scales_));
}

template <typename T>
Eigen::VectorXd MdnPrior<T>::sample(Rng& rng) const {
  VG_CHECK(ready_, "mdn prior: set_object() was not called");
  if (mdn_->config().grasp_vector_version >= 2) {  // the mixture is the type's
    std::vector<int> all(static_cast<size_t>(mixture_.components()));
    for (int k = 0; k < mixture_.components(); ++k) all[static_cast<size_t>(k)] = k;
    return mixture_.sample(std::max(0, mixture_.draw_weighted(all, rng)), rng);
  }
  const bool overhead = type_ == GraspType::kOverhead;
  const int k = mixture_.draw_weighted(overhead ? overhead_group_ : side_group_, rng);
  if (k >= 0) return mixture_.sample(k, rng);
  return mixture_.sample(mixture_.draw_component(overhead, rng), rng);
}

template class GraspPrior<float>;
template class GraspPrior<double>;
template class UniformPrior<float>;
template class UniformPrior<double>;
template class GmmPrior<float>;
template class GmmPrior<double>;
template class MdnPrior<float>;
template class MdnPrior<double>;

}  // namespace voxgrasp
