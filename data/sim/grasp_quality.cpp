// Friction cones, contact wrenches and the sampled Ferrari–Canny ε.
#include "data/sim/grasp_quality.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

#include "core/error.h"
#include "core/random.h"

namespace voxgrasp {
namespace {

// Two unit vectors completing n to an orthonormal frame.
void tangent_basis(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2) {
  Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *t1 = n.cross(a).normalized();
  *t2 = n.cross(*t1);
}

// Deterministic unit directions in R^6: the 12 ± axes then Gaussian samples normalised.
const Eigen::Matrix<double, 6, Eigen::Dynamic>& direction_set(int count) {
  static std::mutex mutex;
  static std::map<int, Eigen::Matrix<double, 6, Eigen::Dynamic>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(count);
  if (it != cache.end()) return it->second;
  Eigen::Matrix<double, 6, Eigen::Dynamic> u(6, std::max(count, 12));
  for (int k = 0; k < 6; ++k) {
    u.col(2 * k) = Eigen::Matrix<double, 6, 1>::Unit(k);
    u.col(2 * k + 1) = -Eigen::Matrix<double, 6, 1>::Unit(k);
  }
  Rng rng(0xFC0FFEE);
  for (int c = 12; c < u.cols(); ++c) {
    Eigen::Matrix<double, 6, 1> v;
    for (int k = 0; k < 6; ++k) v[k] = rng.normal();
    u.col(c) = v.normalized();
  }
  return cache.emplace(count, std::move(u)).first->second;
}

}  // namespace

Eigen::Matrix3Xd friction_cone_edges(const std::vector<GraspContact>& contacts, double mu, int edges) {
  VG_CHECK(edges >= 3, "friction cone: " << edges << " edges, need at least 3");
  VG_CHECK(mu >= 0.0, "friction cone: friction coefficient " << mu << " < 0");
  Eigen::Matrix3Xd f(3, contacts.size() * edges);
  for (size_t c = 0; c < contacts.size(); ++c) {
    const Eigen::Vector3d n = contacts[c].normal.normalized();
    Eigen::Vector3d t1, t2;
    tangent_basis(n, &t1, &t2);
    for (int k = 0; k < edges; ++k) {
      double phi = 2.0 * M_PI * k / edges;
      f.col(c * edges + k) = -n + mu * (std::cos(phi) * t1 + std::sin(phi) * t2);
    }
  }
  return f;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> contact_wrenches(const std::vector<GraspContact>& contacts,
                                                          const Eigen::Vector3d& center, double mu, int edges,
                                                          double torque_scale) {
  VG_CHECK(torque_scale > 0.0, "contact wrenches: torque scale " << torque_scale << " must be > 0");
  Eigen::Matrix3Xd f = friction_cone_edges(contacts, mu, edges);
  Eigen::Matrix<double, 6, Eigen::Dynamic> w(6, f.cols());
  for (size_t c = 0; c < contacts.size(); ++c) {
    const Eigen::Vector3d r = contacts[c].position - center;
    for (int k = 0; k < edges; ++k) {
      const int i = static_cast<int>(c) * edges + k;
      w.col(i).head<3>() = f.col(i);
      w.col(i).tail<3>() = r.cross(Eigen::Vector3d(f.col(i))) / torque_scale;
    }
  }
  return w;
}

double ferrari_canny_epsilon(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& center, double mu,
                             int edges, double torque_scale, int directions) {
  if (contacts.empty()) return 0.0;
  Eigen::Matrix<double, 6, Eigen::Dynamic> w = contact_wrenches(contacts, center, mu, edges, torque_scale);
  const auto& u = direction_set(directions);
  // support(u) = max_i u·w_i; ε = min_u support(u).
  // Lazy (coefficient-wise) product: Eigen's GEMM would start its own OpenMP threads here.
  Eigen::MatrixXd dots = u.transpose().lazyProduct(w);  // [D, N]
  std::vector<std::pair<double, int>> support(dots.rows());
  for (int d = 0; d < dots.rows(); ++d) support[d] = {dots.row(d).maxCoeff(), d};
  // Refine the few best directions by projected subgradient descent on the sphere: the support
  // function's subgradient at u is the supporting wrench w_i*, so u ← normalise(u − η w_i*).
  const int refine = std::min<int>(8, static_cast<int>(support.size()));
  std::partial_sort(support.begin(), support.begin() + refine, support.end());
  double eps = support.front().first;
  for (int r = 0; r < refine; ++r) {
    Eigen::Matrix<double, 6, 1> v = u.col(support[r].second);
    double step = 0.2;
    for (int it = 0; it < 60; ++it, step *= 0.93) {
      Eigen::VectorXd h = w.transpose() * v;
      int best;
      double val = h.maxCoeff(&best);
      eps = std::min(eps, val);
      Eigen::Matrix<double, 6, 1> g = w.col(best);
      Eigen::Matrix<double, 6, 1> g_tan = g - g.dot(v) * v;  // tangent part
      if (g_tan.norm() < 1e-12) break;
      v = (v - step * g_tan.normalized()).normalized();
    }
  }
  return std::max(0.0, eps);
}

Eigen::VectorXd bounded_least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& c, double upper,
                                      double* residual, int max_iterations) {
  const int m = static_cast<int>(A.rows()), n = static_cast<int>(A.cols());
  VG_CHECK(c.size() == m, "bounded_least_squares: A has " << m << " rows, c " << c.size());
  VG_CHECK(upper > 0.0, "bounded_least_squares: upper bound " << upper << " must be > 0");
  if (max_iterations <= 0) max_iterations = 10 * (n + m) + 20;
  // state: 0 at lower bound, 1 free, 2 at upper bound.
  std::vector<int> state(n, 0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const double tol = 1e-12 * std::max(1.0, A.cwiseAbs().maxCoeff()) * std::max(1.0, c.norm());
  int iterations = 0;
  int last_added = -1;
  while (iterations++ < max_iterations) {
    Eigen::VectorXd r = c - A * x;
    Eigen::VectorXd w = A.transpose() * r;  // descent direction of 0.5||Ax - c||^2
    // Most violated bound (KKT: w_i <= 0 at the lower, >= 0 at the upper bound).
    int t = -1;
    double best = tol;
    for (int i = 0; i < n; ++i) {
      if (i == last_added) continue;
      double v = state[i] == 0 ? w[i] : state[i] == 2 ? -w[i] : 0.0;
      if (v > best) {
        best = v;
        t = i;
      }
    }
    if (t < 0) break;
    state[t] = 1;
    last_added = t;
    // Inner loop: least squares over the free set, stepping back to stay within the bounds.
    for (int inner = 0; inner <= n; ++inner) {
      std::vector<int> free;
      for (int i = 0; i < n; ++i)
        if (state[i] == 1) free.push_back(i);
      if (free.empty()) break;
      Eigen::VectorXd target = c;
      for (int i = 0; i < n; ++i)
        if (state[i] == 2) target -= A.col(i) * upper;
      Eigen::MatrixXd Af(m, free.size());
      for (size_t k = 0; k < free.size(); ++k) Af.col(k) = A.col(free[k]);
      Eigen::VectorXd z = Af.completeOrthogonalDecomposition().solve(target);
      bool inside = true;
      for (size_t k = 0; k < free.size(); ++k)
        if (!(z[k] > 0.0 && z[k] < upper)) inside = false;
      if (inside) {
        for (size_t k = 0; k < free.size(); ++k) x[free[k]] = z[k];
        break;
      }
      // Largest step from x towards z that keeps the free variables within the bounds.
      double step = 1.0;
      for (size_t k = 0; k < free.size(); ++k) {
        double xi = x[free[k]], d = z[k] - xi;
        if (z[k] <= 0.0 && d < 0.0) step = std::min(step, (0.0 - xi) / d);
        if (z[k] >= upper && d > 0.0) step = std::min(step, (upper - xi) / d);
      }
      step = std::clamp(step, 0.0, 1.0);
      for (size_t k = 0; k < free.size(); ++k) {
        int i = free[k];
        x[i] += step * (z[k] - x[i]);
        if (x[i] <= 1e-12 * upper) {
          x[i] = 0.0;
          state[i] = 0;
        } else if (x[i] >= upper * (1.0 - 1e-12)) {
          x[i] = upper;
          state[i] = 2;
        }
      }
    }
  }
  if (residual) *residual = (A * x - c).norm();
  return x;
}

}  // namespace voxgrasp
