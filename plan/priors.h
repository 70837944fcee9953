// Grasp priors p(θ | z) for MAP inference (DESIGN.md "Inference"): uniform, GMM and MDN.
//
// Each prior gives, for the current object and grasp type (set_object; from grasp vector version
// 2 on θ means a pose only with its type, so p(θ | z, type)),
//   * log p(θ | z) as a tape function of θ [1, D] (a one-element Var, differentiable in θ): on a
//     tape of the prior's scalar, and on a double tape (planning_log_density, the planning
//     objective's recorded graph: one fused mixture node); and in plain double;
//   * an initial θ drawn from its part for the type: version 2 models, a component of the type's
//     mixture by weight; version 1 models, one of their side or overhead components (the MDN: a
//     component of the side or overhead group, by weight, nn/mdn.h DiagonalMixture::draw_component);
//   * the box its support imposes around a start (the uniform prior only; others: unbounded).
//
//   MdnPrior<float> prior(mdn);                  // mdn: trained Mdn<float>, eval mode
//   prior.set_object(features, size, GraspType::kSide);   // features [1, latent], size [1, 3] metres
//   Eigen::VectorXd theta0 = prior.sample(rng);
//   Var<float> lp = prior.log_density(tape.input(theta));   // [1]
//
// Uniform prior: the start comes from the heuristic planner (data/hand/heuristic_planner.h) and the
// support is start ± position_delta (metres, palm x, y, z) and ± angle_delta (radians, palm
// orientation and preshape joints); log p = −Σ log(2·delta_i), constant inside (zero gradient).
//
// Thread safety: after set_object(), log_density / sample / support may be called from several
// threads at once, each with its own tape and Rng.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/random.h"
#include "core/tape.h"
#include "data/hand/grasp_config.h"
#include "data/hand/heuristic_planner.h"
#include "nn/gmm.h"
#include "nn/mdn.h"

namespace voxgrasp {

enum class PriorKind { kUniform, kGmm, kMdn };
const char* prior_kind_name(PriorKind kind);                // "uniform", "gmm", "mdn"
PriorKind prior_kind_from_string(const std::string& name);  // throws listing the names

template <typename T>
class GraspPrior {
 public:
  virtual ~GraspPrior() = default;
  virtual PriorKind kind() const = 0;
  // The object, encoder features [1, latent] and size [3] or [1, 3] (metres), and the type of the
  // grasps to plan. Call before anything else.
  virtual void set_object(const Tensor<T>& features, const Tensor<T>& size, GraspType type) = 0;
  // log p(θ | z) for theta [1, D] on theta's tape -> [1].
  virtual Var<T> log_density(const Var<T>& theta) const = 0;
  virtual double log_density(const Eigen::VectorXd& theta) const = 0;
  // log p(θ | z) for theta [1, D] on a double tape -> [1]: the prior's parameters enter as
  // constants (copied to double), so a recording holds the current object's prior.
  virtual Var<double> planning_log_density(const Var<double>& theta) const = 0;
  // One initial θ [D] for the type given to set_object.
  virtual Eigen::VectorXd sample(Rng& rng) const = 0;
  // Box of the prior's support around the start θ0 (±infinity when unbounded).
  virtual void support(const Eigen::VectorXd& theta0, Eigen::VectorXd* lower, Eigen::VectorXd* upper) const;
};

struct UniformPriorOptions {
  double position_delta = 0.05;      // metres
  double angle_delta = 0.05 * M_PI;  // radians
  bool IsValid(std::string* why) const;
};

template <typename T>
class UniformPrior : public GraspPrior<T> {
 public:
  UniformPrior(std::shared_ptr<const HandModel> hand, const HeuristicPlannerOptions& heuristic = {},
               const UniformPriorOptions& options = {});
  PriorKind kind() const override { return PriorKind::kUniform; }
  void set_object(const Tensor<T>& features, const Tensor<T>& size, GraspType type) override;
  Var<T> log_density(const Var<T>& theta) const override;
  double log_density(const Eigen::VectorXd& theta) const override { return log_constant_; }
  Var<double> planning_log_density(const Var<double>& theta) const override;
  Eigen::VectorXd sample(Rng& rng) const override;
  void support(const Eigen::VectorXd& theta0, Eigen::VectorXd* lower, Eigen::VectorXd* upper) const override;

 private:
  HeuristicPlanner planner_;
  UniformPriorOptions options_;
  int dims_;
  double log_constant_;
  Eigen::Vector3d size_ = Eigen::Vector3d::Zero();
  GraspType type_ = GraspType::kSide;
  Tensor<T> constant_;
};

// The GMM prior (object-independent). Version 2: p(θ | type) is the type's mixture, and starts
// are drawn from a component of it by weight. Version 1 (one mixture for both types): p(θ) is the
// whole mixture, and starts come from overhead_component() or side_component().
template <typename T>
class GmmPrior : public GraspPrior<T> {
 public:
  explicit GmmPrior(GraspGmm gmm);
  explicit GmmPrior(Gmm gmm);  // version 1: one mixture over both types
  PriorKind kind() const override { return PriorKind::kGmm; }
  void set_object(const Tensor<T>&, const Tensor<T>&, GraspType type) override { type_ = type; }
  Var<T> log_density(const Var<T>& theta) const override;
  double log_density(const Eigen::VectorXd& theta) const override { return mixture().log_density(theta); }
  Var<double> planning_log_density(const Var<double>& theta) const override;
  Eigen::VectorXd sample(Rng& rng) const override;
  const GraspGmm& gmm() const { return gmm_; }
  // p(θ | type) for the current type.
  const Gmm& mixture() const { return gmm_.for_type(static_cast<int>(type_)); }

 private:
  GraspGmm gmm_;
  GraspType type_ = GraspType::kSide;
};

// The MDN prior: the mixture is computed once per object and type in set_object() and enters the
// tape as constants (only θ gets a gradient). A version-2 MDN takes the type as an input
// (nn/grasp_condition.h), so its mixture is p(θ | z, type) and a start comes from any of its
// components by weight; a version-1 MDN's mixture covers both types, and a start comes from the
// type's group of components (below).
template <typename T>
class MdnPrior : public GraspPrior<T> {
 public:
  // `mdn` must outlive the prior; it is put in eval mode and frozen. `palm_normal`: the hand's
  // palm normal in the palm frame (HandModel::palm().normal). With it, a component is overhead
  // when its mean orientation turns the palm normal downwards (object-frame z below −cos 45°) and
  // side otherwise, and sample(type) draws a component of that group by weight. Without it (zero),
  // or when a group is empty, the groups split at the mean palm z (DiagonalMixture::draw_component).
  explicit MdnPrior(Mdn<T>& mdn, const Eigen::Vector3d& palm_normal = Eigen::Vector3d::Zero());
  PriorKind kind() const override { return PriorKind::kMdn; }
  void set_object(const Tensor<T>& features, const Tensor<T>& size, GraspType type) override;
  Var<T> log_density(const Var<T>& theta) const override;
  double log_density(const Eigen::VectorXd& theta) const override;
  Var<double> planning_log_density(const Var<double>& theta) const override;
  Eigen::VectorXd sample(Rng& rng) const override;
  const DiagonalMixture& mixture() const { return mixture_; }

 private:
  Mdn<T>* mdn_;
  Eigen::Vector3d palm_normal_;
  GraspType type_ = GraspType::kSide;
  std::vector<int> side_group_, overhead_group_;  // by mean palm orientation (set_object)
  Tensor<T> logits_, means_, log_scales_;         // [1, K], [1, K·D], [1, K·D]
  DiagonalMixture mixture_;
  bool ready_ = false;
};

extern template class GraspPrior<float>;
extern template class GraspPrior<double>;
extern template class UniformPrior<float>;
extern template class UniformPrior<double>;
extern template class GmmPrior<float>;
extern template class GmmPrior<double>;
extern template class MdnPrior<float>;
extern template class MdnPrior<double>;

}  // namespace voxgrasp
