// Finite-difference gradient check (double, central differences) for ops, layers, whole models
// and objectives built on the tape.
//
//   auto report = voxgrasp::gradcheck(
//       "conv3d",
//       [&](TapeD& tape, const std::vector<VarD>& in) { return conv3d(in[0], in[1], opt); },
//       {{"x", x}, {"weight", w}});                   // each becomes tape.input(...)
//   EXPECT_TRUE(report.ok) << report.str();
//
// Parameters that f itself puts on the tape with tape.param(p) are checked too when listed in
// `params` (their values are perturbed in place and restored; their grads are zeroed first).
// A non-scalar output is reduced as Σ out ⊙ R with fixed random weights R, so every output
// element's gradient is exercised. Every element of every input is compared:
//   |analytic − numeric| <= atol + rtol·|numeric|.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/parameter.h"
#include "core/tape.h"
#include "core/tensor.h"

namespace voxgrasp {

struct GradcheckOptions {
  double eps = 1e-6;  // central-difference step
  double atol = 1e-6;
  double rtol = 1e-5;
  std::uint64_t seed = 7;  // for the output weights R
  bool IsValid(std::string* why) const;
};

struct GradcheckInput {
  std::string name;
  Tensor<double> value;
};

// Result of a check; names the worst element (largest excess over the tolerance, or the largest
// error if all pass).
struct GradcheckReport {
  bool ok = true;
  std::string op;
  std::string input;   // name of the input or parameter holding the worst element
  Index element = -1;  // flat index of the worst element in that input
  double analytic = 0.0;
  double numeric = 0.0;
  double abs_error = 0.0;
  Index checked = 0;   // number of elements compared
  Index failures = 0;  // number of elements out of tolerance
  explicit operator bool() const { return ok; }
  // One line: "gradcheck conv3d: FAIL 3/250 elements; worst weight[17]: analytic 0.1 numeric 0.2 ..."
  std::string str() const;
};

using GradcheckFn = std::function<Var<double>(Tape<double>&, const std::vector<Var<double>>&)>;

GradcheckReport gradcheck(const std::string& op, const GradcheckFn& f, const std::vector<GradcheckInput>& inputs,
                          const std::vector<Parameter<double>*>& params = {}, const GradcheckOptions& options = {});

}  // namespace voxgrasp
