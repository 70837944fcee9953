// Helpers for the core tests: random tensors from a seed.
#pragma once

#include "core/random.h"
#include "core/tensor.h"

namespace voxgrasp::test {

// Uniform in [lo, hi).
inline Tensor<double> uniform(const Shape& s, std::uint64_t seed, double lo = -1.0, double hi = 1.0) {
  Rng rng(seed);
  Tensor<double> t(s);
  for (Index i = 0; i < t.size(); ++i) t[i] = rng.uniform(lo, hi);
  return t;
}

// Uniform in ±[lo, hi) with a random sign: away from 0 (ReLU/ELU kinks, division).
inline Tensor<double> away_from_zero(const Shape& s, std::uint64_t seed, double lo = 0.1, double hi = 1.0) {
  Rng rng(seed);
  Tensor<double> t(s);
  for (Index i = 0; i < t.size(); ++i) t[i] = rng.uniform(lo, hi) * (rng.bernoulli(0.5) ? 1 : -1);
  return t;
}

}  // namespace voxgrasp::test
