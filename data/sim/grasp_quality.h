// Contacts, linearised Coulomb friction cones, contact wrenches and the Ferrari–Canny ε quality.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace voxgrasp {

// A hand–object contact, in the object (mesh) frame.
struct GraspContact {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // point on the object surface, metres
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // outward unit surface normal
  int link = -1;                                       // hand link touching there
  double distance = 0.0;                               // hand–surface gap at contact, metres
};

// Force directions of the linearised friction cone at each contact: [3, C·edges], column
// c·edges + k = -n + μ (cos φ_k t1 + sin φ_k t2), φ_k = 2πk/edges (a force pushing into the
// object with unit normal component).
Eigen::Matrix3Xd friction_cone_edges(const std::vector<GraspContact>& contacts, double mu, int edges);

// Wrenches [6, C·edges] of those unit-normal cone edges about `center` (object frame): force on
// top, torque (p - center) × f divided by `torque_scale` (metres) below, so both are in newtons.
Eigen::Matrix<double, 6, Eigen::Dynamic> contact_wrenches(const std::vector<GraspContact>& contacts,
                                                          const Eigen::Vector3d& center, double mu, int edges,
                                                          double torque_scale);

// Ferrari–Canny ε (L1 version: total normal force ≤ 1): the radius of the largest ball about the
// origin inside the convex hull of contact_wrenches(). Computed as the minimum over `directions`
// unit directions u (a fixed, deterministic spherical sample plus the ± axes) of the hull's
// support max_i u·w_i, the 8 best then refined by projected subgradient descent on the sphere;
// the result is an upper bound of the exact value. The refinement matters in 6-D: on the test
// pinch it lowers the sampled 0.28 to 0.07, and on a grasp the lift test rejects, 0.13 to 0. The
// lift test, not ε, decides the label. 0 when the origin is not inside (no force closure) or there are no contacts.
double ferrari_canny_epsilon(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& center, double mu,
                             int edges, double torque_scale, int directions = 1000);

// Bounded least squares  min ||A x - c||  subject to  0 <= x <= upper  (A [m, n], any rank),
// by the active-set method of Stark & Parker (BVLS): exact in finitely many steps, the free set
// never larger than rank(A) + 1. Returns x; *residual (if given) = ||A x - c||.
Eigen::VectorXd bounded_least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& c, double upper,
                                      double* residual = nullptr, int max_iterations = 0);

}  // namespace voxgrasp
