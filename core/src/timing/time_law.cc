// Time laws over an answer's geometric path: fixed duration, constant metric speed, and
// time-optimal under joint limits (TOPP-RA, time_optimal.cc).

#include "geodesic/time_law.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.h"
#include "geodesic/robot.h"

namespace geodesic {

using internal::FormatDouble;

namespace {

// The robot's limit of one kind for every joint, or the first joint without one.
struct RobotLimit {
  VectorXd values;
  int missing_joint = -1;
};

RobotLimit FromRobot(const Robot* robot, int n, double JointInfo::*field) {
  RobotLimit out;
  out.values.resize(n);
  for (int i = 0; i < n; ++i) {
    const double v = robot != nullptr && static_cast<size_t>(i) < robot->joints().size()
                         ? robot->joints()[static_cast<size_t>(i)].*field
                         : std::numeric_limits<double>::infinity();
    if (!std::isfinite(v) && out.missing_joint < 0) out.missing_joint = i;
    out.values[i] = v;
  }
  return out;
}

Status Fill(const Metric& metric, const char* name, double JointInfo::*field, VectorXd* limit) {
  if (limit->size() > 0) return OkStatus();
  const Robot* robot = metric.robot();
  const int n = metric.dim();
  const RobotLimit from_robot = FromRobot(robot, n, field);
  if (from_robot.missing_joint >= 0) {
    const std::string joint =
        robot != nullptr
            ? " (joint " + robot->joints()[static_cast<size_t>(from_robot.missing_joint)].name + ")"
            : "";
    return InvalidArgumentError(
        std::string("time_scaling.") + name,
        "is required: " + std::to_string(n) + " entries, one per joint; the " +
            (robot != nullptr ? "model of " + robot->name() : std::string("metric")) + " has no " +
            name + " for joint " + std::to_string(from_robot.missing_joint) + joint);
  }
  *limit = from_robot.values;
  return OkStatus();
}

// Runs of equal binding constraints, with their time spans.
std::vector<ActiveSegment> ActiveSegments(const TimeOptimalTrajectory& t) {
  std::vector<ActiveSegment> out;
  if (t.active.empty() || t.grid.size() != t.active.size() + 1) return out;
  // Time at each grid point from the delivered law's own pieces (for the velocity/acceleration
  // optimum one piece per interval).
  std::vector<double> times(t.grid.size(), 0.0);
  if (t.time_law.pieces.size() == t.active.size()) {
    for (size_t k = 0; k < t.active.size(); ++k) times[k] = t.time_law.pieces[k].t0;
    times.back() = t.time_law.end_time;
  } else {
    for (size_t k = 0; k < times.size(); ++k) times[k] = std::numeric_limits<double>::quiet_NaN();
  }
  for (size_t k = 0; k < t.active.size(); ++k) {
    const ActiveConstraint& a = t.active[k];
    if (!out.empty() && out.back().kind == a.kind && out.back().joint == a.joint) {
      out.back().s1 = t.grid[k + 1];
      out.back().t1 = times[k + 1];
      continue;
    }
    out.push_back({t.grid[k], t.grid[k + 1], times[k], times[k + 1], a.kind, a.joint});
  }
  return out;
}

// Samples of the uniform law s = t/T.
std::vector<Sample> UniformSamples(const GeometricPath& path, double duration,
                                   const std::vector<double>& times) {
  std::vector<Sample> samples;
  samples.reserve(times.size());
  VectorXd dq, ddq;
  for (double t : times) {
    Sample s;
    s.t = t;
    path.Evaluate(std::clamp(t / duration, 0.0, 1.0), &s.q, &dq, &ddq);
    s.qd = dq / duration;
    s.qdd = ddq / (duration * duration);
    samples.push_back(std::move(s));
  }
  return samples;
}

void FinishSamples(const Metric& metric, const Sampling& sampling, std::vector<Sample>* samples) {
  MetricEval eval;
  eval.Resize(metric.dim(), 0);
  for (Sample& s : *samples) {
    metric.Evaluate(s.q, 0, &eval);
    s.speed_sq = s.qd.dot(eval.g * s.qd);
  }
  AttachEndEffector(metric, samples);
  AttachChainPoints(metric, sampling, samples);
}

PhasePlane PhasePlaneOf(const TimeOptimalTrajectory& t) {
  PhasePlane out;
  const int points = PhasePlane::kMaxPoints;
  for (int i = 0; i < points; ++i) {
    const double time = t.duration * i / (points - 1);
    const PathTimeLaw::State state = t.time_law.Evaluate(time);
    out.s.push_back(state.s);
    out.sdot.push_back(state.sd);
  }
  const int grid_points = static_cast<int>(t.grid.size());
  if (grid_points == 0 || t.velocity_limit.size() != t.grid.size() ||
      t.controllable_limit.size() != t.grid.size()) {
    return out;
  }
  // Every stride-th grid point, and the last.
  const int stride = std::max(1, (grid_points + points - 2) / (points - 1));
  for (int k = 0;; k += stride) {
    k = std::min(k, grid_points - 1);
    out.grid_s.push_back(t.grid[k]);
    out.velocity_limit.push_back(t.velocity_limit[k]);
    out.controllable_limit.push_back(t.controllable_limit[k]);
    if (k == grid_points - 1) break;
  }
  return out;
}

}  // namespace

Status TimeScaling::Validate() const {
  const int laws = (duration != 0.0 ? 1 : 0) + (metric_speed != 0.0 ? 1 : 0) +
                   (time_optimal.has_value() ? 1 : 0);
  if (laws != 1) {
    return InvalidArgumentError("time_scaling",
                                "set exactly one of duration, metric_speed or time_optimal");
  }
  // Outside these ranges the sampled velocities v0/duration over- or underflow.
  if (duration != 0.0 && !(duration >= kMinDuration && duration <= kMaxDuration)) {
    return InvalidArgumentError("time_scaling.duration",
                                "must be in [1e-09, 1e+09] s, got " + FormatDouble(duration));
  }
  if (metric_speed != 0.0 &&
      !(metric_speed >= kMinMetricSpeed && metric_speed <= kMaxMetricSpeed)) {
    return InvalidArgumentError("time_scaling.metric_speed",
                                "must be in [1e-09, 1e+09], got " + FormatDouble(metric_speed));
  }
  if (time_optimal) {
    GEODESIC_RETURN_IF_ERROR(time_optimal->options.Validate().WithFieldPrefix("time_scaling"));
  }
  return OkStatus();
}

StatusOr<double> TimeScaling::DurationFor(double length) const {
  if (duration > 0.0) return duration;
  if (!(std::isfinite(length) && length > 0.0)) {
    return FailedPreconditionError("time_scaling.metric_speed",
                                   "the path has zero or unknown length; give a duration instead");
  }
  const double t = length / metric_speed;
  if (!(t >= kMinDuration && t <= kMaxDuration)) {
    return FailedPreconditionError("time_scaling.metric_speed",
                                   "gives a duration of " + FormatDouble(t) + " s for length " +
                                       FormatDouble(length) +
                                       ", outside [1e-09, 1e+09] s; give a duration instead");
  }
  return t;
}

StatusOr<KinematicLimits> ResolveLimits(const Metric& metric, const TimeOptimalSpec& spec) {
  KinematicLimits limits = spec.limits;
  GEODESIC_RETURN_IF_ERROR(
      Fill(metric, "max_velocity", &JointInfo::max_velocity, &limits.max_velocity));
  GEODESIC_RETURN_IF_ERROR(
      Fill(metric, "max_acceleration", &JointInfo::max_acceleration, &limits.max_acceleration));
  GEODESIC_RETURN_IF_ERROR(limits.Validate(metric.dim()).WithFieldPrefix("time_scaling"));
  return limits;
}

StatusOr<TimedPath> SampleTimeLaw(const Metric& metric, const GeometricPathPtr& path, double length,
                                  const TimeScaling& scaling, const Sampling& sampling,
                                  const StopSignal* stop) {
  GEODESIC_RETURN_IF_ERROR(scaling.Validate());
  if (path == nullptr || path->dim() != metric.dim()) {
    return InvalidArgumentError("path", "must have the metric's dimension");
  }
  TimedPath out;
  if (!scaling.time_optimal) {
    StatusOr<double> duration = scaling.DurationFor(length);
    if (!duration.ok()) return duration.status();
    GEODESIC_RETURN_IF_ERROR(sampling.Validate(*duration, "sampling"));
    out.report.law = scaling.duration > 0.0 ? "duration" : "metric_speed";
    out.report.duration = *duration;
    out.samples = UniformSamples(*path, *duration, sampling.Times(*duration));
    FinishSamples(metric, sampling, &out.samples);
    return out;
  }
  StatusOr<KinematicLimits> limits = ResolveLimits(metric, *scaling.time_optimal);
  if (!limits.ok()) return limits.status();
  TimeOptimalOptions options = scaling.time_optimal->options;
  options.stop = stop;
  StatusOr<TimeOptimalTrajectory> scaled = TimeOptimalScaling(path, *limits, options);
  if (!scaled.ok()) return scaled.status().WithFieldPrefix("time_scaling");
  TimeLawReport& report = out.report;
  report.law = "time_optimal";
  report.outcome = scaled->outcome;
  report.message = scaled->message;
  report.optimal_duration = scaled->optimal_duration;
  report.jerk_slowdown = scaled->jerk_slowdown;
  report.peaks = scaled->peaks;
  report.active = ActiveSegments(*scaled);
  report.grid_intervals = options.grid_intervals;
  report.limits = *limits;
  if (scaled->outcome == TimeOptimalOutcome::kCancelled) {
    return Status(StatusCode::kCancelled, "", "cancelled");
  }
  if (scaled->outcome == TimeOptimalOutcome::kDeadline) {
    return Status(StatusCode::kDeadlineExceeded, "", "deadline exceeded");
  }
  if (!scaled->has_trajectory()) return out;  // the outcome is the news; no samples
  report.duration = scaled->duration;
  if (scaling.time_optimal->phase_plane) report.phase_plane = PhasePlaneOf(*scaled);
  StatusOr<std::vector<TimeOptimalSample>> samples = scaled->Sample(sampling);
  if (!samples.ok()) return samples.status();
  out.samples.reserve(samples->size());
  for (TimeOptimalSample& s : *samples) {
    Sample sample;
    sample.t = s.t;
    sample.q = std::move(s.q);
    sample.qd = std::move(s.qd);
    sample.qdd = std::move(s.qdd);
    out.samples.push_back(std::move(sample));
  }
  FinishSamples(metric, sampling, &out.samples);
  return out;
}

}  // namespace geodesic
