#pragma once
// Number and point formatting for messages (internal to core).

#include <cstdio>
#include <string>

#include <Eigen/Core>

namespace geodesic::internal {

/// `x` with `digits` significant digits ("%.6g" by default): "0.523599", "1e-10".
inline std::string FormatDouble(double x, int digits = 6) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
  return buf;
}

/// "(0.523599, 2.0944)".
inline std::string FormatPoint(const Eigen::Ref<const Eigen::VectorXd>& q) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (i > 0) out += ", ";
    out += FormatDouble(q[i]);
  }
  out += ")";
  return out;
}

/// Describes why a double is not finite: "is NaN", "is +Inf", "is -Inf".
inline const char* NonFiniteReason(double x) {
  if (x != x) return "is NaN";
  return x > 0 ? "is +Inf" : "is -Inf";
}

}  // namespace geodesic::internal
