// The reference L-BFGS-B: Zhu, Byrd, Lu and Nocedal's Fortran code, version 3.0 (Debian's
// liblbfgsb-dev; the code scipy wrapped and the paper's planner used), driven through its
// reverse-communication entry `setulb` behind the same interface as the own solver (plan/lbfgsb.h).
//
// What the wrapper adds to the Fortran code, so both solvers keep one contract:
// - Every evaluation lies inside [lower, upper] (trial points are clamped; the Fortran steps stay
//   inside the box up to rounding).
// - Limits: max_iterations counts accepted steps (the code's NEW_X), max_evaluations every call of
//   f; at a limit the best finite point evaluated so far is returned.
// - Barriers: a non-finite cost at a trial point (the planner's +inf inside collisions) is handed to
//   the Fortran line search as f_k + max(1, |f_k|) with the gradient g_k of the current iterate k,
//   an overshoot that its Moré–Thuente step backtracks from (it can never satisfy the sufficient
//   decrease test). Should the Fortran code accept such a point anyway (a line search that ends
//   with a warning returns its last trial), the wrapper stops with kAtBarrier at the best
//   point evaluated; an abnormal end of a line search whose finite trials never fell below f_k
//   while some were non-finite is kAtBarrier too (else kLineSearchFailed);
//   this guard did not fire in 12,800 solves (docs/planning_benchmark.md, "The two L-BFGS-B
//   solvers").
// - The Fortran line search's constants are its own (sufficient decrease 1e-3, curvature 0.9,
//   xtol 0.1, at most 20 evaluations per search): LbfgsbOptions::wolfe_c1, wolfe_c2 and
//   max_line_search_evaluations do not apply. ftol is the code's factr·epsmch.
//
// Thread-safe: the Fortran code keeps no static state (checked: liblbfgsb has no data or bss
// symbols) and every call owns its workspace.
#pragma once

#include "plan/lbfgsb.h"

namespace voxgrasp {

// As lbfgsb_minimize (plan/lbfgsb.h), solved by the reference Fortran code. Throws voxgrasp::Error
// for the same structural errors.
LbfgsbSummary reference_lbfgsb_minimize(const LbfgsbObjective& f, const Eigen::VectorXd& lower,
                                        const Eigen::VectorXd& upper, Eigen::VectorXd* x,
                                        const LbfgsbOptions& options = {});

}  // namespace voxgrasp
