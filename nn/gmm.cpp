// Gaussian mixture with full covariances: k-means++ seeding, Lloyd refinement, EM with restarts.
#include "nn/gmm.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {
namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112;

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Lower Cholesky factor of a symmetric matrix; retries with growing diagonal jitter when the
// matrix is only numerically semi-definite. Returns false when even that fails.
bool cholesky_lower(const MatrixXd& cov, MatrixXd* l) {
  Eigen::LLT<MatrixXd> llt(cov);
  if (llt.info() == Eigen::Success) {
    *l = llt.matrixL();
    return true;
  }
  const double scale = std::max(cov.diagonal().cwiseAbs().maxCoeff(), 1e-300);
  for (double jitter = 1e-12; jitter <= 1e-3; jitter *= 10.0) {
    MatrixXd c = cov;
    c.diagonal().array() += jitter * scale;
    llt.compute(c);
    if (llt.info() == Eigen::Success) {
      *l = llt.matrixL();
      return true;
    }
  }
  return false;
}

// Per-component state used inside the EM loop (x stored as [D, N], one sample per column).
struct EmState {
  VectorXd weights;            // [K]
  MatrixXd means;              // [D, K]
  std::vector<MatrixXd> cov;   // K × [D, D]
  std::vector<MatrixXd> chol;  // K × [D, D]
  std::vector<double> log_det_half;
};

// log N(x_n | μ_k, Σ_k) + log w_k for all n, k → [K, N].
void weighted_log_prob(const MatrixXd& xt, const EmState& s, MatrixXd* out, MatrixXd* work) {
  const int k_count = static_cast<int>(s.weights.size());
  const int d = static_cast<int>(xt.rows());
  const Eigen::Index n = xt.cols();
  out->resize(k_count, n);
  for (int k = 0; k < k_count; ++k) {
    *work = xt.colwise() - s.means.col(k);
    s.chol[k].triangularView<Eigen::Lower>().solveInPlace(*work);
    const double c = std::log(s.weights[k]) - s.log_det_half[k] - 0.5 * d * kLog2Pi;
    out->row(k) = (-0.5 * work->colwise().squaredNorm()).array() + c;
  }
}

// Normalises log-probabilities [K, N] into responsibilities in place; returns the mean of the
// per-sample log-sum-exp (the mean log-likelihood).
double normalise_responsibilities(MatrixXd* logp) {
  const Eigen::Index n = logp->cols();
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    auto col = logp->col(i);
    const double m = col.maxCoeff();
    const double lse = m + std::log((col.array() - m).exp().sum());
    col = (col.array() - lse).exp();
    total += lse;
  }
  return total / static_cast<double>(n);
}

// M-step from responsibilities r [K, N]. Returns false if a covariance cannot be factorised.
bool m_step(const MatrixXd& xt, const MatrixXd& r, double reg, EmState* s, MatrixXd* work) {
  const int k_count = static_cast<int>(r.rows());
  const int d = static_cast<int>(xt.rows());
  const double n = static_cast<double>(xt.cols());
  const double eps = 10.0 * std::numeric_limits<double>::epsilon();
  s->weights.resize(k_count);
  s->means.resize(d, k_count);
  s->cov.resize(k_count);
  s->chol.resize(k_count);
  s->log_det_half.resize(k_count);
  for (int k = 0; k < k_count; ++k) {
    const double nk = r.row(k).sum() + eps;
    s->weights[k] = nk / n;
    s->means.col(k) = xt * r.row(k).transpose() / nk;
    // Σ_k = Σ_n r_nk (x_n − μ_k)(x_n − μ_k)ᵀ / N_k as a rank update (SYRK): half the work of a
    // GEMM, and not handed to Eigen's OpenMP-parallel GEMM, whose thread hand-offs cost more than
    // this [D, N]·[N, D] product (D = 14) on a shared machine.
    *work = (xt.colwise() - s->means.col(k)) * r.row(k).transpose().cwiseSqrt().asDiagonal();
    MatrixXd& cov = s->cov[k];
    cov.setZero(d, d);
    cov.selfadjointView<Eigen::Lower>().rankUpdate(*work, 1.0 / nk);
    cov.triangularView<Eigen::StrictlyUpper>() = cov.transpose();
    cov.diagonal().array() += reg;
    if (!cholesky_lower(s->cov[k], &s->chol[k])) return false;
    s->log_det_half[k] = s->chol[k].diagonal().array().log().sum();
  }
  s->weights /= s->weights.sum();
  return true;
}

// k-means++ seeding followed by `iterations` Lloyd steps; returns hard assignments [N].
std::vector<int> kmeans_assign(const MatrixXd& xt, int k_count, int iterations, Rng& rng) {
  const Eigen::Index n = xt.cols();
  const int d = static_cast<int>(xt.rows());
  MatrixXd centers(d, k_count);
  centers.col(0) = xt.col(rng.integer(0, n - 1));
  VectorXd dist2 = (xt.colwise() - centers.col(0)).colwise().squaredNorm().transpose();
  for (int k = 1; k < k_count; ++k) {
    const double total = dist2.sum();
    Eigen::Index pick = 0;
    if (total > 0.0) {
      double u = rng.uniform(0.0, total);
      for (pick = 0; pick < n - 1; ++pick) {
        u -= dist2[pick];
        if (u < 0.0) break;
      }
    } else {
      pick = rng.integer(0, n - 1);
    }
    centers.col(k) = xt.col(pick);
    dist2 = dist2.cwiseMin((xt.colwise() - centers.col(k)).colwise().squaredNorm().transpose());
  }
  std::vector<int> assign(n, 0);
  MatrixXd d2(k_count, n);
  for (int it = 0;; ++it) {
    // Squared distances via |x|² - 2 c·x + |c|² (argmin only needs -2 c·x + |c|²).
    d2.noalias() = -2.0 * centers.transpose().lazyProduct(xt);  // [K, N], K·D·N multiply-adds
    d2.colwise() += centers.colwise().squaredNorm().transpose();
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index best;
      d2.col(i).minCoeff(&best);
      if (assign[i] != static_cast<int>(best)) {
        changed = true;
        assign[i] = static_cast<int>(best);
      }
    }
    if (it >= iterations || (it > 0 && !changed)) break;
    MatrixXd sums = MatrixXd::Zero(d, k_count);
    VectorXd counts = VectorXd::Zero(k_count);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums.col(assign[i]) += xt.col(i);
      counts[assign[i]] += 1.0;
    }
    for (int k = 0; k < k_count; ++k) {
      if (counts[k] > 0.0) centers.col(k) = sums.col(k) / counts[k];
    }
  }
  return assign;
}

struct RestartResult {
  EmState state;
  double ll = -std::numeric_limits<double>::infinity();
  int iterations = 0;
  bool converged = false;
  std::vector<double> history;
};

RestartResult run_restart(const MatrixXd& xt, const GmmOptions& opt, int restart) {
  Rng rng = Rng::stream(opt.seed, static_cast<std::uint64_t>(restart));
  const Eigen::Index n = xt.cols();
  const int k_count = opt.components;
  std::vector<int> assign = kmeans_assign(xt, k_count, opt.kmeans_iterations, rng);
  MatrixXd resp = MatrixXd::Zero(k_count, n);
  for (Eigen::Index i = 0; i < n; ++i) resp(assign[i], i) = 1.0;

  RestartResult res;
  MatrixXd work;
  if (!m_step(xt, resp, opt.reg_covar, &res.state, &work)) {
    VG_FAIL("gmm fit: restart " << restart << ": initial covariance is not positive definite "
                                << "(reg_covar " << opt.reg_covar << ")");
  }
  weighted_log_prob(xt, res.state, &resp, &work);
  double ll = normalise_responsibilities(&resp);
  res.history.push_back(ll);
  for (int it = 1; it <= opt.max_iterations; ++it) {
    if (!m_step(xt, resp, opt.reg_covar, &res.state, &work)) {
      VG_FAIL("gmm fit: restart " << restart << ", iteration " << it
                                  << ": covariance is not positive definite (reg_covar " << opt.reg_covar << ")");
    }
    weighted_log_prob(xt, res.state, &resp, &work);
    const double next = normalise_responsibilities(&resp);
    res.history.push_back(next);
    res.iterations = it;
    const double gain = next - ll;
    ll = next;
    if (std::abs(gain) < opt.tol) {
      res.converged = true;
      break;
    }
  }
  res.ll = ll;
  return res;
}

}  // namespace

bool GmmOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (components < 1) os << "components is " << components << ", expected >= 1";
  else if (restarts < 1) os << "restarts is " << restarts << ", expected >= 1";
  else if (max_iterations < 1) os << "max_iterations is " << max_iterations << ", expected >= 1";
  else if (kmeans_iterations < 0) os << "kmeans_iterations is " << kmeans_iterations << ", expected >= 0";
  else if (!(tol > 0.0)) os << "tol is " << tol << ", expected > 0";
  else if (!(reg_covar >= 0.0)) os << "reg_covar is " << reg_covar << ", expected >= 0";
  else if (overhead_index < 0) os << "overhead_index is " << overhead_index << ", expected >= 0";
  if (os.tellp() > 0) {
    if (why) *why = os.str();
    return false;
  }
  return true;
}

void GmmOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "gmm options: " << why);
}

std::string GmmFitSummary::str() const {
  std::ostringstream os;
  os << "gmm fit: " << (converged ? "converged" : "not converged") << " after " << iterations
     << " EM iterations, mean log-likelihood " << mean_log_likelihood << " (restart " << best_restart << " of "
     << restart_log_likelihoods.size() << ")";
  return os.str();
}

Gmm::Gmm(VectorXd weights, MatrixXd means, std::vector<MatrixXd> covariances)
    : weights_(std::move(weights)), means_(std::move(means)), covariances_(std::move(covariances)) {
  const Eigen::Index k = weights_.size();
  VG_CHECK(k >= 1, "gmm: no components");
  VG_CHECK(means_.rows() == k, "gmm: means has " << means_.rows() << " rows, expected " << k << " (one per weight)");
  VG_CHECK(static_cast<Eigen::Index>(covariances_.size()) == k,
           "gmm: " << covariances_.size() << " covariances, expected " << k);
  const Eigen::Index d = means_.cols();
  for (Eigen::Index i = 0; i < k; ++i) {
    VG_CHECK(covariances_[i].rows() == d && covariances_[i].cols() == d,
             "gmm: covariance " << i << " is [" << covariances_[i].rows() << "," << covariances_[i].cols()
                                << "], expected [" << d << "," << d << "]");
    VG_CHECK(weights_[i] > 0.0, "gmm: weight " << i << " is " << weights_[i] << ", expected > 0");
  }
  VG_CHECK(std::abs(weights_.sum() - 1.0) < 1e-6, "gmm: weights sum to " << weights_.sum() << ", expected 1");
  factorize();
}

void Gmm::factorize() {
  const int k = components();
  cholesky_.resize(k);
  log_det_half_.resize(k);
  for (int i = 0; i < k; ++i) {
    Eigen::LLT<MatrixXd> llt(covariances_[i]);
    VG_CHECK(llt.info() == Eigen::Success, "gmm: covariance " << i << " is not symmetric positive definite");
    cholesky_[i] = llt.matrixL();
    log_det_half_[i] = cholesky_[i].diagonal().array().log().sum();
  }
}

Gmm Gmm::fit(const MatrixXd& x, const GmmOptions& options, GmmFitSummary* summary) {
  options.validate();
  VG_CHECK(x.rows() >= options.components,
           "gmm fit: " << x.rows() << " samples, expected at least " << options.components << " (one per component)");
  VG_CHECK(x.cols() >= 1, "gmm fit: samples have 0 dimensions");
  VG_CHECK(x.allFinite(), "gmm fit: samples contain NaN or infinity");
  const MatrixXd xt = x.transpose();  // [D, N]
  // Restarts are independent (each has its own Rng stream), so they run in parallel; the result
  // does not depend on the thread count. Errors are carried out of the parallel region.
  std::vector<RestartResult> results(options.restarts);
  std::vector<std::string> errors(options.restarts);
#pragma omp parallel for schedule(dynamic) if (options.restarts > 1)
  for (int r = 0; r < options.restarts; ++r) {
    try {
      results[r] = run_restart(xt, options, r);
    } catch (const std::exception& e) {
      errors[r] = e.what();
    }
  }
  for (const std::string& e : errors) VG_CHECK(e.empty(), e);
  int best = 0;
  for (int r = 1; r < options.restarts; ++r) {
    if (results[r].ll > results[best].ll) best = r;
  }
  if (summary) {
    summary->converged = results[best].converged;
    summary->iterations = results[best].iterations;
    summary->best_restart = best;
    summary->mean_log_likelihood = results[best].ll;
    summary->history = results[best].history;
    summary->restart_log_likelihoods.clear();
    summary->restart_histories.clear();
    for (const auto& r : results) {
      summary->restart_log_likelihoods.push_back(r.ll);
      summary->restart_histories.push_back(r.history);
    }
  }
  EmState& s = results[best].state;
  Gmm g;
  g.weights_ = s.weights;
  g.means_ = s.means.transpose();
  g.covariances_ = s.cov;
  g.cholesky_ = s.chol;
  g.log_det_half_ = s.log_det_half;
  return g;
}

MatrixXd Gmm::component_log_densities(const MatrixXd& x) const {
  VG_CHECK(!empty(), "gmm: log-density of an empty mixture");
  VG_CHECK(x.cols() == dim(), "gmm: samples have " << x.cols() << " dims, expected " << dim());
  const MatrixXd xt = x.transpose();
  MatrixXd out(x.rows(), components());
  MatrixXd work;
  for (int k = 0; k < components(); ++k) {
    work = xt.colwise() - means_.row(k).transpose();
    cholesky_[k].triangularView<Eigen::Lower>().solveInPlace(work);
    out.col(k) = ((-0.5 * work.colwise().squaredNorm()).array() - log_det_half_[k] - 0.5 * dim() * kLog2Pi).transpose();
  }
  return out;
}

VectorXd Gmm::log_density(const MatrixXd& x) const {
  MatrixXd lp = component_log_densities(x);
  lp.rowwise() += weights_.array().log().matrix().transpose();
  VectorXd out(x.rows());
  for (Eigen::Index i = 0; i < lp.rows(); ++i) {
    const double m = lp.row(i).maxCoeff();
    out[i] = m + std::log((lp.row(i).array() - m).exp().sum());
  }
  return out;
}

double Gmm::log_density(const VectorXd& x) const { return log_density(MatrixXd(x.transpose()))[0]; }

double Gmm::mean_log_likelihood(const MatrixXd& x) const { return log_density(x).mean(); }

MatrixXd Gmm::responsibilities(const MatrixXd& x) const {
  MatrixXd lp = component_log_densities(x);
  lp.rowwise() += weights_.array().log().matrix().transpose();
  for (Eigen::Index i = 0; i < lp.rows(); ++i) {
    const double m = lp.row(i).maxCoeff();
    lp.row(i) = (lp.row(i).array() - m).exp();
    lp.row(i) /= lp.row(i).sum();
  }
  return lp;
}

VectorXd Gmm::sample(int component, Rng& rng) const {
  VG_CHECK(component >= 0 && component < components(),
           "gmm: component " << component << " out of range [0, " << components() << ")");
  VectorXd z(dim());
  for (int i = 0; i < dim(); ++i) z[i] = rng.normal();
  return means_.row(component).transpose() + cholesky_[component] * z;
}

MatrixXd Gmm::sample(int component, int n, Rng& rng) const {
  VG_CHECK(n >= 0, "gmm: sample count is " << n << ", expected >= 0");
  MatrixXd out(n, dim());
  for (int i = 0; i < n; ++i) out.row(i) = sample(component, rng).transpose();
  return out;
}

VectorXd Gmm::sample(Rng& rng) const {
  VG_CHECK(!empty(), "gmm: sample from an empty mixture");
  double u = rng.uniform();
  int k = 0;
  for (; k < components() - 1; ++k) {
    u -= weights_[k];
    if (u < 0.0) break;
  }
  return sample(k, rng);
}

int Gmm::overhead_component(int index) const {
  VG_CHECK(!empty(), "gmm: overhead component of an empty mixture");
  VG_CHECK(index >= 0 && index < dim(), "gmm: overhead index " << index << " out of range [0, " << dim() << ")");
  Eigen::Index best;
  means_.col(index).maxCoeff(&best);
  return static_cast<int>(best);
}

int Gmm::side_component(int index) const {
  VG_CHECK(!empty(), "gmm: side component of an empty mixture");
  VG_CHECK(index >= 0 && index < dim(), "gmm: side index " << index << " out of range [0, " << dim() << ")");
  Eigen::Index best;
  means_.col(index).minCoeff(&best);
  return static_cast<int>(best);
}

const Gmm& GraspGmm::for_type(int type) const {
  VG_CHECK(type == 0 || type == 1, "gmm: grasp type " << type << ", expected 0 (side) or 1 (overhead)");
  VG_CHECK(mixtures.size() == (grasp_vector_version >= 2 ? 2u : 1u),
           "gmm: " << mixtures.size() << " mixtures for grasp vector version " << grasp_vector_version
                   << " (expected 1 for version 1, 2 from version 2 on)");
  return mixtures.size() == 1 ? mixtures[0] : mixtures[static_cast<size_t>(type)];
}

}  // namespace voxgrasp
