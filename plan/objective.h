// The MAP planning objective (DESIGN.md "Inference"), to be minimised over the grasp vector θ:
//
//   cost(θ) = −log σ(logit(θ, z)) − λ · log p(θ | z),     λ = prior_weight (0.5 by default)
//
// where logit is the grasp success net's output for θ (object frame, metres / radians) and z the
// object (encoder features and size). The encoder runs once per object, outside (set_object takes
// its features); set_object also evaluates the classifier's object branch once and caches it, so
// an evaluation runs only the config branch, the head and the prior, on a dedicated tape reused
// from call to call (its nodes and buffers keep their capacity). The net must be in eval mode and
// frozen (the constructor does both); several objectives on several threads may share one net and
// one prior, each objective used by one thread.
//
// Two evaluation paths compute the same function:
//   * cost(Var) builds it on a tape from the network's own layers (gradient-checked in double);
//   * evaluate() (the optimiser's path) runs a fused copy of the config branch and head: the
//     eval-mode batch norms folded into the linear layers, the object branch's contribution to
//     the head's first layer folded into its bias, forward and backward by hand in preallocated
//     buffers, and the prior's analytic gradient (GraspPrior::log_density_gradient). set_object()
//     checks the fused path against the tape at a probe θ and falls back to the tape (same
//     results, slower) for networks it cannot fuse (layer norm, unknown layers) or on mismatch.
//
//   PlanningObjective<float> f(net, prior);
//   f.set_object(features, size);                   // features [1, latent], size metres
//   Eigen::VectorXd g;
//   double c = f.evaluate(theta, &g);               // cost and d cost / dθ [D]
//   double p = f.success_probability(theta);
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/tape.h"
#include "nn/grasp_net.h"
#include "plan/priors.h"

namespace voxgrasp {

struct ObjectiveOptions {
  double prior_weight = 0.5;  // λ
  bool IsValid(std::string* why) const;
};

template <typename T>
class PlanningObjective {
 public:
  // `net` and `prior` must outlive the objective; the prior's set_object() is the caller's job
  // (it is shared between objectives).
  PlanningObjective(GraspSuccessNet<T>& net, const GraspPrior<T>& prior, const ObjectiveOptions& options = {});

  // features [1, latent] (encoder output), size [3] or [1, 3] (object extent, metres).
  void set_object(const Tensor<T>& features, const Tensor<T>& size);
  bool has_object() const { return ready_; }

  // The cost as a scalar Var on theta's tape, theta [1, D] (for gradient checks and composition).
  Var<T> cost(const Var<T>& theta);
  // The logit [1, 1] on theta's tape.
  Var<T> logit(const Var<T>& theta);

  // Cost at θ [D]; with grad, also d cost / dθ (resized to D). Uses the objective's own tape.
  double evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);
  // Forward only.
  double logit(const Eigen::VectorXd& theta);
  double success_probability(const Eigen::VectorXd& theta);
  double prior_log_density(const Eigen::VectorXd& theta) const { return prior_->log_density(theta); }

  // Same as evaluate() but always on the tape (the reference for the fused path).
  double evaluate_on_tape(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);
  // Whether evaluate() runs the fused path for the current object.
  bool fused() const { return fused_ok_; }

  int dims() const { return dims_; }
  long evaluations() const { return evaluations_; }
  const ObjectiveOptions& options() const { return options_; }

 private:
  void load_theta(const Eigen::VectorXd& theta);
  bool build_fused();
  double fused_logit(const Eigen::VectorXd& theta, Eigen::VectorXd* dlogit);

  // One fused layer: z = W x + b, a = act(z).
  struct FusedLayer {
    Eigen::MatrixXd w;
    Eigen::VectorXd b;
    ActivationKind act = ActivationKind::Identity;
    Eigen::VectorXd z, a, g;  // workspaces
  };
  std::vector<FusedLayer> fused_;  // config branch, then head (first head layer: cfg columns)
  int config_layers_ = 0;
  Eigen::VectorXd head_object_bias_;  // W_obj · object_out added to the first head layer
  Eigen::MatrixXd head_first_obj_w_;  // [out, object width] object columns of that layer
  bool fusable_ = false;
  bool fused_ok_ = false;
  Eigen::VectorXd prior_grad_, dlogit_;

  GraspSuccessNet<T>* net_;
  const GraspPrior<T>* prior_;
  ObjectiveOptions options_;
  Layer<T>* object_branch_ = nullptr;
  Layer<T>* config_branch_ = nullptr;
  Layer<T>* head_ = nullptr;
  int dims_;
  bool ready_ = false;
  Tensor<T> object_out_;  // [1, object width] cached object-branch output
  Tensor<T> theta_;       // [1, D] reused
  Tape<T> tape_;
  long evaluations_ = 0;
};

extern template class PlanningObjective<float>;
extern template class PlanningObjective<double>;

}  // namespace voxgrasp
