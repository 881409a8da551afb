#pragma once
// Time laws: how an answer's geometric path q(s), s ∈ [0, 1], is traversed in time.
//  - a fixed duration T: s = t/T;
//  - a constant metric speed σ: T = length/σ (a geodesic has constant speed in s already);
//  - time-optimal under per-joint velocity, acceleration and (optionally) jerk limits
//    (time_optimal.h: TOPP-RA).
// Fields in error Statuses are named as the service's TimeScaling message names them
// ("time_scaling.max_acceleration[2]").

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "geodesic/metric.h"
#include "geodesic/status.h"
#include "geodesic/stop.h"
#include "geodesic/time_optimal.h"
#include "geodesic/trajectory.h"

namespace geodesic {

/// Time-optimal scaling: its limits (empty vectors: the robot's own, where it has them) and
/// discretization.
struct TimeOptimalSpec {
  KinematicLimits limits;
  TimeOptimalOptions options;
  bool phase_plane = false;  ///< fill TimeLawReport::phase_plane
};

/// The time law of a sampled answer: exactly one of a duration > 0, a metric speed > 0, or
/// time_optimal.
struct TimeScaling {
  double duration = 0.0;      ///< seconds, > 0; or
  double metric_speed = 0.0;  ///< > 0; the duration is length / metric_speed; or
  std::optional<TimeOptimalSpec> time_optimal;

  /// Accepted ranges (beyond them the velocities v0/duration over- or underflow).
  static constexpr double kMinDuration = 1e-9, kMaxDuration = 1e9;
  static constexpr double kMinMetricSpeed = 1e-9, kMaxMetricSpeed = 1e9;

  static TimeScaling Duration(double seconds) { return {seconds, 0.0, std::nullopt}; }
  static TimeScaling MetricSpeed(double speed) { return {0.0, speed, std::nullopt}; }
  static TimeScaling TimeOptimal(TimeOptimalSpec spec) { return {0.0, 0.0, std::move(spec)}; }

  /// The shape and the duration/speed values; names "time_scaling", "time_scaling.duration",
  /// "time_scaling.metric_speed", "time_scaling.grid_intervals", ... The limits' sizes are
  /// checked by ResolveLimits, which knows the robot.
  Status Validate() const;
  /// The duration of a path of this length for the duration and metric-speed laws. Errors name
  /// time_scaling.metric_speed when the length is not finite and > 0 or the duration falls
  /// outside [kMinDuration, kMaxDuration] (FAILED_PRECONDITION).
  StatusOr<double> DurationFor(double length) const;
};

/// The limits of a time-optimal scaling of `metric`'s robot: the spec's own where given, else
/// the robot's (velocity from its URDF, acceleration and jerk where the model carries published
/// figures, see JointInfo). Validates them (KinematicLimits::Validate). Errors name
/// "time_scaling.max_velocity", "time_scaling.max_acceleration[i]", ...; a limit that is
/// neither given nor known is kInvalidArgument saying which joint lacks it.
StatusOr<KinematicLimits> ResolveLimits(const Metric& metric, const TimeOptimalSpec& spec);

/// One run of grid intervals with the same binding constraint.
struct ActiveSegment {
  double s0 = 0.0, s1 = 0.0;  ///< path parameter range
  double t0 = 0.0, t1 = 0.0;  ///< time range, seconds
  ConstraintKind kind = ConstraintKind::kNone;
  int joint = -1;
};

/// A time-optimal law in the phase plane (path speed ṡ against the path parameter s), thinned
/// to at most kMaxPoints points per curve.
struct PhasePlane {
  static constexpr int kMaxPoints = 1001;
  /// The delivered law at evenly spaced times: s in [0, 1] and ṡ (1/s).
  std::vector<double> s, sdot;
  /// At grid points grid_s: TimeOptimalTrajectory's velocity_limit and controllable_limit.
  std::vector<double> grid_s, velocity_limit, controllable_limit;
};

/// What the time law did.
struct TimeLawReport {
  std::string law;        ///< "duration", "metric_speed" or "time_optimal"
  double duration = 0.0;  ///< of the sampled trajectory, seconds (0 when it has none)
  /// Time-optimal only (otherwise outcome kOptimal and NaNs):
  TimeOptimalOutcome outcome = TimeOptimalOutcome::kOptimal;
  std::string message;
  double optimal_duration = std::numeric_limits<double>::quiet_NaN();
  double jerk_slowdown = std::numeric_limits<double>::quiet_NaN();
  PeakRatios peaks;
  std::vector<ActiveSegment> active;
  int grid_intervals = 0;
  KinematicLimits limits;  ///< the limits applied
  PhasePlane phase_plane;  ///< time-optimal with a trajectory and spec.phase_plane only
};

/// A path sampled under a time law: samples with q, q̇, q̈ (and metric speed, end effector), and
/// the report.
struct TimedPath {
  std::vector<Sample> samples;
  TimeLawReport report;
};

/// Samples `path` (the geometric path of an answer of `metric`, of the given length) under
/// `scaling` at `sampling`'s times. A time-optimal scaling whose outcome has no trajectory (an
/// infeasible boundary speed, ...) gives no samples and says why in the report: never samples
/// that break the limits. Errors: the scaling's and sampling's fields; kCancelled /
/// kDeadlineExceeded when `stop` fires.
StatusOr<TimedPath> SampleTimeLaw(const Metric& metric, const GeometricPathPtr& path, double length,
                                  const TimeScaling& scaling, const Sampling& sampling,
                                  const StopSignal* stop = nullptr);

}  // namespace geodesic
