// The MAP planning objective (DESIGN.md "Inference"), to be minimised over the grasp vector θ:
//
//   cost(θ) = −log σ(logit(θ, z)) − λ · log p(θ | z),     λ = prior_weight (0.5 by default)
//
// where logit is the grasp success net's output for θ (object frame, metres / radians) and z the
// object (encoder features and size). The encoder runs once per object, outside (set_object takes
// its features); set_object also evaluates the classifier's object branch once and caches it, so
// an evaluation runs only the config branch, the head and the prior. The net must be in eval mode and
// frozen (the constructor does both); several objectives on several threads may share one net and
// one prior, each objective used by one thread.
//
// The optimiser's path, evaluate(), replays a recorded tape (core/tape.h, "Record once, replay"):
// set_object() records cost(θ) once for the object, and each evaluation sets θ, replays the
// forward and runs the backward sweep, with no allocation. Gradients come from the tape only. The
// recording is, when the net's structure allows (plan/classifier_graph.h), the fused double graph:
// the config branch and head as linear_bn_act nodes, the object branch's contribution in the head's
// first bias, the prior as one mixture node (GraspPrior::planning_log_density), the cost as one
// neg_log_posterior node (core/ops_fused.h); otherwise (layer norm, other layers) cost(Var) on
// the network's own layers on a tape of T. cost(Var) also serves gradient checks and composition,
// and evaluate_on_tape() evaluates it on a fresh recording (the reference the replayed graph is
// tested against).
//
//   PlanningObjective<float> f(net, prior);
//   f.set_object(features, size, GraspType::kSide); // features [1, latent], size metres
//   Eigen::VectorXd g;
//   double c = f.evaluate(theta, &g);               // cost and d cost / dθ [D]
//   double p = f.success_probability(theta);
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/tape.h"
#include "nn/grasp_net.h"
#include "plan/classifier_graph.h"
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
  // (it is shared between objectives) and comes first: set_object() records the prior's current
  // object into the objective's graph.
  PlanningObjective(GraspSuccessNet<T>& net, const GraspPrior<T>& prior, const ObjectiveOptions& options = {});
  // An ensemble: logit(θ) is the mean of the members' logits (net first, then `others`, which
  // take the same encoder features and θ and must outlive the objective).
  PlanningObjective(GraspSuccessNet<T>& net, const std::vector<GraspSuccessNet<T>*>& others, const GraspPrior<T>& prior,
                    const ObjectiveOptions& options = {});

  // features [1, latent] (encoder output), size [3] or [1, 3] (object extent, metres), the type of
  // the grasps θ stands for (a version-2 classifier takes it as an input). Records the cost's graph
  // for this object (the net's and the prior's current values; the prior's object and type are
  // the caller's to set, the same).
  void set_object(const Tensor<T>& features, const Tensor<T>& size, GraspType type);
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

  // cost(Var) on a fresh recording of the network's own layers (the reference for evaluate()).
  double evaluate_on_tape(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);
  // Whether evaluate() replays the fused double graph (else the network's own layers) for the
  // current object.
  bool fused() const { return fused_; }

  int dims() const { return dims_; }
  long evaluations() const { return evaluations_; }
  const ObjectiveOptions& options() const { return options_; }

 private:
  void load_theta(const Eigen::VectorXd& theta);
  void record();
  // Replays the recording at θ; with grad, also runs the backward sweep and copies d cost / dθ.
  void replay(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);

  // The recording: the fused double graph (graph_*) or the network's own layers (tape_*).
  bool fused_ = false;
  std::vector<ClassifierGraph<T>> classifier_graphs_;  // one per member
  Tape<double> graph_;
  Var<double> graph_theta_, graph_logit_, graph_cost_;
  Tensor<double> graph_theta_value_;  // [1, D] reused
  Var<T> tape_theta_, tape_logit_, tape_cost_;

  // One classifier of the ensemble: its net, branches and cached object-branch output.
  struct Member {
    GraspSuccessNet<T>* net = nullptr;
    Layer<T>* object_branch = nullptr;
    Layer<T>* config_branch = nullptr;
    Layer<T>* head = nullptr;
    Tensor<T> object_out;  // [1, object width]
  };
  Var<T> member_logit(const Member& m, const Var<T>& theta);

  std::vector<Member> members_;  // the constructor's net first
  const GraspPrior<T>* prior_;
  ObjectiveOptions options_;
  int dims_;
  bool ready_ = false;
  Tensor<T> theta_;    // [1, D] reused
  Tape<T> tape_;       // the recording on the network's own layers (when not fused)
  Tape<T> reference_;  // evaluate_on_tape()'s fresh recordings
  long evaluations_ = 0;
};

extern template class PlanningObjective<float>;
extern template class PlanningObjective<double>;

}  // namespace voxgrasp
