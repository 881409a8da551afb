#pragma once
// Per-joint position bounds and periodicity.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/status.h"

namespace geodesic {

/// Per-joint bounds (radians for revolute joints, metres for prismatic ones). ±infinity means
/// unbounded.
struct JointLimits {
  VectorXd lower;
  VectorXd upper;
  /// True for joints whose configuration is the same modulo 2π (revolute without limits).
  std::vector<bool> periodic;

  static JointLimits Unbounded(int n, bool periodic);
  bool IsBounded(int joint) const;
  /// Whether joint i may be wrapped by 2π: periodic and unbounded.
  bool IsPeriodic(int joint) const;
  /// Checks sizes (n entries each), no NaN and lower <= upper. Fields are named relative to the
  /// limits: "lower[i]", "upper[i]", "periodic".
  Status Validate(int n) const;
  /// Checks lower <= q <= upper; returns kOutOfRange naming field[i] otherwise.
  Status Contains(const VectorRef& q, const std::string& field) const;
};

}  // namespace geodesic
