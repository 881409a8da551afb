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
  /// q(s_k) at s_k = k/segments along the final geodesic (when succeeded and segments > 0).
  std::vector<Eigen::VectorXd> nodes;
};

/// Newton iterations from v0_guess until the endpoint residual is <= tolerance.
PolishResult PolishByShooting(const Metric& metric, const Eigen::VectorXd& q0,
                              const Eigen::VectorXd& q1, const Eigen::VectorXd& v0_guess,
                              double tolerance, int segments, const StopSignal* stop);

/// Integrates the geodesic and its variational equations over s in [0, 1]. Fills q(1) and
/// J = ∂q(1)/∂v0 (n×n). Returns false with a reason when the metric became singular or the
/// integration failed.
bool ShootWithSensitivity(const Metric& metric, const Eigen::VectorXd& q0,
                          const Eigen::VectorXd& v0, double rtol, const StopSignal* stop,
                          Eigen::VectorXd* q_end, Eigen::MatrixXd* jacobian, StopReason* stopped,
                          std::string* why, std::vector<Eigen::VectorXd>* nodes = nullptr,
                          int segments = 0);

}  // namespace geodesic::internal
