#pragma once
// The Ipopt back end of the two-point solver: the discrete energy as an Ipopt::TNLP, and the
// process-wide serialization of Ipopt solves. No Ipopt type appears here, so that callers and
// tests need neither Ipopt's headers nor its link flags.
//
// Concurrency: Debian's Ipopt 3.11 uses sequential MUMPS, whose Fortran code keeps global state;
// two factorizations running at once in one process crash. Every Ipopt solve (OptimizeTNLP, and
// the destruction of an IpoptApplication, which releases its MUMPS instance) therefore runs under
// one process-wide mutex. Ipopt itself is reentrant in 3.11 (its tag counter is thread-local), so
// everything outside that section (validation, baseline, polish, sampling) runs in parallel.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/stop.h"
#include "geodesic/two_point.h"

namespace geodesic::internal {

/// The NLP: minimize the midpoint-rule energy over the interior nodes 1..segments-1.
struct EnergyProblem {
  const Metric* metric = nullptr;
  int segments = 0;
  Eigen::VectorXd q0, q1;
  /// Per-joint bounds (dim n), ±infinity when unbounded. Applied to every interior node.
  Eigen::VectorXd lower, upper;
  std::vector<ViaPoint> vias;  ///< pinned nodes (fixed variables)
  /// Starting point: segments+1 nodes, first q0 and last q1.
  std::vector<Eigen::VectorXd> start;
};

/// What both back ends (Ipopt here, Newton in two_point_newton_internal.h) are told.
struct EnergySolverSettings {
  double tol = 1e-10;  ///< stationarity: the gradient max-norm when no bound is active
  int max_iterations = 200;
  const StopSignal* stop = nullptr;
  const ProgressCallback* progress = nullptr;
  /// Added to the iteration numbers reported (progress), when this run continues another one.
  int first_iteration = 0;
  /// This run starts where another one stopped: its first point was reported already.
  bool continued = false;
};

struct IpoptSettings : EnergySolverSettings {
  /// Runs Ipopt's second-order derivative checker at the start point and captures its report.
  bool derivative_test = false;
};

struct IpoptRun {
  int status = 0;           ///< Ipopt::ApplicationReturnStatus
  std::string status_name;  ///< e.g. "Solve_Succeeded"
  int iterations = 0;
  StopReason stop_reason = StopReason::kNone;
  std::vector<Eigen::VectorXd> nodes;  ///< segments+1 nodes of the final iterate
  double energy = 0.0;
  bool bound_active = false;  ///< some node component sits on a joint bound
  long metric_evaluations = 0;
  double wait_s = 0.0;       ///< time spent waiting for the process-wide Ipopt lock
  double ipopt_s = 0.0;      ///< time inside OptimizeTNLP (includes callbacks)
  double callbacks_s = 0.0;  ///< of which in our f/∇f/∇²f callbacks (metric evaluations)
  /// With derivative_test: number of errors reported by the checker (-1 if its summary line was
  /// not found) and the captured report.
  int derivative_errors = -1;
  std::string journal;
};

/// Solves the problem with Ipopt (serialized process-wide, see above). Never throws.
IpoptRun SolveEnergyWithIpopt(const EnergyProblem& problem, const IpoptSettings& settings);

/// Name of an Ipopt::ApplicationReturnStatus value.
const char* IpoptStatusName(int status);

}  // namespace geodesic::internal
