// Gaussian mixture model with full covariances, fitted by expectation-maximisation.
//
// The GMM grasp prior p(θ) over the 14-D grasp configuration (DESIGN.md "The networks"): two
// components, full covariance, k-means++ initialisation, several restarts keeping the best mean
// log-likelihood, EM until the mean log-likelihood gain is below `tol`. The component whose mean
// palm z (θ index 2, object frame, metres) is larger is the "overhead" one.
//
//   voxgrasp::GmmOptions opt;              // 2 components, 5 restarts, tol 1e-3
//   voxgrasp::GmmFitSummary summary;
//   voxgrasp::Gmm gmm = voxgrasp::Gmm::fit(X, opt, &summary);   // X is [N, D]
//   Eigen::VectorXd lp = gmm.log_density(X);                      // [N]
//   Eigen::VectorXd theta = gmm.sample(gmm.overhead_component(), rng);
//
// Numeric work is in double. The log-density as a tape function (for MAP inference, with its
// gradient from the tape) is in nn/gmm_tape.h.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/random.h"

namespace voxgrasp {

struct GmmOptions {
  int components = 2;          // K
  int restarts = 5;            // independent k-means++ initialisations; the best is kept
  int max_iterations = 300;    // EM iterations per restart
  int kmeans_iterations = 10;  // Lloyd iterations after k-means++ seeding (0 = seeding only)
  double tol = 1e-3;           // stop when the mean log-likelihood gain is below this (nats/sample)
  double reg_covar = 1e-6;     // added to every covariance diagonal (units of x squared)
  std::uint64_t seed = 0;      // restart r uses Rng::stream(seed, r)
  int overhead_index = 2;      // coordinate whose component mean decides "overhead" (palm z)

  bool IsValid(std::string* why) const;
  void validate() const;  // throws voxgrasp::Error naming the bad field
};

// What one fit did. `restart_log_likelihoods[r]` is the final mean log-likelihood of restart r;
// `history` is the mean log-likelihood after each EM iteration of the kept restart (the value
// before the first M-step is history[0]).
struct GmmFitSummary {
  bool converged = false;  // the kept restart reached tol before max_iterations
  int iterations = 0;      // EM iterations of the kept restart
  int best_restart = -1;
  double mean_log_likelihood = 0.0;  // of the kept restart, nats per sample
  std::vector<double> restart_log_likelihoods;
  std::vector<double> history;
  std::vector<std::vector<double>> restart_histories;  // history of every restart

  explicit operator bool() const { return converged; }
  std::string str() const;
};

class Gmm {
 public:
  Gmm() = default;
  // weights [K] (positive, summing to 1), means [K, D], covariances K matrices [D, D] (symmetric
  // positive definite). Throws on inconsistent sizes or a covariance that is not positive definite.
  Gmm(Eigen::VectorXd weights, Eigen::MatrixXd means, std::vector<Eigen::MatrixXd> covariances);

  // Fits a K-component mixture to the rows of x ([N, D], N >= K). Deterministic for a seed.
  static Gmm fit(const Eigen::MatrixXd& x, const GmmOptions& options = {}, GmmFitSummary* summary = nullptr);

  int components() const { return static_cast<int>(weights_.size()); }
  int dim() const { return static_cast<int>(means_.cols()); }
  bool empty() const { return weights_.size() == 0; }

  const Eigen::VectorXd& weights() const { return weights_; }                       // [K]
  const Eigen::MatrixXd& means() const { return means_; }                           // [K, D]
  const std::vector<Eigen::MatrixXd>& covariances() const { return covariances_; }  // K × [D, D]
  // Lower Cholesky factors L_k with Σ_k = L_k L_kᵀ (positive diagonal).
  const std::vector<Eigen::MatrixXd>& cholesky_factors() const { return cholesky_; }

  // log p(x) for each row of x ([N, D]) → [N].
  Eigen::VectorXd log_density(const Eigen::MatrixXd& x) const;
  double log_density(const Eigen::VectorXd& x) const;
  // Mean of log p(x) over the rows of x.
  double mean_log_likelihood(const Eigen::MatrixXd& x) const;
  // Posterior component probabilities p(k | x) → [N, K], rows sum to 1.
  Eigen::MatrixXd responsibilities(const Eigen::MatrixXd& x) const;
  // log N(x | μ_k, Σ_k) for each row and component → [N, K] (without the mixture weights).
  Eigen::MatrixXd component_log_densities(const Eigen::MatrixXd& x) const;

  // One draw from component k, [D].
  Eigen::VectorXd sample(int component, Rng& rng) const;
  // n draws from component k → [n, D].
  Eigen::MatrixXd sample(int component, int n, Rng& rng) const;
  // One draw from the whole mixture.
  Eigen::VectorXd sample(Rng& rng) const;

  // The component whose mean at `index` (default θ[2], palm z) is largest / smallest.
  int overhead_component(int index = 2) const;
  int side_component(int index = 2) const;

 private:
  void factorize();  // fills cholesky_ and log_det_half_ from covariances_

  Eigen::VectorXd weights_;
  Eigen::MatrixXd means_;
  std::vector<Eigen::MatrixXd> covariances_;
  std::vector<Eigen::MatrixXd> cholesky_;
  std::vector<double> log_det_half_;  // sum of log diag L_k = 0.5 log det Σ_k
};

// The GMM grasp prior as trained on grasp configurations. Grasp vector version 1: one mixture over
// both grasp types (its side and overhead components told apart by palm z); version 2: one mixture
// per type, mixtures[type] (0 side, 1 overhead), because version 2's angles are relative to the
// type's canonical palm rotation and mean a pose only with the type.
struct GraspGmm {
  int grasp_vector_version = 2;
  std::vector<Gmm> mixtures;  // [1] (version 1) or [2] (version 2)

  // The mixture p(θ | type) (version 1: the one mixture whatever the type). Throws when empty.
  const Gmm& for_type(int type) const;
  int dim() const { return mixtures.empty() ? 0 : mixtures[0].dim(); }
};

}  // namespace voxgrasp
