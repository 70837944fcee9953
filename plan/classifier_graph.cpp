// The grasp success net's config branch and head recorded as fused ops on a double tape.
#include "plan/classifier_graph.h"

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/ops_elementwise.h"
#include "core/ops_fused.h"
#include "nn/activation.h"
#include "nn/layers.h"

namespace voxgrasp {

namespace {

template <typename T>
Sequential<T>* child_sequential(Module<T>& m, const std::string& name) {
  for (auto& [n, child] : m.children())
    if (n == name) return dynamic_cast<Sequential<T>*>(child.get());
  return nullptr;
}

template <typename T>
Tensor<double> to_double(const Tensor<T>& t) {
  Tensor<double> d(t.shape());
  for (Index i = 0; i < t.size(); ++i) d[i] = static_cast<double>(t[i]);
  return d;
}

Act fused_act(ActivationKind k) {
  switch (k) {
    case ActivationKind::Elu: return Act::Elu;
    case ActivationKind::Relu: return Act::Relu;
    case ActivationKind::Sigmoid: return Act::Sigmoid;
    case ActivationKind::Tanh: return Act::Tanh;
    case ActivationKind::Softplus: return Act::Softplus;
    case ActivationKind::Identity: return Act::Identity;
  }
  return Act::Identity;
}

// One run Linear [BatchNorm] [Activation] of a Sequential.
template <typename T>
struct Run {
  Linear<T>* linear = nullptr;
  BatchNorm<T>* norm = nullptr;
  Activation<T>* act = nullptr;
};

// A Sequential as [Standardize] + runs; false for anything else.
template <typename T>
bool parse(Sequential<T>& seq, Standardize<T>** input, std::vector<Run<T>>* runs) {
  *input = nullptr;
  runs->clear();
  for (size_t i = 0; i < seq.size(); ++i) {
    Layer<T>* l = &seq[i];
    if (auto* st = dynamic_cast<Standardize<T>*>(l)) {
      if (i != 0) return false;
      *input = st;
    } else if (auto* lin = dynamic_cast<Linear<T>*>(l)) {
      runs->push_back(Run<T>{lin});
    } else if (auto* bn = dynamic_cast<BatchNorm<T>*>(l)) {
      if (runs->empty() || runs->back().norm || runs->back().act) return false;
      runs->back().norm = bn;
    } else if (auto* act = dynamic_cast<Activation<T>*>(l)) {
      if (runs->empty() || runs->back().act) return false;
      runs->back().act = act;
    } else {
      return false;
    }
  }
  return !runs->empty();
}

}  // namespace

template <typename T>
bool ClassifierGraph<T>::supports(GraspSuccessNet<T>& net) {
  Sequential<T>* cfg = child_sequential(net, "config");
  Sequential<T>* head = child_sequential(net, "head");
  if (!cfg || !head) return false;
  Standardize<T>* in = nullptr;
  std::vector<Run<T>> runs;
  if (!parse(*cfg, &in, &runs)) return false;
  const Index cfg_out = runs.back().linear->out_features();
  if (!parse(*head, &in, &runs) || in) return false;
  return runs.front().linear->in_features() > cfg_out && runs.back().linear->out_features() == 1;
}

template <typename T>
Var<double> ClassifierGraph<T>::record(GraspSuccessNet<T>& net, const Tensor<T>& object_out, const Var<double>& theta) {
  if (!supports(net)) return Var<double>();
  Tape<double>& tape = theta.tape();
  // One run as a node. Eval batch norm folds into the run's weight and bias (constants of the
  // recording): γ·(W·x + b − m)/√(v + ε) + β = (diag(a)·W)·x + (a ⊙ (b − m) + β), a = γ/√(v + ε).
  // bias: [out], or empty for a run without one.
  auto run_node = [&](const Var<double>& x, const Run<T>& r, Tensor<double> bias, Tensor<double> w) {
    LinearBnActOptions opt;
    opt.act = r.act ? fused_act(r.act->kind()) : Act::Identity;
    if (r.norm) {
      const Index out = w.dim(0), in = w.dim(1);
      if (bias.size() == 0) bias = Tensor<double>::zeros(Shape{out});
      BatchNorm<T>& bn = *r.norm;
      for (Index o = 0; o < out; ++o) {
        const double a = static_cast<double>(bn.gamma().value[o]) /
                         std::sqrt(static_cast<double>(bn.running_var()[o]) + static_cast<double>(bn.eps()));
        for (Index c = 0; c < in; ++c) w[o * in + c] *= a;
        bias[o] = a * (bias[o] - static_cast<double>(bn.running_mean()[o])) + static_cast<double>(bn.beta().value[o]);
      }
    }
    const Var<double> b = bias.size() > 0 ? tape.constant(bias) : Var<double>();
    return linear_bn_act(x, tape.constant(w), b, Var<double>(), Var<double>(), nullptr, nullptr, opt);
  };
  auto bias_of = [&](Linear<T>& lin) { return lin.bias() ? to_double(lin.bias()->value) : Tensor<double>(); };
  // Config branch.
  Standardize<T>* input = nullptr;
  std::vector<Run<T>> runs;
  parse(*child_sequential(net, "config"), &input, &runs);
  Var<double> x = theta;
  for (size_t i = 0; i < runs.size(); ++i) {
    Tensor<double> w = to_double(runs[i].linear->weight().value);
    Tensor<double> bias = bias_of(*runs[i].linear);
    if (i == 0 && input) {
      // The input standardisation folded into the first weights, once per recording (constants):
      // W·((x − m) / s) + b = (W·diag(1/s))·x + (b − W·diag(1/s)·m).
      const Index out = w.dim(0), in = w.dim(1);
      Tensor<double> b(Shape{out});
      for (Index r = 0; r < out; ++r)
        b[r] = runs[i].linear->bias() ? static_cast<double>(runs[i].linear->bias()->value[r]) : 0.0;
      for (Index c = 0; c < in; ++c) {
        const double inv = 1.0 / static_cast<double>(input->std()[c]);
        for (Index r = 0; r < out; ++r) {
          w[r * in + c] *= inv;
          b[r] -= w[r * in + c] * static_cast<double>(input->mean()[c]);
        }
      }
      bias = b;
    }
    x = run_node(x, runs[i], bias, w);
  }

  // Head: the first layer's object columns fold into its bias, once per recording.
  parse(*child_sequential(net, "head"), &input, &runs);
  Linear<T>& first = *runs.front().linear;
  const Index out = first.out_features(), in = first.in_features(), obj = object_out.size();
  VG_CHECK(obj + x.dim(1) == in,
           "classifier graph: head input " << in << " != object " << obj << " + config " << x.dim(1));
  const Tensor<T>& w = first.weight().value;  // [out, in], object columns first
  Tensor<double> w_cfg(Shape{out, in - obj}), bias(Shape{out});
  for (Index r = 0; r < out; ++r) {
    double s = first.bias() ? static_cast<double>(first.bias()->value[r]) : 0.0;
    for (Index c = 0; c < obj; ++c) s += static_cast<double>(w[r * in + c]) * static_cast<double>(object_out[c]);
    bias[r] = s;
    for (Index c = obj; c < in; ++c) w_cfg[r * (in - obj) + (c - obj)] = static_cast<double>(w[r * in + c]);
  }
  x = run_node(x, runs.front(), bias, w_cfg);
  for (size_t i = 1; i < runs.size(); ++i)
    x = run_node(x, runs[i], bias_of(*runs[i].linear), to_double(runs[i].linear->weight().value));
  return x;
}

template class ClassifierGraph<float>;
template class ClassifierGraph<double>;

}  // namespace voxgrasp
