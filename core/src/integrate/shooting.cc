// Initial-value geodesics: the geodesic equation as a first-order system y = (q, q̇) integrated
// with Dormand–Prince; samples come from the dense output.

#include "geodesic/shooting.h"

#include <cmath>
#include <limits>
#include <string>

#include "common/clock.h"
#include "common/format.h"
#include "geodesic/geodesic_path.h"
#include "geodesic/integrator.h"
#include "integrate/geodesic_ode.h"

namespace geodesic {

using internal::FormatDouble;
using internal::FormatPoint;

namespace {

// When the step size collapses with g this close to singular, the cause is the singularity
// (the solution blows up there), not a numerical failure.
constexpr double kCollapseRcondFactor = 1e6;

// The path of a completed shot, retimed by the problem's time law: true when the samples were
// replaced (with their own end effector and chain points). Keeps the geodesic's own time (and
// says so in the message) when the shot did not complete or the law cannot be applied.
bool Retime(const Metric& metric, const ShootingProblem& p, const StopSignal* stop,
            ShootingResult* result) {
  const auto note = [result](const std::string& why) {
    result->message += (result->message.empty() ? "" : "; ") + ("time law not applied: " + why);
  };
  if (result->outcome != ShootingOutcome::kCompleted) {
    note("the shot did not complete");
    return false;
  }
  StatusOr<GeometricPathPtr> path = MakeGeodesicPath(metric, p.q0, p.qd0 * p.t_final, stop);
  if (!path.ok()) {
    note(path.status().ToString());
    return false;
  }
  const double length = std::sqrt(std::max(0.0, result->samples.front().speed_sq)) * p.t_final;
  StatusOr<TimedPath> timed =
      SampleTimeLaw(metric, *path, length, *p.time_scaling, p.sampling, stop);
  if (!timed.ok()) {
    note(timed.status().ToString());
    return false;
  }
  result->samples = std::move(timed->samples);
  result->time_law = std::move(timed->report);
  return true;
}

}  // namespace

const char* ShootingOutcomeName(ShootingOutcome outcome) {
  switch (outcome) {
    case ShootingOutcome::kCompleted:
      return "COMPLETED";
    case ShootingOutcome::kSingularity:
      return "SINGULARITY";
    case ShootingOutcome::kStepLimit:
      return "STEP_LIMIT";
    case ShootingOutcome::kCancelled:
      return "CANCELLED";
    case ShootingOutcome::kDeadline:
      return "DEADLINE";
    case ShootingOutcome::kNumericalFailure:
      return "NUMERICAL_FAILURE";
  }
  return "UNKNOWN";
}

Status ShootingSettings::Validate() const {
  if (!std::isfinite(rtol) || rtol < 1e-14 || rtol >= 1.0) {
    return InvalidArgumentError("rtol", "must be in [1e-14, 1), got " + FormatDouble(rtol));
  }
  if (!std::isfinite(atol) || atol <= 0.0) {
    return InvalidArgumentError("atol", "must be finite and > 0, got " + FormatDouble(atol));
  }
  if (max_steps <= 0) {
    return InvalidArgumentError("max_steps", "must be > 0, got " + std::to_string(max_steps));
  }
  if (!std::isfinite(min_rcond) || min_rcond < 0.0 || min_rcond >= 1.0) {
    return InvalidArgumentError("min_rcond", "must be in [0, 1), got " + FormatDouble(min_rcond));
  }
  return OkStatus();
}

StatusOr<ShootingSolver> ShootingSolver::Create(const Metric& metric, ShootingProblem problem,
                                                ShootingSettings settings) {
  GEODESIC_RETURN_IF_ERROR(settings.Validate());
  if (!std::isfinite(problem.t_final) || problem.t_final <= 0.0) {
    return InvalidArgumentError("t_final",
                                "must be finite and > 0, got " + FormatDouble(problem.t_final));
  }
  if (problem.time_scaling) {
    GEODESIC_RETURN_IF_ERROR(problem.time_scaling->Validate());
    if (problem.time_scaling->time_optimal) {
      StatusOr<KinematicLimits> limits = ResolveLimits(metric, *problem.time_scaling->time_optimal);
      if (!limits.ok()) return limits.status();
    }
  }
  // With a time law the samples span its duration (known now only for a fixed duration).
  const double span = !problem.time_scaling                  ? problem.t_final
                      : problem.time_scaling->duration > 0.0 ? problem.time_scaling->duration
                                                             : 1.0;
  GEODESIC_RETURN_IF_ERROR(problem.sampling.Validate(span, "sampling"));
  if (problem.baseline_samples != 0 &&
      (problem.baseline_samples < 2 || problem.baseline_samples > problem.sampling.max_samples)) {
    return InvalidArgumentError(
        "baseline_samples", "must be 0 or in [2, " + std::to_string(problem.sampling.max_samples) +
                                "], got " + std::to_string(problem.baseline_samples));
  }
  if (problem.pinv_baseline_samples != 0) {
    if (problem.pinv_baseline_samples < 2 ||
        problem.pinv_baseline_samples > problem.sampling.max_samples) {
      return InvalidArgumentError("pinv_baseline_samples",
                                  "must be 0 or in [2, " +
                                      std::to_string(problem.sampling.max_samples) + "], got " +
                                      std::to_string(problem.pinv_baseline_samples));
    }
    GEODESIC_RETURN_IF_ERROR(CheckPinvBaseline(metric));
  }
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, problem.q0, "q0"));
  GEODESIC_RETURN_IF_ERROR(ValidateFiniteVector(problem.qd0, metric.dim(), "qd0"));
  GeometryWorkspace ws;
  GEODESIC_RETURN_IF_ERROR(
      CheckPositiveDefinite(metric, problem.q0, "q0", &ws, settings.min_rcond));
  // A start velocity so large that the speed or the acceleration overflows has no trustworthy
  // geodesic in double precision: say so rather than integrate infinities.
  const double speed_sq = MetricSpeedSquared(metric, problem.q0, problem.qd0, &ws);
  VectorXd acc;
  if (!std::isfinite(speed_sq) ||
      !GeodesicAcceleration(metric, problem.q0, problem.qd0, &ws, &acc) || !acc.allFinite()) {
    return InvalidArgumentError(
        "qd0", "is too large: the squared metric speed qd0ᵀ g(q0) qd0 (" + FormatDouble(speed_sq) +
                   ") and the geodesic acceleration at q0 must be finite in double precision");
  }
  return ShootingSolver(metric, std::move(problem), settings);
}

ShootingResult ShootingSolver::Run(const StopSignal* stop) const {
  const auto start = internal::Clock::now();
  const Metric& metric = *metric_;
  const ShootingProblem& p = problem_;
  const int n = metric.dim();
  const std::vector<double> times = p.sampling.Times(p.t_final);
  ShootingResult result;
  result.samples.reserve(times.size());

  internal::GeodesicOde ode(metric, settings_.min_rcond, /*with_variational=*/false);
  GeometryWorkspace ws;  // for the samples' metric speeds and the final diagnosis
  size_t next = 0;
  const auto add_sample = [&](double t, const VectorXd& y) {
    Sample s;
    s.t = t;
    s.q = y.head(n);
    s.qd = y.tail(n);
    // q̈ = −Γ(q)(q̇, q̇); the evaluation leaves g(q) in ws for the metric speed. (Samples are
    // accepted states, where g is definite.)
    if (!GeodesicAcceleration(metric, s.q, s.qd, &ws, &s.qdd)) {
      s.qdd = VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
    }
    s.speed_sq = s.qd.dot(ws.eval.g * s.qd);
    result.samples.push_back(std::move(s));
  };
  const VectorXd y0 = ode.InitialState(p.q0, p.qd0);
  add_sample(0.0, y0);
  next = 1;
  const StepObserver observer = [&](const Dopri5Step& step) {
    while (next < times.size() && times[next] <= step.t1) {
      const double t = times[next];
      add_sample(t, settings_.exact_samples ? step.Resolve(t) : step.Interpolate(t));
      ++next;
    }
    return true;
  };

  Dopri5Options dopri;
  dopri.rtol = settings_.rtol;
  dopri.atol = settings_.atol;
  dopri.max_steps = settings_.max_steps;
  dopri.stop = stop;
  const Dopri5Result r = IntegrateDopri5(ode.AsRhs(), 0.0, y0, p.t_final, dopri, observer);

  result.t_reached = r.t_reached;
  result.steps = r.steps;
  result.rejected_steps = r.rejected;
  const VectorXd q_end = r.y.head(n);
  double last_rcond = 0.0;  // at the last accepted state
  if (r.y.allFinite()) {
    ws.eval.Resize(n, 0);
    metric.Evaluate(q_end, 0, &ws.eval);
    ++ws.metric_evaluations;
    ws.llt.compute(ws.eval.g);
    last_rcond = ws.llt.info() == Eigen::Success ? CholeskyRcond(ws.llt) : 0.0;
  }
  const std::string at = " at t = " + FormatDouble(r.t_reached) + ", q = " + FormatPoint(q_end);
  switch (r.status) {
    case Dopri5Status::kCompleted:
      result.outcome = ShootingOutcome::kCompleted;
      result.t_reached = p.t_final;
      break;
    case Dopri5Status::kRhsFailed:
      if (ode.failed_rcond() >= settings_.min_rcond) {
        // g was fine there: the acceleration (quadratic in q̇) was not finite.
        result.outcome = ShootingOutcome::kNumericalFailure;
        result.message =
            "the geodesic acceleration is not finite just after t = " + FormatDouble(r.t_reached) +
            " near q = " + FormatPoint(ode.failed_q()) + " (rcond " +
            FormatDouble(ode.failed_rcond()) +
            ": g is regular there; the velocity is too large for double precision)" +
            "; stopped at the last good state" + at;
        break;
      }
      result.outcome = ShootingOutcome::kSingularity;
      result.message =
          metric.Describe() + " becomes singular just after t = " + FormatDouble(r.t_reached) +
          " (rcond " + FormatDouble(ode.failed_rcond()) + " < min_rcond " +
          FormatDouble(settings_.min_rcond) + " near q = " + FormatPoint(ode.failed_q()) +
          "); stopped at the last good state" + at;
      break;
    case Dopri5Status::kStepUnderflow:
    case Dopri5Status::kNonFinite:
      if (last_rcond < kCollapseRcondFactor * std::max(settings_.min_rcond, 1e-16)) {
        result.outcome = ShootingOutcome::kSingularity;
        result.message = "step size collapsed approaching a singularity of " + metric.Describe() +
                         " (rcond " + FormatDouble(last_rcond) + "); stopped" + at;
      } else {
        result.outcome = ShootingOutcome::kNumericalFailure;
        result.message = std::string(Dopri5StatusDescription(r.status)) + at;
      }
      break;
    case Dopri5Status::kStepLimit:
      result.outcome = ShootingOutcome::kStepLimit;
      result.message = "reached max_steps = " + std::to_string(settings_.max_steps) + at;
      break;
    case Dopri5Status::kCancelled:
    case Dopri5Status::kDeadline:
      result.outcome = r.status == Dopri5Status::kCancelled ? ShootingOutcome::kCancelled
                                                            : ShootingOutcome::kDeadline;
      result.message = Dopri5StatusDescription(r.status) + at;
      break;
  }
  AttachEndEffector(metric, &result.samples);
  const bool retimed = p.time_scaling && Retime(metric, p, stop, &result);
  if (!retimed) AttachChainPoints(metric, p.sampling, &result.samples);
  // The paper's comparison (Fig. 3b): joint interpolation to where the geodesic went.
  if (p.baseline_samples > 0 && result.samples.size() >= 2) {
    StatusOr<BaselineResult> baseline =
        JointInterpolationBaseline(metric, p.q0, result.samples.back().q, p.baseline_samples);
    if (baseline.ok()) result.baseline = std::move(baseline).value();
  }
  if (p.pinv_baseline_samples > 0 && result.samples.size() >= 2) {
    PinvBaselineOptions options;
    options.samples = p.pinv_baseline_samples;
    options.stop = stop;
    result.pinv_baseline = PinvBaselineOrFailure(metric, p.q0, result.samples.back().q, options);
  }
  result.metric_evaluations = ode.metric_evaluations() + ws.metric_evaluations;
  result.seconds = internal::SecondsSince(start);
  return result;
}

StatusOr<ShootingResult> Shoot(const Metric& metric, const ShootingProblem& problem,
                               const ShootingSettings& settings, const StopSignal* stop) {
  StatusOr<ShootingSolver> solver = ShootingSolver::Create(metric, problem, settings);
  if (!solver.ok()) return solver.status();
  return solver->Run(stop);
}

}  // namespace geodesic
