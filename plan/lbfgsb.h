// L-BFGS-B: bound-constrained limited-memory quasi-Newton minimisation, after Byrd, Lu, Nocedal
// and Zhu, "A limited memory algorithm for bound constrained optimization" (SIAM J. Sci. Comput.
// 16(5), 1995), with the projection step of Morales and Nocedal's 2011 remark (L-BFGS-B 3.0).
//
// Each iteration: (1) the generalised Cauchy point (GCP) of the quadratic model along the projected
// steepest-descent path x(t) = P(x - t g); (2) subspace minimisation of the model over the variables
// that are free at the GCP (direct primal method), projected into the box (or backtracked when the
// projection does not give a descent direction); (3) a Moré–Thuente line search (strong Wolfe
// conditions) along d = x̄ - x, capped at the largest step that stays inside the box; (4) a
// compact limited-memory BFGS update, skipped when sᵀy <= eps·‖y‖².
//
// The objective is never evaluated outside [lower, upper]: every trial point is clamped to the box.
//
//   Eigen::VectorXd x = ...;                      // start (projected into the box first)
//   auto summary = voxgrasp::lbfgsb_minimize(f, lower, upper, &x);
//   if (!summary) spdlog::warn("{}", summary.str());
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

namespace voxgrasp {

// Which implementation solves: the own one (this file) or the reference Fortran code
// (plan/lbfgsb_reference.h). Names "own", "reference".
enum class LbfgsbSolver { kOwn, kReference };
const char* to_string(LbfgsbSolver solver);
LbfgsbSolver lbfgsb_solver_from_string(const std::string& name);  // throws listing the names

struct LbfgsbOptions {
  LbfgsbSolver solver = LbfgsbSolver::kOwn;
  int memory = 10;            // m, number of (s, y) correction pairs kept
  int max_iterations = 200;   // accepted steps
  int max_evaluations = 500;  // objective calls in total, initial point included
  double pgtol = 1e-8;        // stop when ‖x - P(x - g)‖∞ <= pgtol
  // Stop when (f_k - f_{k+1}) / max(|f_k|, |f_{k+1}|, 1) <= ftol (the Fortran code's factr·eps;
  // ftol = 1e-12 is factr ≈ 4.5e3). Set 0 to rely on pgtol only.
  double ftol = 1e-12;
  // The own solver's line search (the reference code has its own constants: 1e-3, 0.9, 20).
  double wolfe_c1 = 1e-4;                // sufficient decrease, 0 < c1 < c2 < 1
  double wolfe_c2 = 0.9;                 // curvature (strong Wolfe: |φ'(α)| <= c2·|φ'(0)|)
  int max_line_search_evaluations = 20;  // per line search, before it counts as failed

  bool IsValid(std::string* why) const;
};

enum class LbfgsbStatus {
  kConverged,          // projected gradient inf-norm <= pgtol
  kFunctionTolerance,  // relative reduction <= ftol, or the line search failed where the
                       // quasi-Newton model predicted a decrease below f's rounding error (f is
                       // minimised to its own precision)
  kMaxIterations,
  kMaxEvaluations,
  kLineSearchFailed,  // no acceptable step, even along steepest descent with fresh memory
  kAtBarrier,         // the same, because every trial that could lower f had a non-finite cost: x is
                      // at the edge of f's finite domain (a barrier such as the planner's collisions).
                      // The own solver judges its last (steepest-descent) search; the reference
                      // code every search since its last accepted step
  kInvalidInput,      // non-finite cost or gradient at the starting point
};

const char* to_string(LbfgsbStatus status);

struct LbfgsbSummary {
  LbfgsbStatus status = LbfgsbStatus::kInvalidInput;
  int iterations = 0;                    // accepted steps
  int evaluations = 0;                   // objective calls, initial point included
  double initial_cost = 0.0;             // at the (projected) start
  double final_cost = 0.0;               // at the returned x
  double projected_gradient_norm = 0.0;  // ‖x - P(x - g)‖∞ at the returned x
  int skipped_updates = 0;               // BFGS pairs rejected by the curvature test
  int memory_resets = 0;                 // line-search failures that restarted from steepest descent
  std::string message;                   // one line on why it stopped

  // True for kConverged and kFunctionTolerance: x is a (numerically) stationary point.
  explicit operator bool() const;
  std::string str() const;
};

// f(x, grad) returns the cost at x and writes the gradient (resized to x.size() before the call).
// x always lies within [lower, upper].
using LbfgsbObjective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* grad)>;

// Minimises f over the box lower <= x <= upper with options.solver; ±infinity bounds mean
// unbounded. *x is the start
// (projected into the box first) and receives the best point found. Throws voxgrasp::Error on
// structural errors (null x, size mismatch, NaN or inverted bounds, invalid options, gradient of
// the wrong size); a non-finite cost or gradient at the start returns kInvalidInput.
LbfgsbSummary lbfgsb_minimize(const LbfgsbObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                              Eigen::VectorXd* x, const LbfgsbOptions& options = {});

// ---- Building blocks, public so that tests can check each against a brute-force reference. ----
namespace lbfgsb {

// Compact limited-memory BFGS matrix B = θI − W M Wᵀ with W = [Y, θS] (n × 2k) and
// M = [[−D, Lᵀ], [L, θSᵀS]]⁻¹, where D = diag(sᵢᵀyᵢ) and L is the strictly lower triangle of SᵀY
// (Byrd, Nocedal, Schnabel 1994). Pairs are ordered oldest first; θ = yᵀy / sᵀy of the newest.
class CompactBfgs {
 public:
  CompactBfgs(int n, int memory);

  // Adds (s, y) if sᵀy > eps·‖y‖² (eps = machine epsilon), dropping the oldest pair when full.
  // Returns false (and leaves the matrix unchanged) when the pair is rejected or would make the
  // middle matrix singular.
  bool add(const Eigen::VectorXd& s, const Eigen::VectorXd& y);
  void reset();

  int n() const { return n_; }
  int pairs() const { return static_cast<int>(S_.cols()); }
  double theta() const { return theta_; }
  const Eigen::MatrixXd& W() const { return W_; }         // n × 2k
  const Eigen::MatrixXd& M() const { return M_; }         // 2k × 2k
  const Eigen::MatrixXd& K() const { return K_; }         // M⁻¹
  Eigen::VectorXd times(const Eigen::VectorXd& v) const;  // B·v
  Eigen::MatrixXd dense() const;                          // B as an n × n matrix (tests)

 private:
  bool rebuild();
  int n_;
  int memory_;
  double theta_ = 1.0;
  Eigen::MatrixXd S_, Y_;  // n × k, oldest first
  Eigen::MatrixXd W_, M_, K_;
};

// The generalised Cauchy point: the first local minimiser of the model
// m(z) = gᵀ(z − x) + ½ (z − x)ᵀ B (z − x) along x(t) = P(x − t g).
struct CauchyPoint {
  Eigen::VectorXd xcp;   // the GCP (inside the box)
  Eigen::VectorXd c;     // Wᵀ(xcp − x), 2k
  Eigen::VectorXi free;  // 1 where lower < xcp < upper (the subspace variables), else 0
  double t = 0.0;        // path parameter of the GCP
  int breakpoints_passed = 0;
};
CauchyPoint cauchy_point(const Eigen::VectorXd& x, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, const CompactBfgs& B);

// Subspace minimisation (direct primal method): minimises the model over the free variables of
// the GCP, then projects into the box; when the projected point is not a descent direction from x,
// backtracks along the unconstrained step instead. Returns x̄, inside the box.
Eigen::VectorXd subspace_minimization(const Eigen::VectorXd& x, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper, const CauchyPoint& gcp, const CompactBfgs& B);

// Moré–Thuente line search (MINPACK-2 dcsrch/dcstep) on φ(α) for α in [0, alpha_max]:
// finds α with φ(α) <= φ(0) + c1·α·φ'(0) and |φ'(α)| <= c2·|φ'(0)|. phi(α, &dphi) returns φ(α)
// and writes φ'(α); a non-finite φ(α) makes the search retreat towards the best step so far.
struct LineSearchResult {
  bool ok = false;  // strong Wolfe satisfied, or stopped at alpha_max with decrease
  double alpha = 0.0;
  double phi = 0.0;
  double dphi = 0.0;
  int evaluations = 0;
  int nonfinite = 0;       // trials whose cost or derivative was not finite
  bool decreased = false;  // some finite trial had φ(α) < φ(0)
  std::string message;
};
LineSearchResult more_thuente(const std::function<double(double, double*)>& phi, double phi0, double dphi0,
                              double alpha0, double alpha_max, double c1, double c2, int max_evaluations,
                              double xtol = 0.1);

// ‖x − P(x − g)‖∞.
double projected_gradient_norm(const Eigen::VectorXd& x, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                               const Eigen::VectorXd& upper);

// Throws voxgrasp::Error unless the options are valid, x is given and NaN-free, and the bounds
// have x's size with lower <= upper, lower < +inf and upper > -inf (both solvers' checks).
void check_minimize_inputs(const LbfgsbObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const Eigen::VectorXd* x, const LbfgsbOptions& options);

}  // namespace lbfgsb
}  // namespace voxgrasp
