#pragma once
// Two-point geodesics: the shortest path between q0 and q1 under a metric, as the minimizer of
// the discretized curve energy (midpoint rule, second order), solved by Ipopt with exact
// gradient and block-tridiagonal Hessian, then polished by Newton shooting to full precision.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geodesic/baseline.h"
#include "geodesic/metric.h"
#include "geodesic/robot.h"
#include "geodesic/status.h"
#include "geodesic/stop.h"
#include "geodesic/trajectory.h"

namespace geodesic {

/// A configuration pinned at an interior node.
struct ViaPoint {
  int node = 0;  ///< 1 .. nodes-1
  VectorXd q;
};

/// Which back end minimizes the discrete energy.
enum class TwoPointMethod {
  /// Newton's method on the block-tridiagonal Hessian while no joint bound blocks it (fast, no
  /// lock), continued by Ipopt from its last iterate when a step reaches a bound or Newton fails.
  /// Metrics without exact second derivatives (max_order() < 2) always use Ipopt.
  kAuto,
  kIpopt,   ///< Ipopt only (interior point; handles active bounds)
  kNewton,  ///< Newton only; a blocked or failed Newton run is reported as it is
};
const char* TwoPointMethodName(TwoPointMethod method);

struct TwoPointOptions {
  int nodes = 64;  ///< N: number of segments; nodes q_0..q_N. 2 <= N <= kMaxNodes
  static constexpr int kMaxNodes = 100'000;
  /// Hard bounds on every node. Empty vectors mean unbounded; periodic joints may be wrapped.
  std::optional<JointLimits> limits;
  std::vector<ViaPoint> vias;
  /// Optional initial guess: nodes+1 configurations (first and last must equal q0, q1).
  std::vector<VectorXd> initial_guess;
  /// Stationarity tolerance: Ipopt's tol (scaled NLP error), for Newton the gradient max-norm
  /// (the same quantity when no bound is active).
  double tolerance = 1e-10;
  int max_iterations = 200;         ///< iteration cap (Newton and Ipopt iterations together)
  bool polish = true;               ///< Newton shooting refinement when no bound is active
  double polish_tolerance = 1e-10;  ///< endpoint residual target for the polish
  bool try_wraparound = true;       ///< consider q1 + 2πk for periodic joints
  TwoPointMethod method = TwoPointMethod::kAuto;
  const StopSignal* stop = nullptr;

  Status Validate(int n) const;  ///< names "options.nodes", "options.vias[2].node", ...
};

enum class TwoPointOutcome {
  kConverged,
  kIterationLimit,
  kInfeasible,
  kCancelled,
  kDeadline,
  kNumericalFailure,
};
const char* TwoPointOutcomeName(TwoPointOutcome outcome);

/// One Newton or Ipopt iteration, for progress reporting (Newton: inf_pr = 0, inf_du = the
/// gradient max-norm).
struct SolverProgress {
  int iteration = 0;
  double objective = 0.0;
  double inf_pr = 0.0;
  double inf_du = 0.0;
};
using ProgressCallback = std::function<void(const SolverProgress&)>;

/// Wall-clock seconds. newton_s is the Newton back end (metric evaluations included); ipopt_s
/// covers OptimizeTNLP (it includes metric_s, the time spent in the energy/gradient/Hessian
/// callbacks, and excludes ipopt_wait_s, the time waiting for the process-wide Ipopt lock). All but
/// total_s are those of the chosen wrap-around candidate; total_s is the whole call (every
/// candidate, the error estimate and the baseline).
struct TwoPointTimings {
  double setup_s = 0.0, newton_s = 0.0, ipopt_s = 0.0, polish_s = 0.0, total_s = 0.0;
  double ipopt_wait_s = 0.0, metric_s = 0.0;
};

struct TwoPointResult {
  TwoPointOutcome outcome = TwoPointOutcome::kNumericalFailure;
  std::string message;
  /// The back end(s) that produced the discrete solution: "newton", "ipopt", or "newton+ipopt"
  /// (Newton until a step reached a bound, then Ipopt from there).
  std::string solver;
  int ipopt_status = 0;  ///< Ipopt::ApplicationReturnStatus value (0 when Ipopt did not run)
  /// Status of the last back end: Ipopt's (e.g. "Solve_Succeeded") or Newton's
  /// (e.g. "Newton_Converged").
  std::string ipopt_status_name;
  int iterations = 0;           ///< Newton plus Ipopt iterations
  std::vector<VectorXd> nodes;  ///< q_0 .. q_N of the discrete solution (after polish: resampled)
  VectorXd q1_target;           ///< the target actually reached (q1 + 2πk after wrap-around)
  std::vector<int> wrap;        ///< k per joint (0 when not wrapped)
  double length = std::numeric_limits<double>::quiet_NaN();  ///< ∫ √(q'ᵀ g q') ds
  double energy = std::numeric_limits<double>::quiet_NaN();  ///< ½ ∫ q'ᵀ g q' ds, s in [0,1]
  /// max-norm of q(1; v0) − q1_target by shooting, from the polish; NaN when it did not run.
  double endpoint_residual = std::numeric_limits<double>::quiet_NaN();
  VectorXd v0;                    ///< dq/ds at s = 0 (s in [0, 1])
  bool polished = false;          ///< the polish ran
  bool polish_succeeded = false;  ///< ... and reached polish_tolerance
  bool constrained = false;       ///< a joint bound is active at the solution
  int polish_iterations = 0;
  /// When not polished: estimate of the discretization error of the nodes (N vs N/2).
  double discretization_error = std::numeric_limits<double>::quiet_NaN();
  BaselineResult baseline;  ///< joint interpolation q0 -> q1_target under the same metric
  TwoPointTimings timings;
};

/// Validates the input and returns an error Status for bad input (sizes, NaN, q0/q1 outside the
/// limits, N out of range, singular metric at an endpoint). Otherwise solves and reports the
/// outcome in the result; an unconverged answer is flagged, never passed off as a geodesic.
/// Thread-safe: concurrent calls are allowed. The Ipopt solves themselves (MUMPS keeps global
/// state) are serialized by one process-wide lock; validation, polish, baseline and sampling run in
/// parallel. Each thread keeps up to two IpoptApplications for reuse.
StatusOr<TwoPointResult> SolveTwoPoint(const Metric& metric, const VectorRef& q0,
                                       const VectorRef& q1, const TwoPointOptions& options,
                                       const ProgressCallback& progress = {});

/// Time scaling of a two-point solution: total duration, or constant metric speed √(q̇ᵀgq̇).
struct TimeScaling {
  double duration = 0.0;      ///< seconds, > 0; or
  double metric_speed = 0.0;  ///< > 0; duration = length / metric_speed
  Status Validate() const;
};

/// Samples the solved geodesic in time: q(t) = q(s = t/T), q̇ = q'(s)/T. Uses the exact
/// geodesic (shooting from v0) when polished, otherwise interpolates the nodes.
StatusOr<std::vector<Sample>> SampleTwoPoint(const Metric& metric, const TwoPointResult& result,
                                             const VectorRef& q0, const TimeScaling& scaling,
                                             const Sampling& sampling);

}  // namespace geodesic
