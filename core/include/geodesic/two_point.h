#pragma once
// Two-point geodesics: the shortest path between q0 and q1 under a metric, as the minimizer of
// the discretized curve energy (midpoint rule, second order), found by Newton's method on its
// block-tridiagonal Hessian (Ipopt where a joint bound is active), then polished by Newton
// shooting to full precision, and sampled in time.
//
// The problem (what to connect, on which grid, within which bounds, sampled how) is apart from
// the solver settings (how hard to try). Fields in error Statuses are named as the service's
// SolveTwoPointRequest names them: "q1[0]", "nodes", "limits.lower[2]", "vias[1].node",
// "initial_guess[3].q[0]", "options.tolerance", "time_scaling.duration", "sampling.count".

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "geodesic/baseline.h"
#include "geodesic/executor.h"
#include "geodesic/geodesic_path.h"
#include "geodesic/joint_limits.h"
#include "geodesic/metric.h"
#include "geodesic/status.h"
#include "geodesic/stop.h"
#include "geodesic/time_law.h"
#include "geodesic/trajectory.h"
#include "geodesic/two_point_search.h"

namespace geodesic {

/// A configuration pinned at an interior node.
struct ViaPoint {
  int node = 0;  ///< 1 .. nodes-1
  VectorXd q;
};

/// What to connect.
struct TwoPointProblem {
  VectorXd q0, q1;  ///< dim n, finite, inside the limits
  int nodes = 64;   ///< N: number of segments; nodes q_0..q_N. 2 <= N <= kMaxNodes
  static constexpr int kMaxNodes = 100'000;
  /// Hard bounds on every node; unset: unbounded and periodic. Periodic joints may be wrapped.
  std::optional<JointLimits> limits;
  std::vector<ViaPoint> vias;
  /// Optional initial guess: nodes+1 configurations (first and last equal to q0, q1).
  std::vector<VectorXd> initial_guess;
  TimeScaling time_scaling = TimeScaling::Duration(1.0);
  /// Where to sample the answer in time; unset: no samples (lengths only).
  std::optional<Sampling> sampling = Sampling::Count(101);
  /// Compute the joint-interpolation baseline (TwoPointResult::baseline); off for callers that
  /// want lengths only (batches).
  bool baseline = true;
  /// Also compute the pseudo-inverse baseline q0 -> q1_target (TwoPointResult::pinv_baseline,
  /// 101 samples). Needs CheckPinvBaseline(metric) (baseline.h).
  bool pinv_baseline = false;
};

/// Which back end minimizes the discrete energy.
enum class TwoPointMethod {
  /// Newton's method on the block-tridiagonal Hessian while no joint bound blocks it (fast, no
  /// lock), continued by Ipopt from its last iterate when a step reaches a bound or Newton fails.
  /// Metrics without exact second derivatives (max_order() < 2) use Ipopt with a quasi-Newton
  /// Hessian.
  kAuto,
  kIpopt,   ///< Ipopt only (interior point; handles active bounds)
  kNewton,  ///< Newton only; a blocked or failed Newton run is reported as it is
};
const char* TwoPointMethodName(TwoPointMethod method);

/// How hard to try (the service's TwoPointSolverOptions, fields "options.*").
struct TwoPointSettings {
  /// Stationarity tolerance: Ipopt's tol (scaled NLP error), for Newton the gradient max-norm
  /// (the same quantity when no bound is active).
  double tolerance = 1e-10;
  int max_iterations = 200;         ///< iteration cap (Newton and Ipopt iterations together)
  bool polish = true;               ///< Newton shooting refinement when no bound is active
  double polish_tolerance = 1e-10;  ///< endpoint residual target for the polish
  bool try_wraparound = true;       ///< consider q1 + 2πk for periodic joints
  TwoPointMethod method = TwoPointMethod::kAuto;
  /// How widely to look for the shortest geodesic (two_point_search.h).
  TwoPointSearch search = TwoPointSearch::kMultiStart;
  /// Seed of the search's random starts (kExhaustive); reported in the result.
  std::uint64_t search_seed = 1;

  Status Validate() const;  ///< names "options.tolerance", ...
};

/// One Newton or Ipopt iteration, for progress reporting (Newton: inf_pr = 0, inf_du = the
/// gradient max-norm).
struct SolverProgress {
  int iteration = 0;
  double objective = 0.0;
  double inf_pr = 0.0;
  double inf_du = 0.0;
};
using ProgressCallback = std::function<void(const SolverProgress&)>;

/// The caller's hold on a running solve. All may be empty.
struct SolveControl {
  const StopSignal* stop = nullptr;  ///< checked once per iteration and integrator step
  /// Called after every Newton or Ipopt iteration of a local search; a multi-start search
  /// reports once per round (iteration = iterations so far, objective = the best energy so far).
  /// Always called on the thread that called Solve().
  ProgressCallback progress;
  /// Runs the independent starts of a search; null: all on the calling thread. The answer is the
  /// same, bit for bit, with any executor.
  const Executor* executor = nullptr;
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

/// Wall-clock seconds. newton_s is the Newton back end (metric evaluations included); ipopt_s
/// covers OptimizeTNLP (it includes metric_s, the time spent in the energy/gradient/Hessian
/// callbacks, and excludes ipopt_wait_s, the time waiting for the process-wide Ipopt lock). All
/// of these are those of the chosen wrap-around candidate; solve_s is the whole solve (every
/// candidate, the error estimate and the baseline), sampling_s the time sampling after it.
struct TwoPointTimings {
  double setup_s = 0.0, newton_s = 0.0, ipopt_s = 0.0, polish_s = 0.0, solve_s = 0.0;
  double sampling_s = 0.0;
  double ipopt_wait_s = 0.0, metric_s = 0.0;
};

struct TwoPointResult {
  TwoPointOutcome outcome = TwoPointOutcome::kNumericalFailure;
  /// Why, when not converged; otherwise notes worth reading (a round-off floor, a skipped
  /// polish).
  std::string message;
  /// The back end(s) that produced the discrete solution: "newton", "ipopt", "newton+ipopt"
  /// (Newton until a step reached a bound, then Ipopt from there), or "none" (every node fixed).
  std::string solver;
  /// Status of the last back end in its own terms: Ipopt's (e.g. "Solve_Succeeded") or
  /// Newton's (e.g. "Newton_Converged").
  std::string solver_status;
  int iterations = 0;           ///< Newton plus Ipopt iterations
  std::vector<VectorXd> nodes;  ///< q_0 .. q_N of the discrete solution (after polish: resampled)
  VectorXd q1_target;           ///< the target actually reached (q1 + 2πk after wrap-around)
  std::vector<std::int64_t> wrap;                            ///< k per joint (0 when not wrapped)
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
  /// With problem.pinv_baseline: the Lagrange-multiplier comparison (paper Fig. 9b) from q0
  /// towards q1_target, end_distance measured from q1_target.
  std::optional<PinvBaselineResult> pinv_baseline;
  /// The answer sampled in time (none without a sampling), with end-effector positions when the
  /// metric has a robot, and what the time law did (its duration: the span the samples cover).
  std::vector<Sample> samples;
  TimeLawReport time_law;
  TwoPointTimings timings;
  /// What the search tried and every distinct geodesic it found (the answer first).
  TwoPointSearchReport search;
};

/// A validated two-point problem with its settings, ready to solve. Immutable; Solve() is const
/// and thread-safe. Holds a reference to the metric, which must outlive it.
class TwoPointSolver {
 public:
  /// Validates everything that can be checked before solving: sizes, NaN, N, limits, vias,
  /// initial guess, time scaling and sampling (against a known duration), settings, q0/q1
  /// inside the limits, and positive definiteness of the metric at both ends.
  static StatusOr<TwoPointSolver> Create(const Metric& metric, TwoPointProblem problem,
                                         TwoPointSettings settings = {});

  /// Solves, reports the outcome in the result (an unconverged answer is flagged, never passed
  /// off as a geodesic) and samples it. Errors only when no image of q1 has a definite metric,
  /// or when a converged answer cannot be sampled as asked (e.g. a metric speed that asks for
  /// more samples than the cap). The Ipopt solves themselves (MUMPS keeps global state) are
  /// serialized by one process-wide lock; everything else runs in parallel.
  StatusOr<TwoPointResult> Solve(const SolveControl& control = {}) const;

  const TwoPointProblem& problem() const { return problem_; }
  const TwoPointSettings& settings() const { return settings_; }
  const Metric& metric() const { return *metric_; }

 private:
  TwoPointSolver(const Metric& metric, TwoPointProblem problem, TwoPointSettings settings);
  const Metric* metric_;
  TwoPointProblem problem_;
  TwoPointSettings settings_;
};

/// Create() and Solve() in one call.
StatusOr<TwoPointResult> SolveTwoPoint(const Metric& metric, const TwoPointProblem& problem,
                                       const TwoPointSettings& settings = {},
                                       const SolveControl& control = {});

/// The geometric path of a two-point answer: the geodesic from q0 with v0 when polished
/// (MakeGeodesicPath), otherwise the C² spline through its nodes (MakeNodePath).
StatusOr<GeometricPathPtr> TwoPointPath(const Metric& metric, const TwoPointResult& result,
                                        const VectorRef& q0, const StopSignal* stop = nullptr);

/// Samples a solved answer in time along TwoPointPath() under the time law (SampleTimeLaw).
/// Attaches end-effector positions when the metric has a robot.
StatusOr<TimedPath> SampleTwoPoint(const Metric& metric, const TwoPointResult& result,
                                   const VectorRef& q0, const TimeScaling& scaling,
                                   const Sampling& sampling, const StopSignal* stop = nullptr);

}  // namespace geodesic
