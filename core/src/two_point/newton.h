#pragma once
// The Newton back end of the two-point solver: the discrete energy minimized by Newton's method on
// its block-tridiagonal Hessian, for problems where no joint bound is active.
//
// Why: Ipopt 3.11 + MUMPS spend ~1 ms of fixed cost per solve and ~0.4 ms per iteration on
// problems of 2..100 variables (option tables, timers, a general sparse factorization), and tens
// of milliseconds per iteration at N = 30000. Without active bounds the energy is a smooth
// unconstrained function whose Hessian is block-tridiagonal: one Newton step is a block Thomas
// (block LDLᵀ) solve, O(N n³) with no fill-in, and needs no lock (no global state).
//
// Globalization: the Hessian is shifted by λI until every pivot block is positive definite (a
// Levenberg-type modification, λ = 0 whenever the Hessian is positive definite, as it is near a
// minimizer), then an Armijo backtracking line search on the energy. Convergence is declared when
// the max-norm of the gradient is <= tol (what Ipopt's scaled NLP error is for this problem: no
// constraints and no bound multipliers), or when the Newton correction is below the resolution
// of the nodes (round-off floor).
//
// Bounds: every trial point is checked against the joint box. A step that would leave it ends
// the run with kBlocked and the last (feasible) iterate, from which the caller continues with
// Ipopt, which handles active bounds.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "two_point/backend.h"

namespace geodesic::internal {

/// Minimizes the discrete energy by Newton's method. Requires problem.metric->max_order() >= 2
/// (exact Hessian). Never throws; thread-safe. A step that would leave the joint box, or a run
/// that finds no descent, ends with hand_over set (status "Newton_Blocked_By_Bound" /
/// "Newton_Failed", outcome kNumericalFailure) and the last feasible iterate in nodes.
BackendRun SolveEnergyWithNewton(const EnergyProblem& problem, const BackendSettings& settings);

}  // namespace geodesic::internal
