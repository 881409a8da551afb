#pragma once
// The geodesic equation as a first-order system, written once for shooting, the two-point
// solver's polish and its sampling:
//   y = (q, v),  y' = (v, a(q, v)),  a = −Γ(q)(v, v)  (GeodesicAcceleration in metric.h),
// and, for Newton shooting, the same system with its variational equations:
//   y = (q, v, Φq, Φv),  Φ = ∂(q, v)/∂v0 (n×n each, column-major),
//   Φq' = Φv,  Φv' = ∂a/∂q Φq + ∂a/∂v Φv.
// A state where g is not numerically definite (rcond below the cut-off) cannot be evaluated:
// the integrator then shrinks its step and reports where it stopped.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "geodesic/integrator.h"
#include "geodesic/metric.h"

namespace geodesic::internal {

/// Reciprocal condition number of g below which a geodesic state counts as singular, unless the
/// caller chooses another (ShootingSettings::min_rcond).
inline constexpr double kGeodesicMinRcond = 1e-10;

/// Right-hand side of the geodesic system. Not thread-safe (one per integration).
class GeodesicOde {
 public:
  /// with_variational: integrate Φ as well (needs metric.max_order() >= 2).
  GeodesicOde(const Metric& metric, double min_rcond, bool with_variational);

  /// State size: 2n, or 2n + 2n² with the variational equations.
  int state_size() const;
  /// (q0, v0), with Φq = 0 and Φv = I when variational.
  Eigen::VectorXd InitialState(const VectorRef& q0, const VectorRef& v0) const;
  /// ẏ at y. False when g is not definite enough at q (then *ydot is unspecified).
  bool operator()(const Eigen::VectorXd& y, Eigen::VectorXd* ydot);
  /// As an OdeRhs for IntegrateDopri5; the ODE must outlive it.
  OdeRhs AsRhs();

  /// rcond of g at the last state that failed, and that state's q (diagnostics).
  double failed_rcond() const { return failed_rcond_; }
  const Eigen::VectorXd& failed_q() const { return failed_q_; }
  /// Metric evaluations made so far.
  long metric_evaluations() const { return ws_.metric_evaluations; }

 private:
  bool Variational(const Eigen::VectorXd& y, Eigen::VectorXd* ydot);

  const Metric& metric_;
  int n_;
  double min_rcond_;
  bool variational_;
  GeometryWorkspace ws_;
  Eigen::VectorXd acc_;
  double failed_rcond_ = 1.0;
  Eigen::VectorXd failed_q_;
  // Variational scratch: see geodesic_ode.cc.
  MetricEval eval2_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd s_, drq_, drv_, dgv_, aq_, av_;
  Eigen::VectorXd r_, a_, tmp_;
};

}  // namespace geodesic::internal
