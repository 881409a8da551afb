#include "geodesic/joint_limits.h"

#include <cmath>
#include <limits>
#include <string>

#include "common/format.h"

namespace geodesic {

using internal::FormatDouble;

JointLimits JointLimits::Unbounded(int n, bool periodic) {
  JointLimits limits;
  limits.lower = VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  limits.upper = VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  limits.periodic.assign(static_cast<size_t>(n), periodic);
  return limits;
}

bool JointLimits::IsBounded(int joint) const {
  return std::isfinite(lower[joint]) || std::isfinite(upper[joint]);
}

bool JointLimits::IsPeriodic(int joint) const {
  return static_cast<size_t>(joint) < periodic.size() && periodic[static_cast<size_t>(joint)] &&
         !IsBounded(joint);
}

Status JointLimits::Validate(int n) const {
  const auto size_error = [&](const char* name, Eigen::Index got) {
    return InvalidArgumentError(
        name, "expected " + std::to_string(n) + " entries, got " + std::to_string(got));
  };
  if (lower.size() != n) return size_error("lower", lower.size());
  if (upper.size() != n) return size_error("upper", upper.size());
  if (periodic.size() != static_cast<size_t>(n)) {
    return size_error("periodic", static_cast<Eigen::Index>(periodic.size()));
  }
  for (int i = 0; i < n; ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    if (std::isnan(lower[i])) return InvalidArgumentError("lower" + idx, "is NaN");
    if (std::isnan(upper[i])) return InvalidArgumentError("upper" + idx, "is NaN");
    if (lower[i] > upper[i]) {
      return InvalidArgumentError("lower" + idx, "lower bound " + FormatDouble(lower[i]) +
                                                     " exceeds upper bound " +
                                                     FormatDouble(upper[i]));
    }
  }
  return OkStatus();
}

Status JointLimits::Contains(const VectorRef& q, const std::string& field) const {
  if (q.size() != lower.size()) {
    return InvalidArgumentError(field, "expected " + std::to_string(lower.size()) +
                                           " entries, got " + std::to_string(q.size()));
  }
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!(q[i] >= lower[i] && q[i] <= upper[i])) {
      return OutOfRangeError(field + "[" + std::to_string(i) + "]",
                             FormatDouble(q[i]) + " is outside the joint limits [" +
                                 FormatDouble(lower[i]) + ", " + FormatDouble(upper[i]) + "]");
    }
  }
  return OkStatus();
}

}  // namespace geodesic
