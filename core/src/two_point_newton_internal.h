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

#include "geodesic/stop.h"
#include "geodesic/two_point.h"
#include "two_point_ipopt_internal.h"

namespace geodesic::internal {

using NewtonSettings = EnergySolverSettings;

enum class NewtonStatus {
  kConverged,
  kIterationLimit,
  kStopped,  ///< the stop signal fired (stop_reason says which)
  kBlocked,  ///< a step would leave the joint box: continue with Ipopt
  kFailed,   ///< no descent possible (non-finite values, line search failure)
};
const char* NewtonStatusName(NewtonStatus status);

struct NewtonRun {
  NewtonStatus status = NewtonStatus::kFailed;
  std::string message;
  int iterations = 0;
  StopReason stop_reason = StopReason::kNone;
  std::vector<Eigen::VectorXd> nodes;  ///< segments+1 nodes of the last iterate
  double seconds = 0.0;
};

/// Requires problem.metric->max_order() >= 2 (exact Hessian). Never throws; thread-safe.
NewtonRun SolveEnergyWithNewton(const EnergyProblem& problem, const NewtonSettings& settings);

}  // namespace geodesic::internal
