// Validation of two-point problems and settings, and the names of the public enums.

#include <cmath>
#include <string>

#include "common/format.h"
#include "geodesic/two_point.h"

namespace geodesic {

namespace {

std::string Indexed(const std::string& field, size_t i) {
  return field + "[" + std::to_string(i) + "]";
}

Status ValidateVias(const TwoPointProblem& p, int n) {
  int previous = 0;
  for (size_t i = 0; i < p.vias.size(); ++i) {
    const std::string field = Indexed("vias", i);
    const ViaPoint& via = p.vias[i];
    if (via.node < 1 || via.node > p.nodes - 1) {
      return InvalidArgumentError(field + ".node", "must be in [1, " + std::to_string(p.nodes - 1) +
                                                       "], got " + std::to_string(via.node));
    }
    if (via.node <= previous) {
      return InvalidArgumentError(field + ".node", "via nodes must be strictly increasing");
    }
    previous = via.node;
    GEODESIC_RETURN_IF_ERROR(ValidateCoordinates(via.q, n, field + ".q"));
    if (p.limits) GEODESIC_RETURN_IF_ERROR(p.limits->Contains(via.q, field + ".q"));
  }
  return OkStatus();
}

Status ValidateInitialGuess(const TwoPointProblem& p, int n) {
  const std::vector<VectorXd>& guess = p.initial_guess;
  if (guess.empty()) return OkStatus();
  if (guess.size() != static_cast<size_t>(p.nodes) + 1) {
    return InvalidArgumentError("initial_guess",
                                "expected nodes + 1 = " + std::to_string(p.nodes + 1) +
                                    " configurations, got " + std::to_string(guess.size()));
  }
  for (size_t k = 0; k < guess.size(); ++k) {
    const std::string field = Indexed("initial_guess", k) + ".q";
    GEODESIC_RETURN_IF_ERROR(ValidateCoordinates(guess[k], n, field));
    if (p.limits) GEODESIC_RETURN_IF_ERROR(p.limits->Contains(guess[k], field));
  }
  const double scale =
      1e-9 * (1.0 + std::max(p.q0.lpNorm<Eigen::Infinity>(), p.q1.lpNorm<Eigen::Infinity>()));
  if ((guess.front() - p.q0).lpNorm<Eigen::Infinity>() > scale) {
    return InvalidArgumentError("initial_guess[0]", "must equal q0");
  }
  if ((guess.back() - p.q1).lpNorm<Eigen::Infinity>() > scale) {
    return InvalidArgumentError(Indexed("initial_guess", guess.size() - 1), "must equal q1");
  }
  return OkStatus();
}

}  // namespace

Status TwoPointSettings::Validate() const {
  if (!(tolerance > 0.0) || !(tolerance < 1.0)) {
    return InvalidArgumentError("options.tolerance", "must be in (0, 1)");
  }
  if (max_iterations < 1 || max_iterations > 100'000) {
    return InvalidArgumentError("options.max_iterations",
                                "must be in [1, 100000], got " + std::to_string(max_iterations));
  }
  if (!(polish_tolerance >= 1e-14) || !(polish_tolerance < 1.0)) {
    return InvalidArgumentError("options.polish_tolerance", "must be in [1e-14, 1)");
  }
  return OkStatus();
}

StatusOr<TwoPointSolver> TwoPointSolver::Create(const Metric& metric, TwoPointProblem problem,
                                                TwoPointSettings settings) {
  const int n = metric.dim();
  const TwoPointProblem& p = problem;
  GEODESIC_RETURN_IF_ERROR(settings.Validate());
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, p.q0, "q0"));
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, p.q1, "q1"));
  if (p.nodes < 2) {
    return InvalidArgumentError("nodes", "must be >= 2, got " + std::to_string(p.nodes));
  }
  if (p.nodes > TwoPointProblem::kMaxNodes) {
    return InvalidArgumentError(
        "nodes", "must be <= " + std::to_string(TwoPointProblem::kMaxNodes) + ", got " +
                     std::to_string(p.nodes));
  }
  if (p.limits) {
    GEODESIC_RETURN_IF_ERROR(p.limits->Validate(n).WithFieldPrefix("limits"));
    GEODESIC_RETURN_IF_ERROR(p.limits->Contains(p.q0, "q0"));
    GEODESIC_RETURN_IF_ERROR(p.limits->Contains(p.q1, "q1"));
  }
  GEODESIC_RETURN_IF_ERROR(ValidateVias(p, n));
  GEODESIC_RETURN_IF_ERROR(ValidateInitialGuess(p, n));
  if (p.pinv_baseline) GEODESIC_RETURN_IF_ERROR(CheckPinvBaseline(metric));
  GEODESIC_RETURN_IF_ERROR(p.time_scaling.Validate());
  if (p.time_scaling.time_optimal) {
    StatusOr<KinematicLimits> limits = ResolveLimits(metric, *p.time_scaling.time_optimal);
    if (!limits.ok()) return limits.status();
  }
  if (p.sampling) {
    // With a metric speed or a time-optimal law the duration is known only after the solve:
    // the sampling's shape and count cap are checked against a unit span now, the step cap
    // again before sampling.
    const double span = p.time_scaling.duration > 0.0 ? p.time_scaling.duration : 1.0;
    GEODESIC_RETURN_IF_ERROR(p.sampling->Validate(span, "sampling"));
  }
  GeometryWorkspace ws;
  GEODESIC_RETURN_IF_ERROR(CheckPositiveDefinite(metric, p.q0, "q0", &ws));
  GEODESIC_RETURN_IF_ERROR(CheckPositiveDefinite(metric, p.q1, "q1", &ws));
  return TwoPointSolver(metric, std::move(problem), settings);
}

TwoPointSolver::TwoPointSolver(const Metric& metric, TwoPointProblem problem,
                               TwoPointSettings settings)
    : metric_(&metric), problem_(std::move(problem)), settings_(settings) {}

StatusOr<TwoPointResult> SolveTwoPoint(const Metric& metric, const TwoPointProblem& problem,
                                       const TwoPointSettings& settings,
                                       const SolveControl& control) {
  StatusOr<TwoPointSolver> solver = TwoPointSolver::Create(metric, problem, settings);
  if (!solver.ok()) return solver.status();
  return solver->Solve(control);
}

const char* TwoPointOutcomeName(TwoPointOutcome outcome) {
  switch (outcome) {
    case TwoPointOutcome::kConverged:
      return "CONVERGED";
    case TwoPointOutcome::kIterationLimit:
      return "ITERATION_LIMIT";
    case TwoPointOutcome::kInfeasible:
      return "INFEASIBLE";
    case TwoPointOutcome::kCancelled:
      return "CANCELLED";
    case TwoPointOutcome::kDeadline:
      return "DEADLINE";
    case TwoPointOutcome::kNumericalFailure:
      return "NUMERICAL_FAILURE";
  }
  return "UNKNOWN";
}

const char* TwoPointSearchName(TwoPointSearch search) {
  switch (search) {
    case TwoPointSearch::kLocal:
      return "local";
    case TwoPointSearch::kMultiStart:
      return "multi_start";
    case TwoPointSearch::kExhaustive:
      return "exhaustive";
  }
  return "unknown";
}

const char* TwoPointMethodName(TwoPointMethod method) {
  switch (method) {
    case TwoPointMethod::kAuto:
      return "auto";
    case TwoPointMethod::kIpopt:
      return "ipopt";
    case TwoPointMethod::kNewton:
      return "newton";
  }
  return "unknown";
}

}  // namespace geodesic
