#include "core/tape.h"

#include <algorithm>

#include "core/error.h"

namespace voxgrasp {

template <typename T>
void Tape<T>::clear() {
  count_ = 0;
  backward_calls_ = 0;
  ops_.clear();
  touched_.clear();
}

template <typename T>
Node<T>& Tape<T>::new_node(const char* op) {
  if (static_cast<size_t>(count_) == nodes_.size()) nodes_.push_back(std::make_unique<Node<T>>());
  Node<T>& n = *nodes_[static_cast<size_t>(count_)];
  ++count_;
  n.op = op;
  n.forward = nullptr;
  n.backward = nullptr;
  n.in.clear();
  n.requires_grad = false;
  n.grad_ready = false;
  n.ref = nullptr;
  n.param = nullptr;
  n.ext = {nullptr, nullptr};
  return n;
}

template <typename T>
Var<T> Tape<T>::constant(const Tensor<T>& value) {
  Node<T>& n = new_node("constant");
  n.value.resize(value.shape());
  std::copy(value.data(), value.data() + value.size(), n.value.data());
  return Var<T>(this, count_ - 1);
}

template <typename T>
Var<T> Tape<T>::input(const Tensor<T>& value, bool requires_grad) {
  Node<T>& n = new_node("input");
  n.value.resize(value.shape());
  std::copy(value.data(), value.data() + value.size(), n.value.data());
  n.requires_grad = requires_grad && grad_enabled_;
  return Var<T>(this, count_ - 1);
}

template <typename T>
Var<T> Tape<T>::param(Parameter<T>& p) {
  Node<T>& n = new_node("param");
  n.ref = &p.value;
  n.param = &p;
  n.requires_grad = grad_enabled_;
  return Var<T>(this, count_ - 1);
}

// Fills a freshly appended node (the tape's last) with its backward and inputs; shared by both
// record() overloads, for any range of Vars.
template <typename T, typename Inputs>
Var<T> link_inputs(Tape<T>& tape, Node<T>& n, ForwardFn<T> forward, BackwardFn<T> backward, const Inputs& inputs) {
  const int id = tape.size() - 1;
  n.forward = forward;
  n.backward = backward;
  bool rg = false;
  for (const Var<T>& v : inputs) {
    VG_CHECK(v.valid() && v.tape_ptr() == &tape && v.id() < id,
             n.op << ": input is not a value of this tape (invalid, cleared or from another tape)");
    n.in.push_back(v.id());
    rg = rg || tape.node(v.id()).requires_grad;
  }
  n.requires_grad = rg && tape.grad_enabled() && backward != nullptr;
  return Var<T>(&tape, id);
}

template <typename T>
Var<T> Tape<T>::record(const char* op, ForwardFn<T> forward, BackwardFn<T> backward,
                       std::initializer_list<Var<T>> inputs) {
  ops_.push_back(count_);
  return link_inputs(*this, new_node(op), forward, backward, inputs);
}

template <typename T>
Var<T> Tape<T>::record(const char* op, ForwardFn<T> forward, BackwardFn<T> backward,
                       const std::vector<Var<T>>& inputs) {
  ops_.push_back(count_);
  return link_inputs(*this, new_node(op), forward, backward, inputs);
}

template <typename T>
void Tape<T>::set_value(const Var<T>& leaf, const T* data, Index count) {
  VG_CHECK(leaf.valid() && leaf.tape_ptr() == this, "set_value: value is not of this tape");
  Node<T>& n = node(leaf.id());
  VG_CHECK(n.in.empty() && !n.forward && !n.ref,
           "set_value: node " << leaf.id() << " (" << n.op << ") is not a constant() or input() leaf");
  VG_CHECK(count == n.value.size(), "set_value: " << count << " values for a leaf of shape " << n.value.shape()
                                                  << " (a new shape needs a new recording)");
  std::copy(data, data + count, n.value.data());
}

template <typename T>
void Tape<T>::set_value(const Var<T>& leaf, const Tensor<T>& value) {
  VG_CHECK(leaf.valid() && leaf.tape_ptr() == this, "set_value: value is not of this tape");
  VG_CHECK(value.shape() == node(leaf.id()).value.shape(),
           "set_value: value has shape " << value.shape() << ", the leaf was recorded with "
                                         << node(leaf.id()).value.shape() << " (a new shape needs a new recording)");
  set_value(leaf, value.data(), value.size());
}

template <typename T>
void Tape<T>::replay() {
  for (const int i : ops_) {  // the leaves have nothing to run
    Node<T>& n = *nodes_[static_cast<size_t>(i)];
    VG_CHECK(n.forward, "replay: node " << i << " (" << n.op << ") was recorded without a forward function");
    n.forward(*this, n);
  }
}

template <typename T>
Tensor<T>& Tape<T>::grad_buffer(int id) {
  Node<T>& n = node(id);
  if (n.param) {
    Parameter<T>& p = *n.param;
    if (p.grad.shape() != p.value.shape()) p.zero_grad();
    return p.grad;
  }
  if (!n.grad_ready) {
    n.grad.resize(n.val().shape());
    n.grad.set_zero();
    n.grad_ready = true;
    touched_.push_back(id);
  }
  return n.grad;
}

template <typename T>
void Tape<T>::backward(const Var<T>& loss) {
  VG_CHECK(loss.valid() && loss.tape_ptr() == this, "backward: loss is not a value of this tape");
  VG_CHECK(loss.size() == 1, "backward: loss has shape " << loss.shape() << ", expected one element (or pass a seed)");
  sweep(loss, nullptr);
}

template <typename T>
void Tape<T>::backward(const Var<T>& out, const Tensor<T>& seed) {
  VG_CHECK(out.valid() && out.tape_ptr() == this, "backward: output is not a value of this tape");
  VG_CHECK(grad_enabled_, "backward: the tape is in no-grad mode (nothing was recorded)");
  VG_CHECK(seed.shape() == out.shape(), "backward: seed has shape " << seed.shape() << ", output has " << out.shape());
  sweep(out, &seed);
}

template <typename T>
void Tape<T>::sweep(const Var<T>& out, const Tensor<T>* seed) {
  VG_CHECK(grad_enabled_, "backward: the tape is in no-grad mode (nothing was recorded)");
  for (const int i : touched_) nodes_[static_cast<size_t>(i)]->grad_ready = false;  // the last sweep's
  touched_.clear();
  backward_calls_ = 0;
  if (!needs_grad(out.id())) return;
  Tensor<T>& g0 = grad_buffer(out.id());
  if (seed) {
    g0.add_(*seed);
  } else {
    g0[0] += T(1);  // d loss / d loss for a one-element loss, without a seed tensor
  }
  for (auto it = ops_.rbegin(); it != ops_.rend(); ++it) {  // leaves have no backward
    if (*it > out.id()) continue;
    Node<T>& n = *nodes_[static_cast<size_t>(*it)];
    if (!n.requires_grad || !n.backward || !n.grad_ready) continue;
    n.backward(*this, n);
    ++backward_calls_;
  }
}

template <typename T>
Tensor<T> Tape<T>::grad(const Var<T>& v) const {
  VG_CHECK(v.valid() && v.tape_ptr() == this, "grad: value is not of this tape");
  const Node<T>& n = node(v.id());
  if (n.param) return n.param->grad;
  if (n.grad_ready) return n.grad;
  return Tensor<T>::zeros(n.val().shape());
}

template <typename T>
void Tape<T>::copy_grad(const Var<T>& v, T* out, Index count) const {
  VG_CHECK(v.valid() && v.tape_ptr() == this, "copy_grad: value is not of this tape");
  const Node<T>& n = node(v.id());
  VG_CHECK(count == n.val().size(), "copy_grad: room for " << count << " values, the gradient has " << n.val().size());
  const Tensor<T>* g = n.param ? &n.param->grad : (n.grad_ready ? &n.grad : nullptr);
  if (g && g->size() == count) {
    std::copy(g->data(), g->data() + count, out);
  } else {
    std::fill(out, out + count, T(0));
  }
}

template <typename T>
bool Tape<T>::has_grad(const Var<T>& v) const {
  const Node<T>& n = node(v.id());
  return n.grad_ready || (n.param != nullptr && n.requires_grad);
}

template class Tape<float>;
template class Tape<double>;

}  // namespace voxgrasp
