#pragma once
// Time-optimal path parameterization: the fastest time law s(t) along a fixed geometric path
// q(s), s ∈ [0, 1], within per-joint velocity, acceleration and (optionally) jerk limits.
//
// Method: reachability analysis on a grid in s (TOPP-RA: H. Pham and Q.-C. Pham, "A New Approach
// to Time-Optimal Path Parameterization Based on Reachability Analysis", IEEE T-RO 34(3), 2018):
// a backward pass computes the controllable sets of ṡ², a forward greedy pass picks the largest
// admissible path acceleration at each stage. With box limits each stage is a linear program in
// two variables (u = s̈, x = ṡ²), solved here in closed form, without an LP solver. Constraints
// use the paper's first-order *interpolation* discretization; see TimeOptimalOptions for the
// accuracy this gives. Jerk limits: see TimeOptimalScaling.
//
// Why reachability rather than numerical integration of the phase plane (Kunz & Stilman, RSS
// 2012, the method in MoveIt): it has no switch points to find and no integration to stop at
// events (the fragile part near singular and tangent points of the maximum-velocity curve), its
// cost is exactly linear in the grid, every step is a closed-form LP whose answer is admissible by
// construction (an infeasible boundary speed shows as an empty controllable set), and it applies
// unchanged to any per-joint box limits. Its price, a first-order duration error in Δs, is
// below 1e-3 relative at the default grid (4e-4 to 7e-4 on the test paths at N = 1000).

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/status.h"
#include "geodesic/stop.h"
#include "geodesic/trajectory.h"

namespace geodesic {

/// A geometric path q(s), s ∈ [0, 1], in joint space (radians for revolute joints), with exact
/// derivatives q'(s) = dq/ds and q''(s) = d²q/ds² (for a geodesic: q'' = −Γ(q)(q', q')).
///
/// Contract: dim() >= 1 is fixed for the object's lifetime; Evaluate() is const and thread-safe
/// (one path may be scaled and sampled from several threads) and is called only with
/// s ∈ [0, 1]; the outputs that are not null are already sized dim().
class GeometricPath {
 public:
  virtual ~GeometricPath() = default;
  virtual int dim() const = 0;
  /// q, dq = q', ddq = q'' at s ∈ [0, 1]. Any output may be null (not wanted).
  virtual void Evaluate(double s, VectorXd* q, VectorXd* dq, VectorXd* ddq) const = 0;
  /// q'''(s), used only for jerk limits. Returns false when the path does not provide it; then
  /// central differences of q'' are used (step 1e-5 in s: relative error ~1e-10·|q⁽⁵⁾|/|q'''|
  /// plus rounding ~1e-11·|q''|/|q'''|).
  virtual bool EvaluateThirdDerivative(double /*s*/, VectorXd* /*dddq*/) const { return false; }
};

using GeometricPathPtr = std::shared_ptr<const GeometricPath>;

/// Per-joint limits, each a vector of dim() entries (SI units: rad/s, rad/s², rad/s³).
struct KinematicLimits {
  VectorXd max_velocity;      ///< v_i > 0, finite; required
  VectorXd max_acceleration;  ///< a_i > 0, finite; required
  VectorXd max_jerk;          ///< empty: no jerk limit; else j_i > 0, finite

  bool has_jerk() const { return max_jerk.size() > 0; }
  /// Checks sizes (n entries each) and values. Fields are named relative to the request's
  /// time_scaling message: "max_velocity: expected 7 entries, got 6",
  /// "max_acceleration[2]: must be finite and > 0, got nan", "max_jerk[0]: ...".
  Status Validate(int n) const;
};

/// Discretization and boundary conditions.
///
/// Accuracy of the interpolation discretization (stated here, shown in
/// tests/core/test_time_optimal.cc):
///  - every limit holds to rounding (relative ~1e-12) at every grid point, for both one-sided
///    path accelerations;
///  - between grid points the time law has constant s̈, so ṡ² is linear in s, and a limited
///    quantity f of the grid-point optimum can exceed its limit by at most Δs²/8·max|d²f/ds²|
///    (Δs = 1/grid_intervals): O(Δs²), e.g. ~1e-5 relative at N = 1000 on a 7-joint path with
///    three harmonics. With limits_between_grid_points (the default) every interval is checked
///    at its ends and max(3, check_points_per_piece) interior points and bounded from above
///    (timing/interval_check.h); where the bound exceeds a limit, the limits at the interval's
///    grid points are tightened and the problem solved again (at most 8 passes), and a
///    rest-to-rest law still over after that gets a uniform time stretch. The answer then keeps
///    every limit between grid points too (to 1e-10 relative, up to the bound's third-order
///    error), for O(Δs²) in duration (against grid_duration, the grid-point optimum's);
///  - the duration converges at first order, T(Δs) − T* = O(Δs): a piecewise-constant s̈ cannot
///    follow an active limit whose s̈ varies along s. On straight joint-space lines the limits do
///    not vary and the error is O(Δs²), from the at most 2 grid intervals containing a switch.
/// The greedy forward pass (TOPP-RA's Algorithm 1) is optimal for the discretized problem when
/// the largest speed reachable at s_{k+1} grows with the speed at s_k, i.e. 2Δs·|q''_i/q'_i| <= 1
/// for the binding joint. Close to a joint's turning point (q'_i -> 0) on a coarse grid this can
/// fail locally; the profile stays within the limits and is slower than the discrete optimum by
/// a local O(Δs) amount (0.9% on a circle with 16 intervals; tests/core/
/// test_time_optimal_brute_force.cc).
struct TimeOptimalOptions {
  int grid_intervals = 1000;  ///< N: intervals of the uniform s-grid, in [2, kMaxGridIntervals]
  static constexpr int kMaxGridIntervals = 1'000'000;
  double start_path_speed = 0.0;  ///< ṡ at s = 0, 1/s, finite and >= 0 (0: from rest)
  double end_path_speed = 0.0;    ///< ṡ at s = 1, 1/s, finite and >= 0 (0: to rest)
  /// Interior points per piece of the time law at which the result's peaks (and, with jerk
  /// limits, the verification) are evaluated, besides every piece boundary; in [0, 64].
  int check_points_per_piece = 3;
  /// Keep the velocity and acceleration limits between grid points as well (see above); false:
  /// the optimum of the problem checked at the grid points only (its excess between them is
  /// reported in `peaks`). Without jerk limits only; jerk-limited laws have their own check.
  bool limits_between_grid_points = true;
  /// Cancellation and deadline, checked every 4096 grid points, stages and pieces and at every
  /// jerk refinement pass (~2 ms apart at most for n = 7); a stop is the outcome kCancelled or
  /// kDeadline, without a trajectory. Not owned; may be null.
  const StopSignal* stop = nullptr;

  /// Names "grid_intervals" (kInvalidArgument below 2, kResourceExhausted above the cap),
  /// "start_path_speed", "end_path_speed", "check_points_per_piece".
  Status Validate() const;
};

enum class TimeOptimalOutcome {
  kOptimal,      ///< time-optimal under velocity and acceleration limits (on the grid)
  kJerkLimited,  ///< within the jerk limits too; slower than the kOptimal answer by jerk_slowdown
  kInfeasibleStartSpeed,  ///< start_path_speed is above what the limits allow at s = 0 (or
                          ///< too fast to slow down in time for the path ahead)
  kInfeasibleEndSpeed,    ///< end_path_speed is above what the limits allow at s = 1, or
                          ///< cannot be reached from start_path_speed
  kNotControllable,       ///< no path speed at s = 0 leads to the end at end_path_speed (the limits
                          ///< force the speed below it too close to the end)
  kJerkLimitNotMet,       ///< jerk limits with non-zero boundary speeds: no trajectory within all
                          ///< limits was found (see message); rest-to-rest laws get a final
                          ///< uniform time stretch instead
  kCancelled,             ///< options.stop asked to stop
  kDeadline,              ///< options.stop's deadline passed
};
const char* TimeOptimalOutcomeName(TimeOptimalOutcome outcome);

enum class ConstraintKind { kNone, kVelocity, kAcceleration, kJerk };
const char* ConstraintKindName(ConstraintKind kind);

/// The limit that binds on one grid interval [s_k, s_{k+1}]: the joint and kind whose ratio
/// |value|/limit is largest there, if that ratio is >= 1 − kActiveTolerance; else kNone.
struct ActiveConstraint {
  static constexpr double kActiveTolerance = 1e-6;
  ConstraintKind kind = ConstraintKind::kNone;
  int joint = -1;      ///< 0-based; -1 for kNone
  double ratio = 0.0;  ///< largest |value|/limit on the interval (any kind)
};

/// Largest |q̇_i|/v_i, |q̈_i|/a_i and |q⃛_i|/j_i over the dense resampling (every piece boundary,
/// both one-sided values, and check_points_per_piece interior points of every piece).
struct PeakRatios {
  double velocity = std::numeric_limits<double>::quiet_NaN();
  double acceleration = std::numeric_limits<double>::quiet_NaN();
  /// NaN without jerk limits (the velocity/acceleration optimum has jumps in s̈, hence in q̈).
  double jerk = std::numeric_limits<double>::quiet_NaN();
  int velocity_joint = -1, acceleration_joint = -1, jerk_joint = -1;
  long points = 0;  ///< number of points evaluated
};

/// The path parameter and the joint state at one time.
struct TimeOptimalSample {
  double t = 0.0;     ///< time, seconds
  double s = 0.0;     ///< ∈ [0, 1], nondecreasing in t
  double sd = 0.0;    ///< ṡ, 1/s
  double sdd = 0.0;   ///< s̈, 1/s² (right-sided at piece boundaries; left-sided at t = T)
  double sddd = 0.0;  ///< s⃛, 1/s³ (0 within the pieces of a velocity/acceleration optimum)
  VectorXd q;         ///< q(s)
  VectorXd qd;        ///< q̇ = q' ṡ
  VectorXd qdd;       ///< q̈ = q'' ṡ² + q' s̈
  VectorXd qddd;  ///< q⃛ = q''' ṡ³ + 3 q'' ṡ s̈ + q' s⃛; only for jerk-limited results, else empty
};

/// s(t) as consecutive pieces, each a cubic with constant s⃛ (0 for the velocity/acceleration
/// optimum: constant s̈ per grid interval). Times in seconds, t ∈ [0, duration()].
struct PathTimeLaw {
  struct Piece {
    double t0 = 0.0;                         ///< start time
    double s0 = 0.0, sd0 = 0.0, sdd0 = 0.0;  ///< s, ṡ, s̈ at t0
    double sddd = 0.0;                       ///< s⃛ on the piece
  };
  std::vector<Piece> pieces;  ///< by increasing t0; pieces[0].t0 = 0
  double end_time = 0.0;      ///< = duration

  struct State {
    double s = 0.0, sd = 0.0, sdd = 0.0, sddd = 0.0;
  };
  double duration() const { return end_time; }
  /// State at t, clamped to [0, end_time]; s is clamped to [0, 1]. At a piece boundary the
  /// later piece is used, at end_time the last one. Empty law: s = 1 and zero rates.
  State Evaluate(double t) const;
};

/// The result of TimeOptimalScaling. Without a trajectory (an infeasible outcome) duration is NaN,
/// the time law is empty and sampling returns kFailedPrecondition.
struct TimeOptimalTrajectory {
  TimeOptimalOutcome outcome = TimeOptimalOutcome::kOptimal;
  std::string message;  ///< what happened, with numbers (always set)

  bool has_trajectory() const {
    return outcome == TimeOptimalOutcome::kOptimal || outcome == TimeOptimalOutcome::kJerkLimited;
  }

  /// Duration of the delivered trajectory, s. 0 for a zero-length path (q' = 0 at every grid
  /// point). NaN without a trajectory.
  double duration = std::numeric_limits<double>::quiet_NaN();
  /// Duration of the velocity/acceleration optimum on the same grid (= duration unless jerk
  /// limited). With jerk limits: of the optimum checked at the grid points only (= grid_duration,
  /// a lower bound, so that jerk_slowdown does not understate the cost of the jerk limits). NaN
  /// when that problem is infeasible.
  double optimal_duration = std::numeric_limits<double>::quiet_NaN();
  /// duration / optimal_duration: 1 without jerk limits (and for a zero-length path), >= 1 with.
  double jerk_slowdown = std::numeric_limits<double>::quiet_NaN();
  /// Duration of the optimum of the problem checked at the grid points only (before the
  /// tightening between grid points; see TimeOptimalOptions): duration / grid_duration >= 1 is
  /// the price of the guarantee between grid points (1 when nothing exceeded). NaN when that
  /// problem is infeasible.
  double grid_duration = std::numeric_limits<double>::quiet_NaN();
  /// Velocity/acceleration optimum: the tightening passes used (0 when no interval exceeded).
  int dense_passes = 0;

  /// The s-grid s_k = k/N (N + 1 entries) and, on it, the velocity/acceleration optimum: ṡ at s_k
  /// (N + 1 entries, 1/s) and its constant s̈ on [s_k, s_{k+1}] (N entries, 1/s²). For jerk-limited
  /// results these describe the unfiltered optimum; the delivered trajectory is time_law.
  std::vector<double> grid;
  std::vector<double> path_speed;
  std::vector<double> path_acceleration;
  /// The phase plane's limit curves on the grid (N + 1 entries each, 1/s, finite), of the
  /// velocity/acceleration problem that was solved (with its tightening): velocity_limit is
  /// min_i v_i/|q'_i(s_k)| (the largest ṡ the velocity limits allow), controllable_limit the top
  /// of the controllable set K_k (the largest ṡ at s_k from which the end is still reached
  /// within the limits, TOPP-RA's backward pass). Empty without a trajectory.
  std::vector<double> velocity_limit;
  std::vector<double> controllable_limit;
  /// Per grid interval (N entries), measured on the delivered trajectory at the checked points
  /// in the interval (for the velocity/acceleration optimum: both one-sided values at its ends,
  /// where the binding limit holds with equality; with jerk limits the refinement's margins
  /// usually leave the curved parts below 1 − kActiveTolerance).
  std::vector<ActiveConstraint> active;
  PeakRatios peaks;  ///< of the delivered trajectory

  /// Jerk limits only: the moving-average window τ (s) of the path acceleration (0 otherwise),
  /// the refinement passes used and the factor β <= 1 on the acceleration limits of the filtered
  /// optimum (1 otherwise). time_stretch: the final uniform stretch λ >= 1 of a rest-to-rest law
  /// (with jerk limits, or without when an interval is still over a limit after the tightening
  /// passes); 1 otherwise.
  double filter_window = 0.0;
  int jerk_iterations = 0;
  double acceleration_scale = 1.0;
  double time_stretch = 1.0;

  PathTimeLaw time_law;   ///< the delivered s(t)
  GeometricPathPtr path;  ///< the path it runs along (shared, for sampling)

  /// The state at time t ∈ [0, duration] (seconds). Errors: kFailedPrecondition ("t") without a
  /// trajectory; kInvalidArgument ("t") for a non-finite t; kOutOfRange ("t") outside
  /// [0, duration] by more than 1e-12·max(1, duration) (closer values are clamped).
  StatusOr<TimeOptimalSample> SampleAt(double t) const;
  /// The states at the given times (any order); errors as SampleAt, naming "times[i]".
  StatusOr<std::vector<TimeOptimalSample>> SampleAt(const std::vector<double>& times) const;
  /// The states at the times of a sampling plan over [0, duration] (Sampling::Validate's errors,
  /// under "sampling"). A zero duration gives the single end state.
  StatusOr<std::vector<TimeOptimalSample>> Sample(const Sampling& sampling) const;
};

/// Computes the fastest time law along `path` within `limits` (time-optimal on the s-grid for
/// velocity and acceleration limits; see TimeOptimalOptions for the discretization error).
///
/// Jerk limits (limits.max_jerk not empty) make the problem third order and non-convex; this
/// answer is sound but not optimal, and reports its cost as jerk_slowdown = duration /
/// optimal_duration. The velocity/acceleration optimum's path acceleration s̈(t) is averaged over
/// a moving window of τ seconds (a FIR filter; L. Biagiotti and C. Melchiorri, "FIR filters for
/// online trajectory planning with time- and frequency-domain specifications", Control
/// Engineering Practice 20(12), 2012): s(t) becomes C² with s⃛ = (s̈(t + τ/2) − s̈(t − τ/2))/τ,
/// piecewise constant. On a straight joint-space line this is exactly the time-optimal
/// 7-segment jerk-limited profile when the acceleration phase lasts at least τ; on a curved path
/// the averaging can push velocity, acceleration or the path-curvature part of the jerk
/// (q'''ṡ³ + 3q''ṡs̈) over a limit. A refinement (at most 40 passes) alternates between setting τ
/// so that the filter part q'·s⃛ of the jerk meets its limit (damped, in both directions) and
/// slowing the underlying optimum down locally (its limits scaled at the grid points whose
/// window contributed to an excess); it keeps the fastest law that passes the dense check at
/// every piece boundary (both one-sided s̈ and s⃛) and check_points_per_piece interior points.
/// When τ comes out longer than half the motion (jerk limits small against the acceleration
/// limits), the jerk, not the acceleration, sets the pace: the whole is repeated with the
/// acceleration limits of the underlying optimum lowered by β = (T/2τ)^(2/3) (the optimum of
/// T/√β + βτ), at most three times, keeping the fastest (acceleration_scale); and if the
/// first attempt fails (a moving end whose coasting the long window makes impossible), with
/// β = 1/4, 1/16, ... down to 1/256.
/// Rest-to-rest laws that still exceed a limit get a final uniform time stretch λ (exact: q̇, q̈,
/// q⃛ scale by 1/λ, 1/λ², 1/λ³; reported as time_stretch). Guarantee: at every checked point all
/// limits hold to 1e-9 relative; between checked points the excess is O(h²) in their spacing h.
/// With non-zero boundary speeds the law begins and ends by coasting (s̈ = 0) for τ/2 at the
/// boundary speed, and no stretch is possible (it would change the boundary speeds):
/// kJerkLimitNotMet when the coasting itself breaks a limit or the refinement does not end within
/// the limits. Jerk-limited laws start and end with s̈ = 0. q''' comes from
/// GeometricPath::EvaluateThirdDerivative or central differences of q''.
///
/// Errors (Status): kInvalidArgument for a null path ("path"), dim() < 1 ("path"), and the
/// fields of KinematicLimits::Validate and TimeOptimalOptions::Validate, or limits so small
/// against the path that ṡ² underflows ("max_velocity", "max_acceleration"); kResourceExhausted
/// for grid_intervals above the cap; kFailedPrecondition ("path") when the path returns a
/// non-finite derivative. Infeasible boundary speeds are not errors: they are outcomes, without a
/// trajectory.
///
/// Cost: O(N·n) time and memory: N + 1 path evaluations for the grid and N·check_points_per_piece
/// for the check (at least 3N with limits_between_grid_points), plus one reachability solve and
/// interval check per tightening pass. For n = 7, N = 1000 (tests/bench/bench_time_optimal.cc,
/// median CPU time of 5, pinned to one core of a shared, loaded 2-core machine): 1.27 ms with
/// the tightening (1 pass), 0.53 ms for the grid-point optimum with the same check points, 0.52
/// ms without them (0.44 ms measured for the latter on an idle machine before).
/// With jerk limits, each refinement pass costs about as much again plus ~4N path evaluations
/// (with q'''); typically 10–25 passes. Thread-safe; no shared state.
StatusOr<TimeOptimalTrajectory> TimeOptimalScaling(const GeometricPathPtr& path,
                                                   const KinematicLimits& limits,
                                                   const TimeOptimalOptions& options);

}  // namespace geodesic
