// The tape of reverse-mode autodiff: a Wengert list of nodes in execution order. Ops append nodes;
// backward() is one reverse sweep in which each node's backward accumulates (+=) into the gradient
// buffers of those inputs that need a gradient. A value used twice receives both contributions.
//
// Usage (float for training, double for gradient checks):
//
//   voxgrasp::Tape<float> tape;                       // one per thread; reuse it every step
//   voxgrasp::Parameter<float> w("fc.weight", Tensor<float>({out, in})), b("fc.bias", ...);
//   for (each step) {
//     tape.clear();                                   // keeps node arena and tensor buffers
//     auto x = tape.constant(batch);                  // data: no gradient, no backward work
//     auto theta = tape.input(theta0);                // non-parameter leaf whose gradient we read
//     auto h = voxgrasp::elu(voxgrasp::linear(x, tape.param(w), tape.param(b)));
//     auto loss = voxgrasp::squared_error(h, tape.constant(target));   // mean; any scalar
//     tape.backward(loss);                            // w.grad += dloss/dw, b.grad += ...
//     const auto& g_theta = tape.grad(theta);         // dloss/dtheta
//   }
//
//   // Inference: forward only, nothing saved, no gradient buffers.
//   { voxgrasp::NoGradGuard<float> ng(tape); auto y = model_forward(tape, x); }
//
// Parameters live outside the tape (core/parameter.h); optimizers call Parameter::zero_grad().
// Leaves: constant() and input() copy the tensor into the tape's own (reused) buffer; param()
// references the parameter's value without copying, so a parameter must outlive the tape's use.
//
// Writing an op (see core/ops_*.cpp): record a node with its forward and backward function
// pointers, set its attributes (node.iattr / node.dattr) and its value's shape, then run its forward.
// The forward computes node.value from the inputs' values and the attributes only (so that a replay
// can run it again), and saves what the backward needs into node.saved *only* when
// node.requires_grad. In the backward, for each input k with tape.needs_grad(node.in[k]), add into
// tape.grad_buffer(node.in[k]). node.grad holds the incoming gradient (same shape as the value).
//
// Record once, replay (the planner's objective, any fixed-shape step): record the graph as usual,
// then for each new evaluation set the leaves' new values and replay it:
//
//   auto theta = tape.input(theta0);  auto loss = f(theta);     // recorded once
//   for (each evaluation) {
//     tape.set_value(theta, theta_k);                  // same shape as recorded, else it throws
//     tape.replay();                                   // every node's forward, in order
//     tape.backward(loss);                             // the usual reverse sweep
//   }
//
// A replay runs each recorded node's forward function into the buffers it already has: no
// allocation, no shape logic, no dispatch beyond one loop over the nodes. It gives bit for bit the
// values and gradients of a fresh recording on the same leaf values. param() leaves are read
// through their reference, so a replay sees the parameters' current values; constant() and input()
// leaves keep the recorded value until set_value(). A recording is invalid (record it again) when a
// leaf's shape changes, when the set of parameters (or which of them need gradients) changes, and
// when a value that decided the graph's structure changes (an op recorded under a branch).
#pragma once

#include <array>
#include <initializer_list>
#include <memory>
#include <vector>

#include "core/parameter.h"
#include "core/tensor.h"

namespace voxgrasp {

template <typename T>
class Tape;
template <typename T>
struct Node;
class Replicas;  // core/replicas.h

// A node's backward: reads node.grad and accumulates into its inputs' gradient buffers.
template <typename T>
using BackwardFn = void (*)(Tape<T>& tape, Node<T>& node);
// A node's forward: computes node.value (already of its shape) from its inputs and attributes.
template <typename T>
using ForwardFn = void (*)(Tape<T>& tape, Node<T>& node);

// One entry of the Wengert list. Nodes are kept in an arena and reused after Tape::clear(), so
// their tensors keep their capacity.
template <typename T>
struct Node {
  const char* op = "";               // op name ("conv3d", "input", ...) for messages
  ForwardFn<T> forward = nullptr;    // null for leaves (and for ops that cannot be replayed)
  BackwardFn<T> backward = nullptr;  // null for leaves
  std::vector<int> in;               // input node ids (all smaller than this node's id)
  bool requires_grad = false;        // some input (transitively) needs a gradient
  bool grad_ready = false;           // grad buffer initialised in the current backward sweep
  Tensor<T> value;                   // the op's result (unused when ref is set)
  const Tensor<T>* ref = nullptr;    // leaf whose value lives elsewhere (a parameter)
  Parameter<T>* param = nullptr;     // parameter leaf: gradient goes into param->grad
  Tensor<T> grad;                    // d(output)/d(this value), same shape as the value
  std::array<Tensor<T>, 4> saved;    // tensors an op saves for its backward (or its workspaces)
  std::array<Index, 16> iattr{};     // integer attributes (strides, pads, axes, ...)
  std::array<double, 4> dattr{};     // real attributes (scalars, eps, weights, ...)
  std::array<Tensor<T>*, 2> ext{};   // tensors outside the tape an op reads or updates (running stats)

  const Tensor<T>& val() const { return ref ? *ref : value; }
};

// A handle to a node of a tape: cheap to copy, valid until the tape is cleared.
template <typename T>
class Var {
 public:
  Var() = default;
  Var(Tape<T>* tape, int id) : tape_(tape), id_(id) {}

  bool valid() const { return tape_ != nullptr && id_ >= 0; }
  Tape<T>& tape() const { return *tape_; }
  Tape<T>* tape_ptr() const { return tape_; }
  int id() const { return id_; }

  const Tensor<T>& value() const;
  const Shape& shape() const { return value().shape(); }
  int ndim() const { return shape().ndim(); }
  Index dim(int i) const { return shape()[i]; }
  Index size() const { return value().size(); }
  // The only element of a one-element value.
  T item() const { return value().item(); }
  bool requires_grad() const;
  // Gradient after backward (zeros when backward did not reach this value).
  Tensor<T> grad() const;  // tape().grad(*this), a copy

 private:
  Tape<T>* tape_ = nullptr;
  int id_ = -1;
};

template <typename T>
class Tape {
 public:
  Tape() = default;
  Tape(const Tape&) = delete;
  Tape& operator=(const Tape&) = delete;

  // Forgets every node (all Vars become invalid) but keeps the arena and each node's buffers.
  void clear();
  // Number of nodes recorded since the last clear().
  int size() const { return count_; }

  // ---- leaves ----
  // A value that never gets a gradient (data, targets, masks). Copied into the tape.
  Var<T> constant(const Tensor<T>& value);
  // A non-parameter leaf (e.g. the grasp configuration θ for the planner). Copied into the tape;
  // after backward() its gradient is grad(v). With requires_grad=false it is a constant.
  Var<T> input(const Tensor<T>& value, bool requires_grad = true);
  // A parameter leaf: value referenced, gradient accumulated into p.grad.
  Var<T> param(Parameter<T>& p);
  Var<T> param(Parameter<T>* p) { return param(*p); }

  // ---- gradient mode ----
  // With gradients disabled (eval / inference) every node has requires_grad = false: ops compute
  // their values only and save nothing. Default: enabled.
  bool grad_enabled() const { return grad_enabled_; }
  void set_grad_enabled(bool on) { grad_enabled_ = on; }

  // ---- data-parallel replicas ----
  // When set (not owned; kept across clear()), this tape computes one slice of a batch that
  // `replicas` share: training-mode batch norm sums its statistics over them (core/replicas.h).
  // Null (the default): the tape's batch is the whole batch.
  const Replicas* replicas() const { return replicas_; }
  void set_replicas(const Replicas* replicas) { replicas_ = replicas; }

  // ---- backward ----
  // Seeds d(loss)/d(loss) = 1 (loss must have one element) and sweeps backwards. Gradients of
  // non-parameter nodes are reset at the start of each backward(); parameter grads accumulate.
  // A loss that depends on nothing needing a gradient is a no-op.
  void backward(const Var<T>& loss);
  // Same with an explicit seed d(something)/d(out) of out's shape.
  void backward(const Var<T>& out, const Tensor<T>& seed);
  // Gradient of v after backward, as a copy (zeros of v's shape if backward did not reach v):
  // nothing the tape keeps is handed out, so concurrent readers of a const tape share no buffer.
  Tensor<T> grad(const Var<T>& v) const;
  // Copies v's gradient after backward into out[0, count) (count = v's size; zeros when backward
  // did not reach v), without allocating: the replay loop's read-out.
  void copy_grad(const Var<T>& v, T* out, Index count) const;
  // Whether backward allocated a gradient for v (false for constants, by design).
  bool has_grad(const Var<T>& v) const;
  // Number of node backward functions run by the last backward() (constants run none).
  int backward_calls() const { return backward_calls_; }

  // ---- record once, replay ----
  // New value for a constant() or input() leaf, of the recorded shape (throws otherwise: a new
  // shape needs a new recording). Copied into the leaf's buffer, no allocation.
  void set_value(const Var<T>& leaf, const Tensor<T>& value);
  void set_value(const Var<T>& leaf, const T* data, Index count);
  // Runs every recorded node's forward again, in order, on the leaves' current values (throws
  // naming the op if a node was recorded without a forward function).
  void replay();

  const Tensor<T>& value(const Var<T>& v) const { return node(v.id()).val(); }

  // ---- for op implementations ----
  // Appends a node for `op` with the given inputs (all from this tape). Its requires_grad is
  // grad_enabled() && any input requires a gradient; backward is only called when it is true.
  Var<T> record(const char* op, ForwardFn<T> forward, BackwardFn<T> backward, std::initializer_list<Var<T>> inputs);
  Var<T> record(const char* op, ForwardFn<T> forward, BackwardFn<T> backward, const std::vector<Var<T>>& inputs);
  // An op whose forward is computed by the caller only: recorded, but not replayable.
  Var<T> record(const char* op, BackwardFn<T> backward, std::initializer_list<Var<T>> inputs) {
    return record(op, nullptr, backward, inputs);
  }
  Node<T>& node(int id) { return *nodes_[static_cast<size_t>(id)]; }
  const Node<T>& node(int id) const { return *nodes_[static_cast<size_t>(id)]; }
  Node<T>& node(const Var<T>& v) { return node(v.id()); }
  bool needs_grad(int id) const { return node(id).requires_grad; }
  // Gradient buffer of node id for accumulation (+=): zero-filled on first use in a sweep; for a
  // parameter leaf it is the parameter's grad.
  Tensor<T>& grad_buffer(int id);

 private:
  Node<T>& new_node(const char* op);
  // The reverse sweep from out, seeded with *seed (or 1 for a one-element out when null).
  void sweep(const Var<T>& out, const Tensor<T>* seed);

  std::vector<std::unique_ptr<Node<T>>> nodes_;
  int count_ = 0;
  std::vector<int> ops_;      // ids of the recorded ops (not leaves), in order: replay's and sweep's
  std::vector<int> touched_;  // ids whose gradient buffer the last sweep initialised
  bool grad_enabled_ = true;
  int backward_calls_ = 0;
  const Replicas* replicas_ = nullptr;
};

// RAII: disables gradients on a tape for a scope (eval / inference), restoring the old mode.
template <typename T>
class NoGradGuard {
 public:
  explicit NoGradGuard(Tape<T>& tape) : tape_(tape), old_(tape.grad_enabled()) { tape.set_grad_enabled(false); }
  ~NoGradGuard() { tape_.set_grad_enabled(old_); }
  NoGradGuard(const NoGradGuard&) = delete;
  NoGradGuard& operator=(const NoGradGuard&) = delete;

 private:
  Tape<T>& tape_;
  bool old_;
};

template <typename T>
const Tensor<T>& Var<T>::value() const {
  return tape_->value(*this);
}
template <typename T>
bool Var<T>::requires_grad() const {
  return tape_->needs_grad(id_);
}
template <typename T>
Tensor<T> Var<T>::grad() const {
  return tape_->grad(*this);
}

extern template class Tape<float>;
extern template class Tape<double>;

using TapeF = Tape<float>;
using TapeD = Tape<double>;
using VarF = Var<float>;
using VarD = Var<double>;

}  // namespace voxgrasp
