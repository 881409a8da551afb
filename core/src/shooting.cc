// Initial-value geodesics: the geodesic equation as a first-order system y = (q, q̇) integrated
// with Dormand–Prince; samples come from the dense output.

#include "geodesic/shooting.h"

#include <chrono>
#include <cmath>
#include <string>

#include "format_internal.h"
#include "geodesic/integrator.h"

namespace geodesic {

using internal::FormatDouble;
using internal::FormatPoint;

namespace {

// When the step size collapses with g this close to singular, the cause is the singularity
// (the solution blows up there), not a numerical failure.
constexpr double kCollapseRcondFactor = 1e6;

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

Status ShootingOptions::Validate() const {
  if (!std::isfinite(t_final) || t_final <= 0.0) {
    return InvalidArgumentError("options.t_final",
                                "must be finite and > 0, got " + FormatDouble(t_final));
  }
  if (!std::isfinite(rtol) || rtol < 1e-14 || rtol >= 1.0) {
    return InvalidArgumentError("options.rtol", "must be in [1e-14, 1), got " + FormatDouble(rtol));
  }
  if (!std::isfinite(atol) || atol <= 0.0) {
    return InvalidArgumentError("options.atol",
                                "must be finite and > 0, got " + FormatDouble(atol));
  }
  if (max_steps <= 0) {
    return InvalidArgumentError("options.max_steps",
                                "must be > 0, got " + std::to_string(max_steps));
  }
  if (!std::isfinite(min_rcond) || min_rcond < 0.0 || min_rcond >= 1.0) {
    return InvalidArgumentError("options.min_rcond",
                                "must be in [0, 1), got " + FormatDouble(min_rcond));
  }
  return sampling.Validate(t_final, "options.sampling");
}

StatusOr<ShootingResult> Shoot(const Metric& metric, const VectorRef& q0, const VectorRef& qd0,
                               const ShootingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  GEODESIC_RETURN_IF_ERROR(options.Validate());
  const int n = metric.dim();
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q0, "q0"));
  GEODESIC_RETURN_IF_ERROR(ValidateFiniteVector(qd0, n, "qd0"));
  GeometryWorkspace ws;
  GEODESIC_RETURN_IF_ERROR(CheckPositiveDefinite(metric, q0, "q0", &ws, options.min_rcond));

  const std::vector<double> times = options.sampling.Times(options.t_final);
  ShootingResult result;
  result.samples.reserve(times.size());

  VectorXd acc(n);
  double last_rcond = 0.0;      // at the last accepted state
  double rejected_rcond = 1.0;  // at the last stage that failed
  VectorXd rejected_q = q0;
  const OdeRhs rhs = [&](double, const VectorXd& y, VectorXd* ydot) {
    double rcond = 0.0;
    const bool ok = GeodesicAcceleration(metric, y.head(n), y.tail(n), &ws, &acc, &rcond);
    if (!ok || !(rcond >= options.min_rcond)) {
      rejected_rcond = rcond;
      rejected_q = y.head(n);
      return false;
    }
    ydot->resize(2 * n);
    ydot->head(n) = y.tail(n);
    ydot->tail(n) = acc;
    return true;
  };

  size_t next = 0;
  const auto add_sample = [&](double t, const VectorXd& y) {
    Sample s;
    s.t = t;
    s.q = y.head(n);
    s.qd = y.tail(n);
    s.speed_sq = MetricSpeedSquared(metric, s.q, s.qd, &ws);
    result.samples.push_back(std::move(s));
  };
  VectorXd y0(2 * n);
  y0 << q0, qd0;
  add_sample(0.0, y0);
  next = 1;
  const StepObserver observer = [&](const Dopri5Step& step) {
    while (next < times.size() && times[next] <= step.t1) {
      const double t = times[next];
      add_sample(t, options.exact_samples ? step.Resolve(t) : step.Interpolate(t));
      ++next;
    }
    return true;
  };

  Dopri5Options dopri;
  dopri.rtol = options.rtol;
  dopri.atol = options.atol;
  dopri.max_steps = options.max_steps;
  dopri.stop = options.stop;
  const Dopri5Result r = IntegrateDopri5(rhs, 0.0, y0, options.t_final, dopri, observer);

  result.t_reached = r.t_reached;
  result.steps = r.steps;
  result.rejected_steps = r.rejected;
  const VectorXd q_end = r.y.head(n);
  if (r.y.allFinite()) {
    // Condition of g at the last trusted state, for the diagnosis below.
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
      result.t_reached = options.t_final;
      break;
    case Dopri5Status::kRhsFailed:
      result.outcome = ShootingOutcome::kSingularity;
      result.message = metric.Describe() +
                       " becomes singular just after t = " + FormatDouble(r.t_reached) +
                       " (rcond " + FormatDouble(rejected_rcond) + " < min_rcond " +
                       FormatDouble(options.min_rcond) + " near q = " + FormatPoint(rejected_q) +
                       "); stopped at the last good state" + at;
      break;
    case Dopri5Status::kStepUnderflow:
    case Dopri5Status::kNonFinite:
      if (last_rcond < kCollapseRcondFactor * std::max(options.min_rcond, 1e-16)) {
        result.outcome = ShootingOutcome::kSingularity;
        result.message = "step size collapsed approaching a singularity of " + metric.Describe() +
                         " (rcond " + FormatDouble(last_rcond) + "); stopped" + at;
      } else {
        result.outcome = ShootingOutcome::kNumericalFailure;
        result.message = r.status == Dopri5Status::kNonFinite
                             ? "the state became non-finite after" + at
                             : "step size underflow" + at;
      }
      break;
    case Dopri5Status::kStepLimit:
      result.outcome = ShootingOutcome::kStepLimit;
      result.message = "reached max_steps = " + std::to_string(options.max_steps) + at;
      break;
    case Dopri5Status::kCancelled:
      result.outcome = ShootingOutcome::kCancelled;
      result.message = "cancelled" + at;
      break;
    case Dopri5Status::kDeadline:
      result.outcome = ShootingOutcome::kDeadline;
      result.message = "deadline exceeded" + at;
      break;
  }
  result.metric_evaluations = ws.metric_evaluations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace geodesic
