// Validation and names for the two-point solver's public types.

#include <cmath>
#include <string>

#include "geodesic/two_point.h"

namespace geodesic {

Status TwoPointOptions::Validate(int n) const {
  if (nodes < 2) {
    return InvalidArgumentError("options.nodes", "must be >= 2, got " + std::to_string(nodes));
  }
  if (nodes > kMaxNodes) {
    return ResourceExhaustedError("options.nodes", "must be <= " + std::to_string(kMaxNodes) +
                                                       ", got " + std::to_string(nodes));
  }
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
  if (limits) GEODESIC_RETURN_IF_ERROR(limits->Validate(n, "options.limits"));
  int previous = 0;
  for (size_t i = 0; i < vias.size(); ++i) {
    const std::string field = "options.vias[" + std::to_string(i) + "]";
    const ViaPoint& via = vias[i];
    if (via.node < 1 || via.node > nodes - 1) {
      return InvalidArgumentError(field + ".node", "must be in [1, " + std::to_string(nodes - 1) +
                                                       "], got " + std::to_string(via.node));
    }
    if (via.node <= previous) {
      return InvalidArgumentError(field + ".node", "via nodes must be strictly increasing");
    }
    previous = via.node;
    GEODESIC_RETURN_IF_ERROR(ValidateFiniteVector(via.q, n, field + ".q"));
    if (limits) GEODESIC_RETURN_IF_ERROR(limits->Contains(via.q, field + ".q"));
  }
  if (!initial_guess.empty()) {
    if (initial_guess.size() != static_cast<size_t>(nodes) + 1) {
      return InvalidArgumentError("options.initial_guess",
                                  "expected " + std::to_string(nodes + 1) +
                                      " configurations, got " +
                                      std::to_string(initial_guess.size()));
    }
    for (size_t k = 0; k < initial_guess.size(); ++k) {
      const std::string field = "options.initial_guess[" + std::to_string(k) + "]";
      GEODESIC_RETURN_IF_ERROR(ValidateFiniteVector(initial_guess[k], n, field));
      if (limits) GEODESIC_RETURN_IF_ERROR(limits->Contains(initial_guess[k], field));
    }
  }
  return OkStatus();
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

Status TimeScaling::Validate() const {
  const bool has_duration = duration != 0.0, has_speed = metric_speed != 0.0;
  if (has_duration == has_speed) {
    return InvalidArgumentError("scaling", "set exactly one of duration or metric_speed");
  }
  if (has_duration && !(std::isfinite(duration) && duration > 0.0)) {
    return InvalidArgumentError("scaling.duration", "must be finite and > 0");
  }
  if (has_speed && !(std::isfinite(metric_speed) && metric_speed > 0.0)) {
    return InvalidArgumentError("scaling.metric_speed", "must be finite and > 0");
  }
  return OkStatus();
}

}  // namespace geodesic
