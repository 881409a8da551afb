// TimeOptimalScaling: validation, the velocity/acceleration optimum (reachability.h), the jerk
// refinement (jerk_filter.h), the dense check (check.h), and sampling of the result.

#include "geodesic/time_optimal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "common/format.h"
#include "timing/check.h"
#include "timing/interval_check.h"
#include "timing/jerk_filter.h"
#include "timing/path_eval.h"
#include "timing/reachability.h"

namespace geodesic {
namespace {

using internal::FormatDouble;

Status ValidateLimit(const VectorXd& v, int n, const std::string& field) {
  if (v.size() != n) {
    return InvalidArgumentError(
        field, "expected " + std::to_string(n) + " entries, got " + std::to_string(v.size()));
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i]) || !(v[i] > 0.0)) {
      return InvalidArgumentError(field + "[" + std::to_string(i) + "]",
                                  "must be finite and > 0, got " + FormatDouble(v[i]));
    }
  }
  return OkStatus();
}

Status ValidateSpeed(double v, const std::string& field) {
  if (!std::isfinite(v) || !(v >= 0.0)) {
    return InvalidArgumentError(field, "must be finite and >= 0 (1/s), got " + FormatDouble(v));
  }
  return OkStatus();
}

// Share of intervals whose active constraint is of `kind`, as "37%".
std::string Share(const std::vector<ActiveConstraint>& active, ConstraintKind kind) {
  if (active.empty()) return "0%";
  const long count = std::count_if(active.begin(), active.end(),
                                   [kind](const ActiveConstraint& a) { return a.kind == kind; });
  return FormatDouble(100.0 * static_cast<double>(count) / static_cast<double>(active.size())) +
         "%";
}

// A stop as the outcome, without a trajectory.
TimeOptimalTrajectory Stopped(TimeOptimalTrajectory r, StopReason reason, const char* where) {
  r.outcome = reason == StopReason::kDeadline ? TimeOptimalOutcome::kDeadline
                                              : TimeOptimalOutcome::kCancelled;
  r.message = std::string(reason == StopReason::kDeadline ? "deadline passed" : "cancelled") +
              " during " + where;
  r.duration = std::numeric_limits<double>::quiet_NaN();
  r.time_law = PathTimeLaw();
  return r;
}

void SetInfeasible(const internal::VaProfile& va, const internal::PathGrid& grid,
                   const TimeOptimalOptions& options, TimeOptimalTrajectory* r) {
  const std::string start = FormatDouble(options.start_path_speed);
  const std::string end = FormatDouble(options.end_path_speed);
  switch (va.status) {
    case internal::VaStatus::kOk:
    case internal::VaStatus::kStopped:
      break;
    case internal::VaStatus::kStartTooFast:
      r->outcome = TimeOptimalOutcome::kInfeasibleStartSpeed;
      r->message = "start_path_speed " + start + " 1/s is above the largest admissible " +
                   FormatDouble(std::sqrt(va.start_max)) +
                   " 1/s at s = 0 (from which the limits can still be kept along the path)";
      break;
    case internal::VaStatus::kStartTooSlow:
      r->outcome = TimeOptimalOutcome::kInfeasibleEndSpeed;
      r->message = "end_path_speed " + end + " 1/s cannot be reached from start_path_speed " +
                   start + " 1/s within the acceleration limits (it needs at least " +
                   FormatDouble(std::sqrt(va.start_min)) + " 1/s at s = 0)";
      break;
    case internal::VaStatus::kEndTooFast:
      r->outcome = TimeOptimalOutcome::kInfeasibleEndSpeed;
      if (va.failed_stage == grid.intervals) {
        r->message = "end_path_speed " + end + " 1/s is above the largest admissible " +
                     FormatDouble(std::sqrt(grid.speed_cap[grid.intervals])) +
                     " 1/s at s = 1 (velocity limits)";
      } else {
        r->message = "end_path_speed " + end +
                     " 1/s cannot be met within the acceleration limits at the end of the path "
                     "(q''·ṡ² there cannot be compensated along the last grid interval)";
      }
      break;
    case internal::VaStatus::kNotControllable:
      r->outcome = TimeOptimalOutcome::kNotControllable;
      r->message =
          "no path speed at s = 0 leads to the end at end_path_speed " + end +
          " 1/s: the controllable set is empty at s = " + FormatDouble(grid.s(va.failed_stage)) +
          " (the limits force the speed below it too close to the end)";
      break;
  }
}

}  // namespace

Status KinematicLimits::Validate(int n) const {
  GEODESIC_RETURN_IF_ERROR(ValidateLimit(max_velocity, n, "max_velocity"));
  GEODESIC_RETURN_IF_ERROR(ValidateLimit(max_acceleration, n, "max_acceleration"));
  if (has_jerk()) GEODESIC_RETURN_IF_ERROR(ValidateLimit(max_jerk, n, "max_jerk"));
  return OkStatus();
}

Status TimeOptimalOptions::Validate() const {
  if (grid_intervals < 2) {
    return InvalidArgumentError("grid_intervals", "must be in [2, " +
                                                      std::to_string(kMaxGridIntervals) +
                                                      "], got " + std::to_string(grid_intervals));
  }
  if (grid_intervals > kMaxGridIntervals) {
    return ResourceExhaustedError("grid_intervals",
                                  "must be <= " + std::to_string(kMaxGridIntervals) + ", got " +
                                      std::to_string(grid_intervals));
  }
  GEODESIC_RETURN_IF_ERROR(ValidateSpeed(start_path_speed, "start_path_speed"));
  GEODESIC_RETURN_IF_ERROR(ValidateSpeed(end_path_speed, "end_path_speed"));
  if (check_points_per_piece < 0 || check_points_per_piece > 64) {
    return InvalidArgumentError(
        "check_points_per_piece",
        "must be in [0, 64], got " + std::to_string(check_points_per_piece));
  }
  return OkStatus();
}

const char* TimeOptimalOutcomeName(TimeOptimalOutcome outcome) {
  switch (outcome) {
    case TimeOptimalOutcome::kOptimal:
      return "OPTIMAL";
    case TimeOptimalOutcome::kJerkLimited:
      return "JERK_LIMITED";
    case TimeOptimalOutcome::kInfeasibleStartSpeed:
      return "INFEASIBLE_START_SPEED";
    case TimeOptimalOutcome::kInfeasibleEndSpeed:
      return "INFEASIBLE_END_SPEED";
    case TimeOptimalOutcome::kNotControllable:
      return "NOT_CONTROLLABLE";
    case TimeOptimalOutcome::kJerkLimitNotMet:
      return "JERK_LIMIT_NOT_MET";
    case TimeOptimalOutcome::kCancelled:
      return "CANCELLED";
    case TimeOptimalOutcome::kDeadline:
      return "DEADLINE";
  }
  return "UNKNOWN";
}

const char* ConstraintKindName(ConstraintKind kind) {
  switch (kind) {
    case ConstraintKind::kNone:
      return "none";
    case ConstraintKind::kVelocity:
      return "velocity";
    case ConstraintKind::kAcceleration:
      return "acceleration";
    case ConstraintKind::kJerk:
      return "jerk";
  }
  return "unknown";
}

PathTimeLaw::State PathTimeLaw::Evaluate(double t) const {
  State st;
  if (pieces.empty()) {
    st.s = 1.0;
    return st;
  }
  t = std::clamp(t, 0.0, end_time);
  const auto it = std::upper_bound(pieces.begin(), pieces.end(), t,
                                   [](double value, const Piece& p) { return value < p.t0; });
  const size_t j = it == pieces.begin() ? 0 : static_cast<size_t>(it - pieces.begin()) - 1;
  const Piece& p = pieces[j];
  const double tau = t - p.t0;
  const double s_next = j + 1 < pieces.size() ? pieces[j + 1].s0 : 1.0;
  st.s = p.s0 + tau * (p.sd0 + tau * (0.5 * p.sdd0 + tau * p.sddd / 6.0));
  st.s = std::clamp(st.s, std::max(0.0, p.s0), std::min(1.0, std::max(p.s0, s_next)));
  st.sd = std::max(0.0, p.sd0 + tau * (p.sdd0 + 0.5 * tau * p.sddd));
  st.sdd = p.sdd0 + tau * p.sddd;
  st.sddd = p.sddd;
  return st;
}

namespace {

Status SampleOne(const TimeOptimalTrajectory& r, double t, const std::string& field,
                 internal::PathDerivatives* d, TimeOptimalSample* out) {
  if (!r.has_trajectory()) {
    return FailedPreconditionError(
        field, std::string("no trajectory (outcome ") + TimeOptimalOutcomeName(r.outcome) + ")");
  }
  if (!std::isfinite(t)) return InvalidArgumentError(field, internal::NonFiniteReason(t));
  const double tol = 1e-12 * std::max(1.0, r.duration);
  if (t < -tol || t > r.duration + tol) {
    return OutOfRangeError(
        field, "must be in [0, " + FormatDouble(r.duration) + "] s, got " + FormatDouble(t));
  }
  const PathTimeLaw::State st = r.time_law.Evaluate(t);
  out->t = std::clamp(t, 0.0, r.duration);
  out->s = st.s;
  out->sd = st.sd;
  out->sdd = st.sdd;
  out->sddd = st.sddd;
  out->q.resize(r.path->dim());
  d->Evaluate(st.s, &out->q);
  out->qd = d->dq() * st.sd;
  out->qdd = d->ddq() * (st.sd * st.sd) + d->dq() * st.sdd;
  if (r.outcome == TimeOptimalOutcome::kJerkLimited) {
    d->EvaluateThird(st.s);
    out->qddd =
        d->dddq() * (st.sd * st.sd * st.sd) + d->ddq() * (3.0 * st.sd * st.sdd) + d->dq() * st.sddd;
  } else {
    out->qddd.resize(0);
  }
  if (!out->q.allFinite() || !out->qd.allFinite() || !out->qdd.allFinite() ||
      !out->qddd.allFinite()) {
    return FailedPreconditionError("path", "non-finite state at s = " + FormatDouble(st.s));
  }
  return OkStatus();
}

}  // namespace

StatusOr<TimeOptimalSample> TimeOptimalTrajectory::SampleAt(double t) const {
  if (!path) return FailedPreconditionError("t", "no trajectory");
  internal::PathDerivatives d(*path);
  TimeOptimalSample out;
  GEODESIC_RETURN_IF_ERROR(SampleOne(*this, t, "t", &d, &out));
  return out;
}

StatusOr<std::vector<TimeOptimalSample>> TimeOptimalTrajectory::SampleAt(
    const std::vector<double>& times) const {
  if (!path) return FailedPreconditionError("times", "no trajectory");
  internal::PathDerivatives d(*path);
  std::vector<TimeOptimalSample> out(times.size());
  for (size_t i = 0; i < times.size(); ++i) {
    GEODESIC_RETURN_IF_ERROR(
        SampleOne(*this, times[i], "times[" + std::to_string(i) + "]", &d, &out[i]));
  }
  return out;
}

StatusOr<std::vector<TimeOptimalSample>> TimeOptimalTrajectory::Sample(
    const Sampling& sampling) const {
  if (!has_trajectory()) {
    return FailedPreconditionError(
        "sampling", std::string("no trajectory (outcome ") + TimeOptimalOutcomeName(outcome) + ")");
  }
  if (duration == 0.0) return SampleAt(std::vector<double>{0.0});
  GEODESIC_RETURN_IF_ERROR(sampling.Validate(duration, "sampling"));
  return SampleAt(sampling.Times(duration));
}

namespace {

constexpr int kMaxDensePasses = 8;
constexpr int kMinDensePoints = 3;

Status TooSmall() {
  return InvalidArgumentError("max_acceleration",
                              "too small for this path: the duration is not finite in double "
                              "precision");
}

// Peaks and active constraints of the refined optimum from its interval checks. The time law is
// stretched by lambda afterwards (ratios of q̇ scale by 1/λ, of q̈ by 1/λ²). A constraint is active
// on an interval when it reaches the limit the profile was solved with there (the limit times the
// interval's tightening; velocity: its square root).
void ReportChecks(const std::vector<internal::IntervalCheck>& checks, const VectorXd& scale,
                  int per_interval, double lambda, TimeOptimalTrajectory* r) {
  const int N = static_cast<int>(checks.size());
  PeakRatios& peaks = r->peaks;
  peaks = PeakRatios{};
  peaks.velocity = peaks.acceleration = 0.0;
  peaks.points = static_cast<long>(N) * (per_interval + 2);
  r->active.assign(N, ActiveConstraint{});
  const double sv = 1.0 / lambda, sa = 1.0 / (lambda * lambda);
  for (int k = 0; k < N; ++k) {
    const internal::IntervalCheck& c = checks[k];
    const double v = c.velocity * sv, a = c.acceleration * sa;
    if (v > peaks.velocity) {
      peaks.velocity = v;
      peaks.velocity_joint = c.velocity_joint;
    }
    if (a > peaks.acceleration) {
      peaks.acceleration = a;
      peaks.acceleration_joint = c.acceleration_joint;
    }
    const double applied = std::min(scale[k], scale[k + 1]);
    const double nv = c.velocity / std::sqrt(applied), na = c.acceleration / applied;
    ActiveConstraint& act = r->active[k];
    act.ratio = std::max(v, a);
    if (std::max(nv, na) >= 1.0 - ActiveConstraint::kActiveTolerance) {
      act.kind = nv >= na ? ConstraintKind::kVelocity : ConstraintKind::kAcceleration;
      act.joint = nv >= na ? c.velocity_joint : c.acceleration_joint;
    }
  }
}

// The velocity/acceleration optimum within the limits between grid points too (interval_check.h):
// solved, checked on every interval, tightened where an interval exceeds, solved again. A
// rest-to-rest law still over a limit after the passes gets a uniform time stretch; with a
// moving end that is not possible (it would change the boundary speed), and the outcome says the
// boundary speed is infeasible.
StatusOr<TimeOptimalTrajectory> ScaleWithinLimits(
    const GeometricPath& path, const KinematicLimits& limits, const TimeOptimalOptions& options,
    const internal::PathGrid& grid, const internal::VaRequest& request, internal::VaWorkspace* ws,
    TimeOptimalTrajectory r) {
  const int N = grid.intervals;
  const bool dense = options.limits_between_grid_points;
  // The interval bound needs second differences: at least 3 interior points when it is used.
  const int per_interval = dense ? std::max(kMinDensePoints, options.check_points_per_piece)
                                 : options.check_points_per_piece;
  internal::InteriorPoints points;
  StopReason stop = StopReason::kNone;
  GEODESIC_RETURN_IF_ERROR(
      internal::EvaluateInterior(path, grid, per_interval, options.stop, &points, &stop));
  if (stop != StopReason::kNone) return Stopped(std::move(r), stop, "the path evaluation");
  internal::RefinedVa refined;
  internal::RefineVa(grid, points, limits, request, dense ? kMaxDensePasses : 0, ws, &refined);
  r.dense_passes = refined.passes;
  if (refined.status == internal::VaStatus::kStopped) {
    return Stopped(std::move(r), refined.stop_reason, "the reachability passes");
  }
  if (refined.status != internal::VaStatus::kOk) {
    SetInfeasible(refined.profile, grid, options, &r);
    if (refined.passes > 0) {
      r.message += " (with the limits tightened where they were exceeded between grid points)";
    }
    return r;
  }
  r.grid_duration = refined.grid_duration;
  const internal::VaProfile& va = refined.profile;
  PathTimeLaw law;
  if (!internal::BuildVaTimeLaw(grid, va, &law) || !std::isfinite(law.end_time)) {
    return TooSmall();
  }
  double lambda = 1.0;
  if (dense && refined.worst_bound > 1.0 + internal::kIntervalTolerance) {
    const int k = refined.worst_interval;
    const std::string where = "on s in [" + FormatDouble(grid.s(k)) + ", " +
                              FormatDouble(grid.s(k + 1)) + "] (bound " +
                              FormatDouble(refined.worst_bound) + " on the limit ratio, after " +
                              std::to_string(refined.passes) + " tightening passes)";
    const bool moving_start = request.x_start > 0.0, moving_end = request.x_end > 0.0;
    if (moving_start || moving_end) {
      // A uniform stretch would change the boundary speeds; blame the nearer moving end.
      const bool blame_start = moving_start && (!moving_end || 2 * k < N);
      r.outcome = blame_start ? TimeOptimalOutcome::kInfeasibleStartSpeed
                              : TimeOptimalOutcome::kInfeasibleEndSpeed;
      r.message = (blame_start ? "start_path_speed " + FormatDouble(options.start_path_speed)
                               : "end_path_speed " + FormatDouble(options.end_path_speed)) +
                  " 1/s: with this boundary speed held fixed, the limits could not be kept "
                  "between the grid points " +
                  where + ", and a uniform time stretch would change the boundary speed";
      return r;
    }
    // Exact: at every s, q̇ scales by 1/λ and q̈ by 1/λ², and so do the interval bounds.
    lambda = std::sqrt(refined.worst_bound) * (1.0 + internal::kIntervalTolerance);
    internal::StretchTimeLaw(lambda, &law);
  }
  r.time_stretch = lambda;
  r.outcome = TimeOptimalOutcome::kOptimal;
  r.duration = r.optimal_duration = law.end_time;
  r.jerk_slowdown = 1.0;
  r.time_law = std::move(law);
  r.path_speed.resize(N + 1);
  for (int k = 0; k <= N; ++k) r.path_speed[k] = std::sqrt(va.x[k]) / lambda;
  r.path_acceleration = va.u;
  for (double& u : r.path_acceleration) u /= lambda * lambda;
  r.velocity_limit.resize(N + 1);
  r.controllable_limit.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    r.velocity_limit[k] = std::sqrt(grid.speed_cap[k]);
    r.controllable_limit[k] = std::sqrt(std::max(va.hi[k], 0.0)) / lambda;
  }
  ReportChecks(refined.checks, refined.scale, per_interval, lambda, &r);
  const std::string detail =
      dense ? FormatDouble(r.duration / r.grid_duration) +
                  "x the optimum checked at grid points only; " + std::to_string(refined.passes) +
                  " tightening passes" +
                  (lambda > 1.0 ? ", time stretch " + FormatDouble(lambda) : std::string())
            : "limits checked at the grid points only; peak ratios between them " +
                  FormatDouble(r.peaks.velocity) + " (velocity), " +
                  FormatDouble(r.peaks.acceleration) + " (acceleration)";
  r.message =
      "time-optimal on " + std::to_string(N) + " grid intervals: " + FormatDouble(r.duration) +
      " s (" + detail + "); active: velocity on " + Share(r.active, ConstraintKind::kVelocity) +
      ", acceleration on " + Share(r.active, ConstraintKind::kAcceleration) + " of the intervals";
  return r;
}

}  // namespace

StatusOr<TimeOptimalTrajectory> TimeOptimalScaling(const GeometricPathPtr& path,
                                                   const KinematicLimits& limits,
                                                   const TimeOptimalOptions& options) {
  if (!path) return InvalidArgumentError("path", "is null");
  const int n = path->dim();
  if (n < 1) return InvalidArgumentError("path", "dim() must be >= 1, got " + std::to_string(n));
  GEODESIC_RETURN_IF_ERROR(limits.Validate(n));
  GEODESIC_RETURN_IF_ERROR(options.Validate());

  const int N = options.grid_intervals;
  internal::PathGrid grid;
  StopReason stop = StopReason::kNone;
  GEODESIC_RETURN_IF_ERROR(internal::EvaluateGrid(*path, limits, N, options.stop, &grid, &stop));

  TimeOptimalTrajectory r;
  r.path = path;
  if (stop != StopReason::kNone) return Stopped(std::move(r), stop, "the path evaluation");
  r.grid.resize(N + 1);
  for (int k = 0; k <= N; ++k) r.grid[k] = grid.s(k);
  const double x_start = options.start_path_speed * options.start_path_speed;
  const double x_end = options.end_path_speed * options.end_path_speed;

  if (grid.zero_length) {
    r.outcome = limits.has_jerk() ? TimeOptimalOutcome::kJerkLimited : TimeOptimalOutcome::kOptimal;
    r.message = "zero-length path (q' = 0 at every grid point): duration 0";
    r.duration = r.optimal_duration = r.grid_duration = 0.0;
    r.jerk_slowdown = 1.0;
    r.path_speed.assign(N + 1, 0.0);
    r.path_acceleration.assign(N, 0.0);
    r.active.assign(N, ActiveConstraint{});
    r.peaks.velocity = r.peaks.acceleration = 0.0;
    if (limits.has_jerk()) r.peaks.jerk = 0.0;
    return r;
  }

  internal::VaWorkspace ws;
  internal::VaRequest request;
  request.x_start = x_start;
  request.x_end = x_end;
  request.stop = options.stop;
  if (!limits.has_jerk()) {
    return ScaleWithinLimits(*path, limits, options, grid, request, &ws, std::move(r));
  }
  internal::VaProfile va;
  internal::SolveVa(grid, limits, request, &ws, &va);
  if (va.status == internal::VaStatus::kStopped) {
    return Stopped(std::move(r), va.stop_reason, "the reachability passes");
  }
  if (va.status != internal::VaStatus::kOk) {
    SetInfeasible(va, grid, options, &r);
    return r;
  }
  PathTimeLaw va_law;
  if (!internal::BuildVaTimeLaw(grid, va, &va_law) || !std::isfinite(va_law.end_time)) {
    // Only limits so small against the path that ṡ² underflows (e.g. a_i = 1e-300) get here.
    return TooSmall();
  }
  r.optimal_duration = va_law.end_time;
  r.grid_duration = va_law.end_time;
  r.path_speed.resize(N + 1);
  for (int k = 0; k <= N; ++k) r.path_speed[k] = std::sqrt(va.x[k]);
  r.path_acceleration = va.u;

  internal::JerkResult jerk;
  GEODESIC_RETURN_IF_ERROR(internal::SolveJerkLimited(*path, limits, options, grid, x_start, x_end,
                                                      r.optimal_duration, &ws, &jerk));
  r.filter_window = jerk.tau;
  r.jerk_iterations = jerk.iterations;
  r.time_stretch = jerk.stretch;
  r.acceleration_scale = jerk.acceleration_scale;
  if (jerk.stop_reason != StopReason::kNone) {
    return Stopped(std::move(r), jerk.stop_reason, "the jerk refinement");
  }
  if (!jerk.met) {
    r.outcome = TimeOptimalOutcome::kJerkLimitNotMet;
    r.message = "jerk limits not met: " + jerk.message;
    return r;
  }
  r.outcome = TimeOptimalOutcome::kJerkLimited;
  r.time_law = std::move(jerk.law);
  r.duration = r.time_law.end_time;
  r.jerk_slowdown = r.duration / r.optimal_duration;
  r.peaks = jerk.report.peaks;
  r.active = std::move(jerk.report.active);
  r.message = "jerk-limited: " + FormatDouble(r.duration) + " s, " + FormatDouble(r.jerk_slowdown) +
              "x the velocity/acceleration optimum (" + FormatDouble(r.optimal_duration) +
              " s); filter window " + FormatDouble(r.filter_window) + " s, " +
              std::to_string(r.jerk_iterations) + " passes, acceleration scale " +
              FormatDouble(r.acceleration_scale) + ", time stretch " +
              FormatDouble(r.time_stretch) + "; active: jerk on " +
              Share(r.active, ConstraintKind::kJerk) + " of the intervals";
  return r;
}

}  // namespace geodesic
