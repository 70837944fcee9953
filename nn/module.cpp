// Module: parameter / buffer registry with hierarchical names and a train/eval flag.
#include "nn/module.h"

#include "core/error.h"

namespace voxgrasp {

void copy_module_state_check(bool ok, const std::string& what) { VG_CHECK(ok, what); }

template <typename T>
std::vector<Parameter<T>*> Module<T>::parameters() {
  std::vector<Parameter<T>*> out;
  for (auto& p : params_) out.push_back(p.get());
  for (auto& c : children_) {
    auto sub = c.second->parameters();
    out.insert(out.end(), sub.begin(), sub.end());
  }
  return out;
}

template <typename T>
std::vector<const Parameter<T>*> Module<T>::parameters() const {
  std::vector<const Parameter<T>*> out;
  for (const auto& p : params_) out.push_back(p.get());
  for (const auto& c : children_) {
    auto sub = static_cast<const Module<T>&>(*c.second).parameters();
    out.insert(out.end(), sub.begin(), sub.end());
  }
  return out;
}

template <typename T>
std::vector<Buffer<T>*> Module<T>::buffers() {
  std::vector<Buffer<T>*> out;
  for (auto& b : buffers_) out.push_back(b.get());
  for (auto& c : children_) {
    auto sub = c.second->buffers();
    out.insert(out.end(), sub.begin(), sub.end());
  }
  return out;
}

template <typename T>
std::vector<const Buffer<T>*> Module<T>::buffers() const {
  std::vector<const Buffer<T>*> out;
  for (const auto& b : buffers_) out.push_back(b.get());
  for (const auto& c : children_) {
    auto sub = static_cast<const Module<T>&>(*c.second).buffers();
    out.insert(out.end(), sub.begin(), sub.end());
  }
  return out;
}

template <typename T>
Parameter<T>* Module<T>::find_parameter(const std::string& name) {
  for (Parameter<T>* p : parameters())
    if (p->name == name) return p;
  return nullptr;
}

template <typename T>
Buffer<T>* Module<T>::find_buffer(const std::string& name) {
  for (Buffer<T>* b : buffers())
    if (b->name == name) return b;
  return nullptr;
}

template <typename T>
Index Module<T>::num_parameters() const {
  Index n = 0;
  for (const Parameter<T>* p : parameters()) n += p->size();
  return n;
}

template <typename T>
void Module<T>::train(bool on) {
  training_ = on;
  for (auto& c : children_) c.second->train(on);
}

template <typename T>
void Module<T>::set_requires_grad(bool on) {
  requires_grad_ = on;
  for (auto& c : children_) c.second->set_requires_grad(on);
}

template <typename T>
Var<T> Module<T>::leaf(Tape<T>& tape, Parameter<T>& p) const {
  if (requires_grad_) return tape.param(p);
  NoGradGuard<T> guard(tape);  // a parameter leaf recorded without gradient
  return tape.param(p);
}

template <typename T>
void Module<T>::zero_grad() {
  for (Parameter<T>* p : parameters()) p->zero_grad();
}

template <typename T>
Parameter<T>& Module<T>::add_parameter(const std::string& name, Tensor<T> value) {
  for (const auto& p : params_)
    VG_CHECK(p->name != prefix_ + name, "module: parameter '" << name << "' registered twice");
  params_.push_back(std::make_unique<Parameter<T>>(prefix_ + name, std::move(value)));
  return *params_.back();
}

template <typename T>
Buffer<T>& Module<T>::add_buffer(const std::string& name, Tensor<T> value) {
  for (const auto& b : buffers_)
    VG_CHECK(b->name != prefix_ + name, "module: buffer '" << name << "' registered twice");
  buffers_.push_back(std::make_unique<Buffer<T>>(Buffer<T>{prefix_ + name, std::move(value)}));
  return *buffers_.back();
}

template <typename T>
void Module<T>::check_new_child(const std::string& name) const {
  VG_CHECK(!name.empty() && name.find('.') == std::string::npos,
           "module: submodule name '" << name << "' must be non-empty without '.'");
  for (const auto& c : children_) VG_CHECK(c.first != name, "module: submodule '" << name << "' registered twice");
}

template <typename T>
void Module<T>::add_prefix(const std::string& prefix) {
  prefix_ = prefix + prefix_;
  for (auto& p : params_) p->name = prefix + p->name;
  for (auto& b : buffers_) b->name = prefix + b->name;
  for (auto& c : children_) c.second->add_prefix(prefix);
}

template class Module<float>;
template class Module<double>;

}  // namespace voxgrasp
