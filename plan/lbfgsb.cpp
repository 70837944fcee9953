// L-BFGS-B (Byrd, Lu, Nocedal, Zhu 1995; L-BFGS-B 3.0 subspace projection, Morales & Nocedal 2011).
// Sections: options and summary; compact representation; generalised Cauchy point; subspace
// minimisation; Moré–Thuente line search; the driver.
#include "plan/lbfgsb.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "core/enum_names.h"
#include "core/error.h"
#include "plan/lbfgsb_reference.h"

namespace voxgrasp {

namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Largest step along an unbounded direction (the Fortran code's `big`).
constexpr double kBigStep = 1e10;

bool all_finite(const Eigen::VectorXd& v) { return v.allFinite(); }

Eigen::VectorXd clamp_to_box(const Eigen::VectorXd& x, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  return x.cwiseMax(lower).cwiseMin(upper);
}
}  // namespace

// =============================================================================================
// Options and summary
// =============================================================================================

bool LbfgsbOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (memory < 1) os << "memory is " << memory << ", expected >= 1";
  else if (max_iterations < 0) os << "max_iterations is " << max_iterations << ", expected >= 0";
  else if (max_evaluations < 1) os << "max_evaluations is " << max_evaluations << ", expected >= 1";
  else if (!(pgtol >= 0.0)) os << "pgtol is " << pgtol << ", expected >= 0";
  else if (!(ftol >= 0.0)) os << "ftol is " << ftol << ", expected >= 0";
  else if (!(wolfe_c1 > 0.0 && wolfe_c1 < wolfe_c2 && wolfe_c2 < 1.0))
    os << "wolfe_c1 = " << wolfe_c1 << ", wolfe_c2 = " << wolfe_c2 << ", expected 0 < c1 < c2 < 1";
  else if (max_line_search_evaluations < 1)
    os << "max_line_search_evaluations is " << max_line_search_evaluations << ", expected >= 1";
  const std::string msg = os.str();
  if (why != nullptr) *why = msg;
  return msg.empty();
}

const char* to_string(LbfgsbStatus status) {
  switch (status) {
    case LbfgsbStatus::kConverged: return "converged";
    case LbfgsbStatus::kFunctionTolerance: return "function tolerance";
    case LbfgsbStatus::kMaxIterations: return "max iterations";
    case LbfgsbStatus::kMaxEvaluations: return "max evaluations";
    case LbfgsbStatus::kLineSearchFailed: return "line search failed";
    case LbfgsbStatus::kAtBarrier: return "at barrier";
    case LbfgsbStatus::kInvalidInput: return "invalid input";
  }
  return "unknown";
}

namespace {
constexpr EnumName<LbfgsbSolver> kSolverNames[] = {{LbfgsbSolver::kOwn, "own"},
                                                   {LbfgsbSolver::kReference, "reference"}};
}  // namespace

const char* to_string(LbfgsbSolver solver) { return enum_name(solver, kSolverNames); }

LbfgsbSolver lbfgsb_solver_from_string(const std::string& name) {
  return enum_from_name(name, kSolverNames, "unknown L-BFGS-B solver");
}

LbfgsbSummary::operator bool() const {
  return status == LbfgsbStatus::kConverged || status == LbfgsbStatus::kFunctionTolerance;
}

std::string LbfgsbSummary::str() const {
  std::ostringstream os;
  os << "L-BFGS-B " << to_string(status) << " after " << iterations << " iterations, " << evaluations
     << " evaluations: cost " << initial_cost << " -> " << final_cost << ", |pg|inf " << projected_gradient_norm;
  if (skipped_updates > 0) os << ", " << skipped_updates << " skipped updates";
  if (memory_resets > 0) os << ", " << memory_resets << " memory resets";
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

namespace lbfgsb {

double projected_gradient_norm(const Eigen::VectorXd& x, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                               const Eigen::VectorXd& upper) {
  double norm = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    double gi = g[i];
    if (gi < 0.0) gi = std::max(x[i] - upper[i], gi);  // room to move up is u - x
    else gi = std::min(x[i] - lower[i], gi);           // room to move down is x - l
    norm = std::max(norm, std::abs(gi));
  }
  return norm;
}

// =============================================================================================
// Compact representation: B = θI − W M Wᵀ, W = [Y, θS], M = [[−D, Lᵀ], [L, θSᵀS]]⁻¹
// =============================================================================================

CompactBfgs::CompactBfgs(int n, int memory) : n_(n), memory_(memory) {
  VG_CHECK(n >= 1 && memory >= 1, "CompactBfgs: n = " << n << ", memory = " << memory << ", expected both >= 1");
  reset();
}

void CompactBfgs::reset() {
  theta_ = 1.0;
  S_.resize(n_, 0);
  Y_.resize(n_, 0);
  W_.resize(n_, 0);
  M_.resize(0, 0);
  K_.resize(0, 0);
}

bool CompactBfgs::add(const Eigen::VectorXd& s, const Eigen::VectorXd& y) {
  VG_CHECK(s.size() == n_ && y.size() == n_,
           "CompactBfgs::add: s has " << s.size() << ", y has " << y.size() << " values, expected " << n_);
  const double sy = s.dot(y);
  const double yy = y.squaredNorm();
  if (!(sy > kEps * yy) || !std::isfinite(sy) || !std::isfinite(yy)) return false;

  const Eigen::MatrixXd S_old = S_, Y_old = Y_;
  const double theta_old = theta_;
  const int k = pairs();
  const int keep = std::min(k, memory_ - 1);  // newest `keep` old pairs survive
  Eigen::MatrixXd S(n_, keep + 1), Y(n_, keep + 1);
  S.leftCols(keep) = S_.rightCols(keep);
  Y.leftCols(keep) = Y_.rightCols(keep);
  S.col(keep) = s;
  Y.col(keep) = y;
  S_ = std::move(S);
  Y_ = std::move(Y);
  theta_ = yy / sy;
  if (rebuild()) return true;
  S_ = S_old;
  Y_ = Y_old;
  theta_ = theta_old;
  rebuild();
  return false;
}

bool CompactBfgs::rebuild() {
  const int k = pairs();
  if (k == 0) {
    W_.resize(n_, 0);
    M_.resize(0, 0);
    K_.resize(0, 0);
    return true;
  }
  // k × k products of tall matrices: lazyProduct keeps them off Eigen's (OpenMP-threaded) GEMM,
  // whose thread start-up costs far more than these few dot products.
  const Eigen::MatrixXd SY = S_.transpose().lazyProduct(Y_);  // (i, j) = sᵢᵀyⱼ
  const Eigen::MatrixXd SS = S_.transpose().lazyProduct(S_);
  const Eigen::VectorXd D = SY.diagonal();
  Eigen::MatrixXd L = SY.triangularView<Eigen::StrictlyLower>();

  // K is invertible iff its Schur complement θSᵀS + L D⁻¹ Lᵀ is positive definite (D > 0 here).
  const Eigen::MatrixXd schur = theta_ * SS + L * D.cwiseInverse().asDiagonal() * L.transpose();
  Eigen::LLT<Eigen::MatrixXd> llt(schur);
  if (llt.info() != Eigen::Success) return false;

  Eigen::MatrixXd K(2 * k, 2 * k);
  K.topLeftCorner(k, k) = (-D).asDiagonal();
  K.topRightCorner(k, k) = L.transpose();
  K.bottomLeftCorner(k, k) = L;
  K.bottomRightCorner(k, k) = theta_ * SS;
  Eigen::MatrixXd M = K.partialPivLu().inverse();
  if (!M.allFinite()) return false;

  W_.resize(n_, 2 * k);
  W_.leftCols(k) = Y_;
  W_.rightCols(k) = theta_ * S_;
  M_ = std::move(M);
  K_ = std::move(K);
  return true;
}

Eigen::VectorXd CompactBfgs::times(const Eigen::VectorXd& v) const {
  if (pairs() == 0) return theta_ * v;
  return theta_ * v - W_ * (M_ * (W_.transpose() * v));
}

Eigen::MatrixXd CompactBfgs::dense() const {
  Eigen::MatrixXd B = theta_ * Eigen::MatrixXd::Identity(n_, n_);
  if (pairs() > 0) B -= W_ * M_ * W_.transpose();
  return B;
}

// =============================================================================================
// Generalised Cauchy point (Byrd et al. 1995, section 4, algorithm CP)
// =============================================================================================

CauchyPoint cauchy_point(const Eigen::VectorXd& x, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, const CompactBfgs& B) {
  const Eigen::Index n = x.size();
  VG_CHECK(g.size() == n && lower.size() == n && upper.size() == n && B.n() == n,
           "cauchy_point: x has " << n << " values, g " << g.size() << ", lower " << lower.size() << ", upper "
                                  << upper.size() << ", B is " << B.n());
  const Eigen::MatrixXd& W = B.W();
  const Eigen::MatrixXd& M = B.M();
  const double theta = B.theta();
  const Eigen::Index k2 = W.cols();

  CauchyPoint out;
  out.xcp = x;
  out.c = Eigen::VectorXd::Zero(k2);

  // Breakpoints tᵢ: where the path x − t g meets a bound; d = −g except at tᵢ = 0.
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  std::vector<double> tb(static_cast<size_t>(n), kInf);
  std::vector<Eigen::Index> order;
  for (Eigen::Index i = 0; i < n; ++i) {
    double t = kInf;
    if (g[i] < 0.0 && std::isfinite(upper[i])) t = (x[i] - upper[i]) / g[i];
    else if (g[i] > 0.0 && std::isfinite(lower[i])) t = (x[i] - lower[i]) / g[i];
    tb[static_cast<size_t>(i)] = t;
    if (g[i] != 0.0 && t > 0.0) {
      d[i] = -g[i];
      if (std::isfinite(t)) order.push_back(i);
    }
  }
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return tb[static_cast<size_t>(a)] < tb[static_cast<size_t>(b)]; });

  Eigen::VectorXd p = W.transpose() * d;  // Wᵀd
  double f1 = -d.squaredNorm();           // f' = gᵀd
  Eigen::Index moving = (d.array() != 0.0).count();
  if (f1 < 0.0) {
    double f2 = -theta * f1 - (k2 > 0 ? p.dot(M * p) : 0.0);  // f'' = dᵀBd
    const double f2_org = f2;
    f2 = std::max(f2, kEps * f2_org);
    double dtm = -f1 / f2;
    double t_old = 0.0;
    Eigen::VectorXd v(k2);
    for (Eigen::Index b : order) {
      const double t = tb[static_cast<size_t>(b)];
      const double dt = t - t_old;
      if (dtm < dt) break;
      // Pass breakpoint b: variable b becomes fixed at its bound.
      const double gb = g[b];
      out.xcp[b] = d[b] > 0.0 ? upper[b] : lower[b];
      const double zb = out.xcp[b] - x[b];
      out.c += dt * p;
      f1 += dt * f2 + gb * gb + theta * gb * zb;
      f2 -= theta * gb * gb;
      if (k2 > 0) {
        const Eigen::VectorXd wb = W.row(b).transpose();
        v.noalias() = M * wb;
        f1 -= gb * out.c.dot(v);
        f2 -= 2.0 * gb * p.dot(v) + gb * gb * wb.dot(v);
        p += gb * wb;
      }
      d[b] = 0.0;
      --moving;
      ++out.breakpoints_passed;
      f2 = std::max(f2, kEps * f2_org);
      dtm = -f1 / f2;
      t_old = t;
    }
    dtm = moving > 0 ? std::max(dtm, 0.0) : 0.0;
    out.t = t_old + dtm;
    for (Eigen::Index i = 0; i < n; ++i)
      if (d[i] != 0.0) out.xcp[i] = x[i] + out.t * d[i];
    out.c += dtm * p;
  }
  out.xcp = clamp_to_box(out.xcp, lower, upper);
  out.free = Eigen::VectorXi::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) out.free[i] = (out.xcp[i] > lower[i] && out.xcp[i] < upper[i]) ? 1 : 0;
  return out;
}

// =============================================================================================
// Subspace minimisation (section 5.1, direct primal method; projection as in L-BFGS-B 3.0)
// =============================================================================================

Eigen::VectorXd subspace_minimization(const Eigen::VectorXd& x, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper, const CauchyPoint& gcp, const CompactBfgs& B) {
  const Eigen::Index n = x.size();
  std::vector<Eigen::Index> F;
  for (Eigen::Index i = 0; i < n; ++i)
    if (gcp.free[i]) F.push_back(i);
  const Eigen::Index nf = static_cast<Eigen::Index>(F.size());
  if (nf == 0) return gcp.xcp;

  const double theta = B.theta();
  const Eigen::MatrixXd& W = B.W();
  const Eigen::Index k2 = W.cols();

  // Reduced gradient of the model at the GCP: r = Zᵀ(g + B(xcp − x)), B(xcp − x) = θ(xcp − x) − W M c.
  Eigen::VectorXd full = g + theta * (gcp.xcp - x);
  if (k2 > 0) full -= W * (B.M() * gcp.c);
  Eigen::VectorXd r(nf);
  Eigen::MatrixXd WF(nf, k2);
  for (Eigen::Index j = 0; j < nf; ++j) {
    r[j] = full[F[static_cast<size_t>(j)]];
    if (k2 > 0) WF.row(j) = W.row(F[static_cast<size_t>(j)]);
  }

  // du = −B̂⁻¹ r with B̂ = θI − W_F M W_Fᵀ (Sherman–Morrison–Woodbury):
  // B̂⁻¹ = I/θ + W_F (K − W_FᵀW_F/θ)⁻¹ W_Fᵀ / θ², K = M⁻¹.
  Eigen::VectorXd du = -r / theta;
  if (k2 > 0) {
    const Eigen::MatrixXd A = B.K() - WF.transpose().lazyProduct(WF) / theta;
    const Eigen::VectorXd u = A.partialPivLu().solve(WF.transpose() * r);
    const Eigen::VectorXd corr = WF * u / (theta * theta);
    if (corr.allFinite()) du -= corr;
  }
  if (!du.allFinite()) return gcp.xcp;

  // Projection of the subspace step into the box; keep it if it is a descent direction from x.
  Eigen::VectorXd xbar = gcp.xcp;
  for (Eigen::Index j = 0; j < nf; ++j) {
    const Eigen::Index i = F[static_cast<size_t>(j)];
    xbar[i] = std::clamp(gcp.xcp[i] + du[j], lower[i], upper[i]);
  }
  if ((xbar - x).dot(g) < 0.0) return xbar;

  // Otherwise backtrack: the largest α <= 1 with xcp + α du inside the box (model still decreases).
  double alpha = 1.0;
  for (Eigen::Index j = 0; j < nf; ++j) {
    const Eigen::Index i = F[static_cast<size_t>(j)];
    if (du[j] < 0.0 && std::isfinite(lower[i])) alpha = std::min(alpha, (lower[i] - gcp.xcp[i]) / du[j]);
    else if (du[j] > 0.0 && std::isfinite(upper[i])) alpha = std::min(alpha, (upper[i] - gcp.xcp[i]) / du[j]);
  }
  alpha = std::max(alpha, 0.0);
  xbar = gcp.xcp;
  for (Eigen::Index j = 0; j < nf; ++j) {
    const Eigen::Index i = F[static_cast<size_t>(j)];
    xbar[i] = std::clamp(gcp.xcp[i] + alpha * du[j], lower[i], upper[i]);
  }
  return xbar;
}

// =============================================================================================
// Moré–Thuente line search (Moré & Thuente 1994; MINPACK-2 dcsrch and dcstep)
// =============================================================================================

namespace {

// One safeguarded step: updates the interval [stx, sty] that holds a step satisfying the
// conditions and computes the next trial step stp within [stpmin, stpmax].
void dcstep(double& stx, double& fx, double& dx, double& sty, double& fy, double& dy, double& stp, double fp, double dp,
            bool& brackt, double stpmin, double stpmax) {
  const double sgnd = dp * (dx / std::abs(dx));
  double stpf;
  auto cubic_gamma = [](double theta, double a, double b, double s) {
    return s * std::sqrt(std::max(0.0, (theta / s) * (theta / s) - (a / s) * (b / s)));
  };
  if (fp > fx) {
    // Case 1: higher function value, the minimum is bracketed.
    const double theta = 3.0 * (fx - fp) / (stp - stx) + dx + dp;
    const double s = std::max({std::abs(theta), std::abs(dx), std::abs(dp)});
    double gamma = cubic_gamma(theta, dx, dp, s);
    if (stp < stx) gamma = -gamma;
    const double p = (gamma - dx) + theta;
    const double q = ((gamma - dx) + gamma) + dp;
    const double r = p / q;
    const double stpc = stx + r * (stp - stx);
    const double stpq = stx + ((dx / ((fx - fp) / (stp - stx) + dx)) / 2.0) * (stp - stx);
    stpf = std::abs(stpc - stx) < std::abs(stpq - stx) ? stpc : stpc + (stpq - stpc) / 2.0;
    brackt = true;
  } else if (sgnd < 0.0) {
    // Case 2: lower value, derivatives of opposite sign: bracketed.
    const double theta = 3.0 * (fx - fp) / (stp - stx) + dx + dp;
    const double s = std::max({std::abs(theta), std::abs(dx), std::abs(dp)});
    double gamma = cubic_gamma(theta, dx, dp, s);
    if (stp > stx) gamma = -gamma;
    const double p = (gamma - dp) + theta;
    const double q = ((gamma - dp) + gamma) + dx;
    const double r = p / q;
    const double stpc = stp + r * (stx - stp);
    const double stpq = stp + (dp / (dp - dx)) * (stx - stp);
    stpf = std::abs(stpc - stp) > std::abs(stpq - stp) ? stpc : stpq;
    brackt = true;
  } else if (std::abs(dp) < std::abs(dx)) {
    // Case 3: lower value, same sign, derivative magnitude decreases.
    const double theta = 3.0 * (fx - fp) / (stp - stx) + dx + dp;
    const double s = std::max({std::abs(theta), std::abs(dx), std::abs(dp)});
    double gamma = cubic_gamma(theta, dx, dp, s);
    if (stp > stx) gamma = -gamma;
    const double p = (gamma - dp) + theta;
    const double q = (gamma + (dx - dp)) + gamma;
    const double r = p / q;
    double stpc;
    if (r < 0.0 && gamma != 0.0) stpc = stp + r * (stx - stp);
    else if (stp > stx) stpc = stpmax;
    else stpc = stpmin;
    const double stpq = stp + (dp / (dp - dx)) * (stx - stp);
    if (brackt) {
      stpf = std::abs(stpc - stp) < std::abs(stpq - stp) ? stpc : stpq;
      if (stp > stx) stpf = std::min(stp + 0.66 * (sty - stp), stpf);
      else stpf = std::max(stp + 0.66 * (sty - stp), stpf);
    } else {
      stpf = std::abs(stpc - stp) > std::abs(stpq - stp) ? stpc : stpq;
      stpf = std::clamp(stpf, stpmin, stpmax);
    }
  } else {
    // Case 4: lower value, same sign, derivative magnitude does not decrease.
    if (brackt) {
      const double theta = 3.0 * (fp - fy) / (sty - stp) + dy + dp;
      const double s = std::max({std::abs(theta), std::abs(dy), std::abs(dp)});
      double gamma = cubic_gamma(theta, dy, dp, s);
      if (stp > sty) gamma = -gamma;
      const double p = (gamma - dp) + theta;
      const double q = ((gamma - dp) + gamma) + dy;
      const double r = p / q;
      stpf = stp + r * (sty - stp);
    } else {
      stpf = stp > stx ? stpmax : stpmin;
    }
  }
  // Update the interval.
  if (fp > fx) {
    sty = stp;
    fy = fp;
    dy = dp;
  } else {
    if (sgnd < 0.0) {
      sty = stx;
      fy = fx;
      dy = dx;
    }
    stx = stp;
    fx = fp;
    dx = dp;
  }
  stp = stpf;
}

}  // namespace

LineSearchResult more_thuente(const std::function<double(double, double*)>& phi, double phi0, double dphi0,
                              double alpha0, double alpha_max, double c1, double c2, int max_evaluations, double xtol) {
  constexpr double kXtrapLower = 1.1, kXtrapUpper = 4.0;
  LineSearchResult res;
  if (!(dphi0 < 0.0)) {
    res.message = "not a descent direction (phi'(0) = " + std::to_string(dphi0) + ")";
    return res;
  }
  if (!(alpha_max > 0.0) || !(alpha0 > 0.0)) {
    res.message =
        "no room to move (alpha0 = " + std::to_string(alpha0) + ", alpha_max = " + std::to_string(alpha_max) + ")";
    return res;
  }
  double stpmax = alpha_max;
  const double stpmin = 0.0;
  double stp = std::min(alpha0, stpmax);

  bool brackt = false;
  int stage = 1;
  const double finit = phi0, ginit = dphi0, gtest = c1 * ginit;
  double width = stpmax - stpmin, width1 = 2.0 * width;
  double stx = 0.0, fx = finit, gx = ginit;
  double sty = 0.0, fy = finit, gy = ginit;
  double stmin = 0.0, stmax = stp + kXtrapUpper * stp;
  bool retreated = false;  // stp was set by a retreat from a non-finite value, on purpose at stmax

  while (true) {
    if (res.evaluations >= max_evaluations) {
      res.message = "no strong Wolfe step in " + std::to_string(max_evaluations) + " evaluations";
      return res;
    }
    double g = 0.0;
    const double f = phi(stp, &g);
    ++res.evaluations;
    res.alpha = stp;
    res.phi = f;
    res.dphi = g;
    if (!std::isfinite(f) || !std::isfinite(g)) {
      ++res.nonfinite;
      // Outside the objective's domain: never go this far again, retreat towards stx.
      stpmax = stx + 0.5 * (stp - stx);
      stmax = std::min(stmax, stpmax);
      if (!(stpmax > stx) || stpmax - stx <= kEps * std::max(1.0, stx)) {
        res.message = "non-finite cost or gradient along the search direction";
        return res;
      }
      stp = stpmax;
      retreated = true;
      continue;
    }

    res.decreased = res.decreased || f < finit;
    const double ftest = finit + stp * gtest;
    if (stage == 1 && f <= ftest && g >= 0.0) stage = 2;

    if (f <= ftest && std::abs(g) <= c2 * (-ginit)) {
      res.ok = true;
      return res;
    }
    const char* warning = nullptr;
    if (brackt && !retreated && (stp <= stmin || stp >= stmax)) warning = "rounding errors prevent progress";
    if (brackt && stmax - stmin <= xtol * stmax) warning = "interval below xtol";
    if (stp == stpmax && f <= ftest && g <= gtest) warning = "step at alpha_max";
    if (stp == stpmin && (f > ftest || g >= gtest)) warning = "step at alpha_min";
    if (warning != nullptr) {
      // Accept the last step only when it decreases f sufficiently.
      res.ok = f <= ftest;
      res.message = warning;
      return res;
    }
    retreated = false;

    // Modified function ψ(α) = φ(α) − φ(0) − c1·α·φ'(0) in stage 1 while f is above the line.
    if (stage == 1 && f <= fx && f > ftest) {
      double fm = f - stp * gtest, fxm = fx - stx * gtest, fym = fy - sty * gtest;
      double gm = g - gtest, gxm = gx - gtest, gym = gy - gtest;
      dcstep(stx, fxm, gxm, sty, fym, gym, stp, fm, gm, brackt, stmin, stmax);
      fx = fxm + stx * gtest;
      fy = fym + sty * gtest;
      gx = gxm + gtest;
      gy = gym + gtest;
    } else {
      dcstep(stx, fx, gx, sty, fy, gy, stp, f, g, brackt, stmin, stmax);
    }

    if (brackt) {
      if (std::abs(sty - stx) >= 0.66 * width1) stp = stx + 0.5 * (sty - stx);
      width1 = width;
      width = std::abs(sty - stx);
      stmin = std::min(stx, sty);
      stmax = std::max(stx, sty);
    } else {
      stmin = stp + kXtrapLower * (stp - stx);
      stmax = stp + kXtrapUpper * (stp - stx);
    }
    stp = std::clamp(stp, stpmin, stpmax);
    if ((brackt && (stp <= stmin || stp >= stmax)) || (brackt && stmax - stmin <= xtol * stmax)) stp = stx;
  }
}

}  // namespace lbfgsb

// =============================================================================================
// The driver
// =============================================================================================

void lbfgsb::check_minimize_inputs(const LbfgsbObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                   const Eigen::VectorXd* x_inout, const LbfgsbOptions& options) {
  std::string why;
  VG_CHECK(options.IsValid(&why), "lbfgsb_minimize: invalid options: " << why);
  VG_CHECK(x_inout != nullptr, "lbfgsb_minimize: x is null");
  VG_CHECK(static_cast<bool>(f), "lbfgsb_minimize: objective is empty");
  const Eigen::Index n = x_inout->size();
  VG_CHECK(n >= 1, "lbfgsb_minimize: x has 0 values");
  VG_CHECK(lower.size() == n && upper.size() == n,
           "lbfgsb_minimize: x has " << n << " values, lower " << lower.size() << ", upper " << upper.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    VG_CHECK(
        !std::isnan(lower[i]) && !std::isnan(upper[i]) && lower[i] <= upper[i] && lower[i] < kInf && upper[i] > -kInf,
        "lbfgsb_minimize: bounds of variable " << i << " are [" << lower[i] << ", " << upper[i]
                                               << "], expected lower <= upper, "
                                               << "lower < +inf, upper > -inf");
    VG_CHECK(!std::isnan((*x_inout)[i]), "lbfgsb_minimize: x[" << i << "] is NaN");
  }
}

namespace {

// "<what> <a> <rel> <b>", the summary's message for a met tolerance.
std::string relation(const char* what, double a, const char* rel, double b) {
  std::ostringstream os;
  os << what << " " << a << " " << rel << " " << b;
  return os.str();
}

// Largest α >= 0 with x + α d inside the box along the bounded coordinates (+inf when none
// bounds d).
double step_to_box(const Eigen::VectorXd& x, const Eigen::VectorXd& d, const Eigen::VectorXd& lower,
                   const Eigen::VectorXd& upper) {
  double alpha_max = kInf;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (d[i] > 0.0 && std::isfinite(upper[i])) alpha_max = std::min(alpha_max, (upper[i] - x[i]) / d[i]);
    else if (d[i] < 0.0 && std::isfinite(lower[i])) alpha_max = std::min(alpha_max, (lower[i] - x[i]) / d[i]);
  }
  return alpha_max;
}

// One lbfgsb_minimize call (inputs checked): the iterate x in the box with its cost and gradient
// [n], the best point the current line search has seen, the limited memory B and the summary.
class Minimizer {
 public:
  Minimizer(const LbfgsbObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
            Eigen::VectorXd* x_inout, const LbfgsbOptions& options)
      : f_(f),
        lower_(lower),
        upper_(upper),
        x_inout_(x_inout),
        options_(options),
        n_(x_inout->size()),
        B_(static_cast<int>(n_), options.memory) {}

  // Iterates from *x_inout (clamped into the box) until a stopping test; leaves the last
  // accepted point in *x_inout.
  LbfgsbSummary run() {
    x_ = clamp_to_box(*x_inout_, lower_, upper_);
    g_ = Eigen::VectorXd::Zero(n_);
    fx_ = evaluate(x_, &g_);
    sum_.initial_cost = sum_.final_cost = fx_;
    *x_inout_ = x_;
    if (!std::isfinite(fx_) || !all_finite(g_)) return invalid_start();
    classify_bounds();

    double pg = lbfgsb::projected_gradient_norm(x_, g_, lower_, upper_);
    if (pg <= options_.pgtol) return finish(LbfgsbStatus::kConverged, relation("|pg|inf", pg, "<=", options_.pgtol));

    xt_.resize(n_);
    gt_.resize(n_);
    best_x_ = x_;
    best_g_ = g_;
    best_f_ = fx_;
    while (true) {
      if (sum_.iterations >= options_.max_iterations)
        return finish(LbfgsbStatus::kMaxIterations, "reached max_iterations");
      if (sum_.evaluations >= options_.max_evaluations)
        return finish(LbfgsbStatus::kMaxEvaluations, "reached max_evaluations");

      const Eigen::VectorXd d = search_direction();
      const double gd = g_.dot(d);
      const lbfgsb::LineSearchResult ls = line_search(d, gd);
      if (!ls.ok) {
        const bool out_of_evaluations = sum_.evaluations >= options_.max_evaluations;
        keep_best_point();
        if (out_of_evaluations)
          return finish(LbfgsbStatus::kMaxEvaluations, "reached max_evaluations in a line search");
        barrier_ = ls.nonfinite > 0 && !ls.decreased;
        if (B_.pairs() > 0) {  // retry from steepest descent with an empty memory
          reset_memory(d, gd);
          continue;
        }
        return steepest_descent_failed(ls);
      }

      const double f_old = fx_;
      accept_step(ls);
      pg = lbfgsb::projected_gradient_norm(x_, g_, lower_, upper_);
      if (pg <= options_.pgtol) return finish(LbfgsbStatus::kConverged, relation("|pg|inf", pg, "<=", options_.pgtol));
      const double reduction = (f_old - fx_) / std::max({std::abs(f_old), std::abs(fx_), 1.0});
      if (reduction <= options_.ftol)
        return finish(LbfgsbStatus::kFunctionTolerance, relation("relative reduction", reduction, "<=", options_.ftol));
    }
  }

 private:
  // f at `at` with its gradient [n] in *grad (zeroed first); counts the evaluation.
  double evaluate(const Eigen::VectorXd& at, Eigen::VectorXd* grad) {
    grad->setZero(n_);
    const double value = f_(at, grad);
    ++sum_.evaluations;
    VG_CHECK(grad->size() == n_,
             "lbfgsb_minimize: objective wrote a gradient of " << grad->size() << " values, expected " << n_);
    return value;
  }

  // The summary for a non-finite cost or gradient at the start.
  LbfgsbSummary invalid_start() {
    sum_.status = LbfgsbStatus::kInvalidInput;
    sum_.projected_gradient_norm = kInf;
    std::ostringstream os;
    os << "non-finite " << (std::isfinite(fx_) ? "gradient" : "cost") << " at the start (cost " << fx_ << ")";
    sum_.message = os.str();
    return sum_;
  }

  // boxed_: every variable has both bounds; constrained_: some variable has one.
  void classify_bounds() {
    for (Eigen::Index i = 0; i < n_; ++i) {
      const bool lo = std::isfinite(lower_[i]), hi = std::isfinite(upper_[i]);
      boxed_ = boxed_ && lo && hi;
      constrained_ = constrained_ || lo || hi;
    }
  }

  // The summary at the current x (also written to *x_inout).
  LbfgsbSummary finish(LbfgsbStatus status, std::string message) {
    sum_.status = status;
    sum_.message = std::move(message);
    sum_.final_cost = fx_;
    sum_.projected_gradient_norm = lbfgsb::projected_gradient_norm(x_, g_, lower_, upper_);
    *x_inout_ = x_;
    return sum_;
  }

  // (1) generalised Cauchy point, (2) subspace minimisation: search direction d = x̄ − x [n].
  Eigen::VectorXd search_direction() const {
    const lbfgsb::CauchyPoint gcp = lbfgsb::cauchy_point(x_, g_, lower_, upper_, B_);
    const Eigen::VectorXd xbar =
        B_.pairs() > 0 ? lbfgsb::subspace_minimization(x_, g_, lower_, upper_, gcp, B_) : gcp.xcp;
    return xbar - x_;
  }

  // (3) line search along d (gd = gᵀd), capped at the largest step that stays in the box. Leaves
  // the last evaluated point in xt_, gt_ and the best one seen in best_x_, best_g_, best_f_.
  lbfgsb::LineSearchResult line_search(const Eigen::VectorXd& d, double gd) {
    double alpha_max = step_to_box(x_, d, lower_, upper_);
    alpha_max = std::min(alpha_max, kBigStep);
    if (B_.pairs() == 0 && constrained_) alpha_max = std::min(alpha_max, 1.0);
    const double dnorm = d.norm();
    const double alpha0 = (B_.pairs() == 0 && !boxed_) ? std::min(1.0 / dnorm, alpha_max) : std::min(1.0, alpha_max);

    lbfgsb::LineSearchResult ls;
    const int budget = std::min(options_.max_line_search_evaluations, options_.max_evaluations - sum_.evaluations);
    if (gd < 0.0 && dnorm > 0.0) {
      auto phi = [&](double alpha, double* dphi) {
        xt_ = clamp_to_box(x_ + alpha * d, lower_, upper_);
        const double value = evaluate(xt_, &gt_);
        *dphi = gt_.dot(d);
        if (std::isfinite(value) && gt_.allFinite() && value < best_f_) {
          best_f_ = value;
          best_x_ = xt_;
          best_g_ = gt_;
        }
        return value;
      };
      ls = lbfgsb::more_thuente(phi, fx_, gd, alpha0, alpha_max, options_.wolfe_c1, options_.wolfe_c2, budget);
    } else {
      ls.message = "search direction is not a descent direction";
    }
    return ls;
  }

  // After a failed line search: moves to the best feasible point seen when it is lower.
  void keep_best_point() {
    if (best_f_ < fx_) {
      x_ = best_x_;
      g_ = best_g_;
      fx_ = best_f_;
    }
  }

  // Empties the memory after the quasi-Newton direction d (gd = gᵀd) failed, remembering the
  // decrease m(x̄) = gᵀd + ½ dᵀBd its model promised.
  void reset_memory(const Eigen::VectorXd& d, double gd) {
    failed_model_decrease_ = std::max(0.0, -(gd + 0.5 * d.dot(B_.times(d))));
    B_.reset();
    ++sum_.memory_resets;
  }

  // The summary when steepest descent failed too. When the quasi-Newton model of the failed
  // attempt predicted a decrease below the cost's own rounding error, x is as good as f's
  // precision allows; a wrong gradient, in contrast, predicts decreases that the cost never shows.
  LbfgsbSummary steepest_descent_failed(const lbfgsb::LineSearchResult& ls) {
    if (failed_model_decrease_ <= 10.0 * kEps * std::max(std::abs(fx_), 1.0)) {
      std::ostringstream os;
      os << "predicted decrease " << failed_model_decrease_ << " is below the rounding error of f (" << ls.message
         << ")";
      return finish(LbfgsbStatus::kFunctionTolerance, os.str());
    }
    if (barrier_) {
      std::ostringstream os;
      os << "every trial step that could lower f had a non-finite cost (" << ls.message << ")";
      return finish(LbfgsbStatus::kAtBarrier, os.str());
    }
    return finish(LbfgsbStatus::kLineSearchFailed, ls.message);
  }

  // Moves to the last point the line search evaluated and (4) updates the limited memory.
  void accept_step(const lbfgsb::LineSearchResult& ls) {
    failed_model_decrease_ = kInf;
    const Eigen::VectorXd s = xt_ - x_;
    const Eigen::VectorXd y = gt_ - g_;
    x_ = xt_;
    g_ = gt_;
    fx_ = ls.phi;
    best_x_ = x_;
    best_g_ = g_;
    best_f_ = fx_;
    ++sum_.iterations;
    if (!B_.add(s, y)) ++sum_.skipped_updates;
  }

  bool barrier_ = false;  // the last failed line search met only non-finite costs where f could fall
  const LbfgsbObjective& f_;
  const Eigen::VectorXd& lower_;
  const Eigen::VectorXd& upper_;
  Eigen::VectorXd* x_inout_;
  const LbfgsbOptions& options_;
  const Eigen::Index n_;
  LbfgsbSummary sum_;
  Eigen::VectorXd x_, g_;  // [n] the iterate and its gradient
  double fx_ = 0.0;
  bool boxed_ = true, constrained_ = false;
  lbfgsb::CompactBfgs B_;
  Eigen::VectorXd xt_, gt_, best_x_, best_g_;  // [n] line-search trial point, best point seen
  double best_f_ = 0.0;
  double failed_model_decrease_ = kInf;  // of the last failed quasi-Newton step, see reset_memory
};

}  // namespace

LbfgsbSummary lbfgsb_minimize(const LbfgsbObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                              Eigen::VectorXd* x_inout, const LbfgsbOptions& options) {
  if (options.solver == LbfgsbSolver::kReference) return reference_lbfgsb_minimize(f, lower, upper, x_inout, options);
  lbfgsb::check_minimize_inputs(f, lower, upper, x_inout, options);
  return Minimizer(f, lower, upper, x_inout, options).run();
}

}  // namespace voxgrasp
