#include "core/gradcheck.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/ops_elementwise.h"
#include "core/ops_reduce.h"
#include "core/random.h"

namespace voxgrasp {

bool GradcheckOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(eps > 0)) os << "eps " << eps << " must be positive";
  else if (!(atol >= 0) || !(rtol >= 0)) os << "atol " << atol << " / rtol " << rtol << " must be >= 0";
  if (os.str().empty()) return true;
  if (why) *why = os.str();
  return false;
}

std::string GradcheckReport::str() const {
  std::ostringstream os;
  os.precision(10);
  os << "gradcheck " << op << ": " << (ok ? "ok" : "FAIL") << ", " << failures << "/" << checked
     << " elements out of tolerance";
  if (element >= 0)
    os << "; worst " << input << "[" << element << "]: analytic " << analytic << ", numeric " << numeric << ", |diff| "
       << abs_error;
  return os.str();
}

namespace {

// Evaluates f on a fresh tape and reduces to a scalar with the fixed weights R (built on first use).
struct Evaluator {
  const GradcheckFn& f;
  const std::vector<GradcheckInput>& inputs;
  std::vector<Tensor<double>> values;  // current (possibly perturbed) input values
  Tensor<double> R;
  bool have_R = false;
  std::uint64_t seed;
  Tape<double> tape;

  Var<double> build(bool leaves_need_grad) {
    tape.clear();
    std::vector<Var<double>> leaves;
    leaves.reserve(values.size());
    for (const Tensor<double>& v : values) leaves.push_back(tape.input(v, leaves_need_grad));
    Var<double> out = f(tape, leaves);
    VG_CHECK(out.valid(), "gradcheck: the function returned an invalid value");
    if (out.size() == 1) return out;
    if (!have_R) {
      Rng rng(seed);
      R = Tensor<double>(out.shape());
      for (Index i = 0; i < R.size(); ++i) R[i] = rng.uniform(-1.0, 1.0);
      have_R = true;
    }
    VG_CHECK(R.shape() == out.shape(), "gradcheck: output shape changed from " << R.shape() << " to " << out.shape());
    return sum(mul(out, tape.constant(R)));
  }
  double value() { return build(false).item(); }
};

}  // namespace

GradcheckReport gradcheck(const std::string& op, const GradcheckFn& f, const std::vector<GradcheckInput>& inputs,
                          const std::vector<Parameter<double>*>& params, const GradcheckOptions& options) {
  std::string why;
  VG_CHECK(options.IsValid(&why), "gradcheck: " << why);
  Evaluator ev{f, inputs, {}, {}, false, options.seed, {}};
  for (const GradcheckInput& in : inputs) ev.values.push_back(in.value);

  // Analytic gradients.
  for (Parameter<double>* p : params) p->zero_grad();
  std::vector<Var<double>> leaves;
  Var<double> loss = ev.build(true);
  ev.tape.backward(loss);
  std::vector<Tensor<double>> analytic;
  for (size_t k = 0; k < inputs.size(); ++k)
    analytic.push_back(ev.tape.grad(Var<double>(&ev.tape, static_cast<int>(k))));
  std::vector<Tensor<double>> panalytic;
  for (Parameter<double>* p : params) panalytic.push_back(p->grad);

  GradcheckReport rep;
  rep.op = op;
  double worst_excess = -1e300;
  auto compare = [&](const std::string& name, Index i, double a, double num) {
    const double diff = std::abs(a - num);
    const double tol = options.atol + options.rtol * std::abs(num);
    const double excess = diff - tol;
    ++rep.checked;
    if (!(diff <= tol)) {
      ++rep.failures;
      rep.ok = false;
    }
    if (excess > worst_excess || std::isnan(diff)) {
      worst_excess = std::isnan(diff) ? 1e300 : excess;
      rep.input = name;
      rep.element = i;
      rep.analytic = a;
      rep.numeric = num;
      rep.abs_error = diff;
    }
  };

  const double h = options.eps;
  for (size_t k = 0; k < inputs.size(); ++k) {
    Tensor<double>& v = ev.values[k];
    for (Index i = 0; i < v.size(); ++i) {
      const double orig = v[i];
      v[i] = orig + h;
      const double fp = ev.value();
      v[i] = orig - h;
      const double fm = ev.value();
      v[i] = orig;
      compare(inputs[k].name, i, analytic[k][i], (fp - fm) / (2 * h));
    }
  }
  for (size_t k = 0; k < params.size(); ++k) {
    Parameter<double>& p = *params[k];
    for (Index i = 0; i < p.value.size(); ++i) {
      const double orig = p.value[i];
      p.value[i] = orig + h;
      const double fp = ev.value();
      p.value[i] = orig - h;
      const double fm = ev.value();
      p.value[i] = orig;
      compare(p.name, i, panalytic[k][i], (fp - fm) / (2 * h));
    }
  }
  return rep;
}

}  // namespace voxgrasp
