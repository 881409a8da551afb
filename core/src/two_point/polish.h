#pragma once
// Newton shooting for the two-point solver: find v0 such that the geodesic from q0 with
// q'(0) = v0 reaches q1 at s = 1. The Jacobian ∂q(1)/∂v0 comes from the variational equations,
// integrated alongside the geodesic by Dormand–Prince with exact derivatives of the geodesic
// acceleration (second derivatives of g).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/stop.h"

namespace geodesic::internal {

struct PolishResult {
  bool succeeded = false;
  int iterations = 0;
  Eigen::VectorXd v0;
  double residual = 0.0;  ///< max-norm of q(1; v0) - q1 for the returned v0
  StopReason stop_reason = StopReason::kNone;
  std::string message;  ///< why it failed
  /// q(s_k) at s_k = k/segments along the final geodesic (when succeeded).
  std::vector<Eigen::VectorXd> nodes;
};

/// Newton iterations from v0_guess until the endpoint residual is <= tolerance, at most
/// max_iterations of them.
inline constexpr int kPolishMaxIterations = 12;
PolishResult PolishByShooting(const Metric& metric, const Eigen::VectorXd& q0,
                              const Eigen::VectorXd& q1, const Eigen::VectorXd& v0_guess,
                              double tolerance, int segments, const StopSignal* stop,
                              int max_iterations = kPolishMaxIterations);

struct ShotResult {
  bool ok = false;
  Eigen::VectorXd q_end;               ///< q(1)
  Eigen::MatrixXd jacobian;            ///< ∂q(1)/∂v0 (with_jacobian only)
  std::vector<Eigen::VectorXd> nodes;  ///< q(k/segments), k = 0..segments (segments > 0 only)
  StopReason stopped = StopReason::kNone;
  std::string why;  ///< when !ok
};

/// Integrates the geodesic from (q0, v0) over s in [0, 1] with Dormand–Prince at `rtol`, and
/// with `with_jacobian` also its variational equations (exact, from the second derivatives of
/// g). Fails (ok = false, why) when the metric becomes singular or the integration fails.
ShotResult ShootGeodesic(const Metric& metric, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                         double rtol, bool with_jacobian, const StopSignal* stop, int segments);

}  // namespace geodesic::internal
