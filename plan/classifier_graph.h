// The grasp success net's logit for one object as a small graph of fused ops on a double tape,
// recorded once per object and replayed by the planning objective (plan/objective.h).
//
// The config branch and the head, each a Sequential of [Standardize] then runs of
// Linear [BatchNorm (eval)] [Activation], become one linear_bn_act node per run (core/ops_fused.h),
// the batch norm folded into the run's weight and bias (diag(a)·W, a ⊙ (b − m) + β with
// a = γ / √(v + ε)), as constants of the recording.
// The head's first linear layer sees concat(object branch output, config branch output); the
// object part is the same for every θ of an object, so its product with the weight's object
// columns enters the node as its bias [out] (b + W_obj · object_out), and the node multiplies
// only the config columns. A leading Standardize folds into the first run's weight and bias the same
// way (W·diag(1/s), b − W·diag(1/s)·m). Weights and statistics are copied into double when recorded: a recording
// holds the net's values at that time (record again after changing the net).
//
//   ClassifierGraph<float> g;
//   Var<double> logit = g.record(net, object_out, theta);   // invalid Var: structure not supported
#pragma once

#include "core/tape.h"
#include "nn/grasp_net.h"

namespace voxgrasp {

template <typename T>
class ClassifierGraph {
 public:
  // Records logit(θ) [1, 1] on theta's tape; theta [1, D]; object_out [1, object width] (the
  // cached object-branch output). Returns an invalid Var (and records nothing) when the branches
  // hold anything but the layers above (layer norm, for one).
  Var<double> record(GraspSuccessNet<T>& net, const Tensor<T>& object_out, const Var<double>& theta);

  // Whether record() can handle this net's structure.
  static bool supports(GraspSuccessNet<T>& net);
};

extern template class ClassifierGraph<float>;
extern template class ClassifierGraph<double>;

}  // namespace voxgrasp
