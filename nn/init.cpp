// He and Xavier initialisation.
#include "nn/init.h"

#include <cmath>

#include "core/error.h"

namespace voxgrasp {

InitKind init_for(ActivationKind next) {
  switch (next) {
    case ActivationKind::Elu:
    case ActivationKind::Relu:
    case ActivationKind::Softplus: return InitKind::He;
    default: return InitKind::Xavier;
  }
}

template <typename T>
Tensor<T> he_normal(const Shape& shape, Index fan_in, Rng& rng) {
  VG_CHECK(fan_in > 0, "he_normal: fan_in is " << fan_in << ", expected > 0");
  Tensor<T> t(shape);
  const double sd = std::sqrt(2.0 / static_cast<double>(fan_in));
  for (Index i = 0; i < t.size(); ++i) t[i] = static_cast<T>(rng.normal(0.0, sd));
  return t;
}

template <typename T>
Tensor<T> xavier_uniform(const Shape& shape, Index fan_in, Index fan_out, Rng& rng) {
  VG_CHECK(fan_in > 0 && fan_out > 0,
           "xavier_uniform: fan_in " << fan_in << ", fan_out " << fan_out << ", expected > 0");
  Tensor<T> t(shape);
  const double a = std::sqrt(6.0 / static_cast<double>(fan_in + fan_out));
  for (Index i = 0; i < t.size(); ++i) t[i] = static_cast<T>(rng.uniform(-a, a));
  return t;
}

template <typename T>
Tensor<T> init_weight(InitKind kind, const Shape& shape, Index fan_in, Index fan_out, Rng& rng) {
  return kind == InitKind::He ? he_normal<T>(shape, fan_in, rng) : xavier_uniform<T>(shape, fan_in, fan_out, rng);
}

template Tensor<float> he_normal(const Shape&, Index, Rng&);
template Tensor<double> he_normal(const Shape&, Index, Rng&);
template Tensor<float> xavier_uniform(const Shape&, Index, Index, Rng&);
template Tensor<double> xavier_uniform(const Shape&, Index, Index, Rng&);
template Tensor<float> init_weight(InitKind, const Shape&, Index, Index, Rng&);
template Tensor<double> init_weight(InitKind, const Shape&, Index, Index, Rng&);

}  // namespace voxgrasp
