// The reference L-BFGS-B 3.0 (Fortran, liblbfgsb) through its reverse-communication loop; see
// lbfgsb_reference.h for what the wrapper adds.
#include "plan/lbfgsb_reference.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

// L-BFGS-B 3.0's driver (lbfgsb.f). Fortran passes everything by reference; gfortran appends the
// lengths of the CHARACTER*60 arguments task and csave; LOGICAL is a 4-byte int.
extern "C" void setulb_(const int* n, const int* m, double* x, const double* l, const double* u, const int* nbd,
                        double* f, double* g, const double* factr, const double* pgtol, double* wa, int* iwa,
                        char* task, const int* iprint, char* csave, int* lsave, int* isave, double* dsave,
                        std::size_t task_length, std::size_t csave_length);

namespace voxgrasp {

namespace {

constexpr int kTaskLength = 60;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The Fortran code's state for one solve: its workspace and the reverse-communication strings.
class FortranLbfgsb {
 public:
  FortranLbfgsb(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const LbfgsbOptions& options)
      : n_(static_cast<int>(lower.size())),
        m_(options.memory),
        lower_(lower),
        upper_(upper),
        nbd_(n_),
        wa_(2 * static_cast<std::size_t>(m_) * n_ + 5 * static_cast<std::size_t>(n_) +
            11 * static_cast<std::size_t>(m_) * m_ + 8 * static_cast<std::size_t>(m_)),
        iwa_(3 * static_cast<std::size_t>(n_)),
        factr_(options.ftol / kEps),
        pgtol_(options.pgtol) {
    for (int i = 0; i < n_; ++i) {
      const bool lo = std::isfinite(lower[i]), hi = std::isfinite(upper[i]);
      nbd_[i] = lo && hi ? 2 : lo ? 1 : hi ? 3 : 0;  // the code's bound types
      // Infinite bounds are never read for nbd = 0, 1, 3, but keep them finite for the code.
      if (!lo) lower_[i] = 0.0;
      if (!hi) upper_[i] = 0.0;
    }
    set_task("START");
  }

  // One call of setulb: x, f and g in, x (a new point to evaluate) out; returns the task.
  std::string step(Eigen::VectorXd* x, double* f, Eigen::VectorXd* g) {
    const int iprint = -1;
    setulb_(&n_, &m_, x->data(), lower_.data(), upper_.data(), nbd_.data(), f, g->data(), &factr_, &pgtol_, wa_.data(),
            iwa_.data(), task_, &iprint, csave_, lsave_, isave_, dsave_, kTaskLength, kTaskLength);
    return task();
  }

  std::string task() const {
    std::string t(task_, kTaskLength);
    t.erase(t.find_last_not_of(' ') + 1);
    return t;
  }
  void set_task(const char* text) {
    std::memset(task_, ' ', kTaskLength);
    std::memcpy(task_, text, std::min<std::size_t>(std::strlen(text), kTaskLength));
  }

 private:
  int n_, m_;
  Eigen::VectorXd lower_, upper_;
  std::vector<int> nbd_;
  std::vector<double> wa_;
  std::vector<int> iwa_;
  double factr_, pgtol_;
  char task_[kTaskLength];
  char csave_[kTaskLength];
  int lsave_[4] = {};
  int isave_[44] = {};
  double dsave_[29] = {};
};

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// The reverse-communication loop with the wrapper's limits, clamping and barrier handling.
class ReferenceSolve {
 public:
  ReferenceSolve(const LbfgsbObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                 Eigen::VectorXd* x_inout, const LbfgsbOptions& options)
      : f_(f), lower_(lower), upper_(upper), x_inout_(x_inout), options_(options), fortran_(lower, upper, options) {}

  LbfgsbSummary run() {
    const Eigen::Index n = x_inout_->size();
    x_ = x_inout_->cwiseMax(lower_).cwiseMin(upper_);
    g_.setZero(n);
    double f = 0.0;  // what the Fortran code is told at x_
    while (true) {
      const std::string task = fortran_.step(&x_, &f, &g_);
      if (starts_with(task, "FG")) {
        if (sum_.evaluations >= options_.max_evaluations)
          return finish_at_best(LbfgsbStatus::kMaxEvaluations, "reached max_evaluations");
        const Eigen::VectorXd at = x_.cwiseMax(lower_).cwiseMin(upper_);
        f = evaluate(at, &g_);
        const bool finite = std::isfinite(f) && g_.allFinite();
        if (!have_iterate_) {  // the starting point
          sum_.initial_cost = f;
          if (!finite) return invalid_start(f);
          accept(at, f, g_);
          if (options_.max_iterations == 0) return finish_at_iteration_limit(f);
          continue;
        }
        if (finite) {
          remember_best(at, f, g_);
          decreased_ = decreased_ || f < fk_;
        } else {  // a barrier: an overshoot for the line search to back off from
          ++nonfinite_;
          f = fk_ + std::max(1.0, std::abs(fk_));
          g_ = gk_;
        }
        last_finite_ = finite;
      } else if (starts_with(task, "NEW_X")) {
        if (!last_finite_)  // a guard: the Fortran code accepted a barrier point (see the header)
          return finish_at_best(LbfgsbStatus::kAtBarrier, "line search ended on a non-finite cost");
        ++sum_.iterations;
        const double f_old = fk_;
        accept(x_.cwiseMax(lower_).cwiseMin(upper_), f, g_);
        if (sum_.iterations >= options_.max_iterations) return finish_at_iteration_limit(f_old);
      } else if (starts_with(task, "CONV")) {
        const bool pg = task.find("PGTOL") != std::string::npos;
        return finish_at_best(pg ? LbfgsbStatus::kConverged : LbfgsbStatus::kFunctionTolerance, task);
      } else if (starts_with(task, "ABNO")) {  // at the barrier when only non-finite trials could have lowered f
        return finish_at_best(
            nonfinite_ > 0 && !decreased_ ? LbfgsbStatus::kAtBarrier : LbfgsbStatus::kLineSearchFailed, task);
      } else {  // ERROR (inputs the checks above let through) or an unknown task
        return finish_at_best(LbfgsbStatus::kInvalidInput, "L-BFGS-B 3.0: " + task);
      }
    }
  }

 private:
  double evaluate(const Eigen::VectorXd& at, Eigen::VectorXd* grad) {
    const Eigen::Index n = at.size();
    grad->setZero(n);
    const double value = f_(at, grad);
    ++sum_.evaluations;
    VG_CHECK(grad->size() == n,
             "lbfgsb_minimize: objective wrote a gradient of " << grad->size() << " values, expected " << n);
    return value;
  }

  // x_k: the current iterate. Accepted steps decrease f, except after a Fortran line-search
  // warning; the best point evaluated is kept apart (remember_best) and is what a solve returns.
  void accept(const Eigen::VectorXd& x, double f, const Eigen::VectorXd& g) {
    xk_ = x;
    fk_ = f;
    gk_ = g;
    have_iterate_ = true;
    last_finite_ = true;
    nonfinite_ = 0;
    decreased_ = false;
    remember_best(x, f, g);
  }
  void remember_best(const Eigen::VectorXd& x, double f, const Eigen::VectorXd& g) {
    if (f < best_f_) {
      best_x_ = x;
      best_f_ = f;
      best_g_ = g;
    }
  }

  LbfgsbSummary invalid_start(double f) {
    *x_inout_ = x_.cwiseMax(lower_).cwiseMin(upper_);
    sum_.status = LbfgsbStatus::kInvalidInput;
    sum_.final_cost = f;
    sum_.projected_gradient_norm = kInf;
    std::ostringstream os;
    os << "non-finite " << (std::isfinite(f) ? "gradient" : "cost") << " at the start (cost " << f << ")";
    sum_.message = os.str();
    return sum_;
  }

  LbfgsbSummary finish(LbfgsbStatus status, std::string message, const Eigen::VectorXd& x, double f,
                       const Eigen::VectorXd& g) {
    sum_.status = status;
    sum_.message = std::move(message);
    sum_.final_cost = f;
    sum_.projected_gradient_norm = lbfgsb::projected_gradient_norm(x, g, lower_, upper_);
    *x_inout_ = x;
    return sum_;
  }
  // At an iteration limit: the Fortran code's own stopping tests (it would make them on its next
  // call) decide first, as the own solver makes them before its limit test. f_old: f before x_k.
  LbfgsbSummary finish_at_iteration_limit(double f_old) {
    const double pg = lbfgsb::projected_gradient_norm(xk_, gk_, lower_, upper_);
    if (pg <= options_.pgtol) return finish_at_best(LbfgsbStatus::kConverged, "projected gradient <= pgtol");
    const double reduction = (f_old - fk_) / std::max({std::abs(f_old), std::abs(fk_), 1.0});
    if (sum_.iterations > 0 && reduction <= options_.ftol)
      return finish_at_best(LbfgsbStatus::kFunctionTolerance, "relative reduction <= ftol");
    return finish_at_best(LbfgsbStatus::kMaxIterations, "reached max_iterations");
  }
  // The summary at the best point evaluated: x_k, or a lower trial point when the Fortran code
  // accepted a worse one after a line-search warning (its iterates need not decrease then).
  LbfgsbSummary finish_at_best(LbfgsbStatus status, std::string message) {
    return best_f_ < fk_ ? finish(status, std::move(message), best_x_, best_f_, best_g_)
                         : finish(status, std::move(message), xk_, fk_, gk_);
  }

  const LbfgsbObjective& f_;
  const Eigen::VectorXd& lower_;
  const Eigen::VectorXd& upper_;
  Eigen::VectorXd* x_inout_;
  const LbfgsbOptions& options_;
  FortranLbfgsb fortran_;
  LbfgsbSummary sum_;
  Eigen::VectorXd x_, g_;    // [n] the Fortran code's point and gradient
  Eigen::VectorXd xk_, gk_;  // [n] the current iterate and its gradient
  double fk_ = kInf;         // f at x_k
  Eigen::VectorXd best_x_, best_g_;
  double best_f_ = kInf;
  bool have_iterate_ = false;
  bool last_finite_ = true;  // the last evaluation was finite
  // Since the last accepted iterate: trials with a non-finite cost, and whether a finite one fell
  // below f_k (ABNORMAL with only the former is kAtBarrier).
  int nonfinite_ = 0;
  bool decreased_ = false;
};

}  // namespace

LbfgsbSummary reference_lbfgsb_minimize(const LbfgsbObjective& f, const Eigen::VectorXd& lower,
                                        const Eigen::VectorXd& upper, Eigen::VectorXd* x_inout,
                                        const LbfgsbOptions& options) {
  lbfgsb::check_minimize_inputs(f, lower, upper, x_inout, options);
  return ReferenceSolve(f, lower, upper, x_inout, options).run();
}

}  // namespace voxgrasp
