#include "integrate/geodesic_ode.h"

#include "common/check.h"

namespace geodesic::internal {

GeodesicOde::GeodesicOde(const Metric& metric, double min_rcond, bool with_variational)
    : metric_(metric), n_(metric.dim()), min_rcond_(min_rcond), variational_(with_variational) {
  GEODESIC_DCHECK(!with_variational || metric.max_order() >= 2,
                  "the variational equations need exact second derivatives of g");
  const int n = n_;
  acc_.resize(n);
  failed_q_ = Eigen::VectorXd::Zero(n);
  if (variational_) {
    eval2_.Resize(n, 2);
    s_.resize(n, n);
    drq_.resize(n, n);
    drv_.resize(n, n);
    dgv_.resize(n, n);
    aq_.resize(n, n);
    av_.resize(n, n);
    r_.resize(n);
    a_.resize(n);
    tmp_.resize(n);
  }
}

int GeodesicOde::state_size() const { return variational_ ? 2 * n_ + 2 * n_ * n_ : 2 * n_; }

Eigen::VectorXd GeodesicOde::InitialState(const VectorRef& q0, const VectorRef& v0) const {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(state_size());
  y.segment(0, n_) = q0;
  y.segment(n_, n_) = v0;
  if (variational_) {
    Eigen::Map<Eigen::MatrixXd>(y.data() + 2 * n_ + n_ * n_, n_, n_).setIdentity();
  }
  return y;
}

bool GeodesicOde::operator()(const Eigen::VectorXd& y, Eigen::VectorXd* ydot) {
  GEODESIC_DCHECK(y.size() == state_size(), "state of the wrong size");
  if (variational_) return Variational(y, ydot);
  const int n = n_;
  double rcond = 0.0;
  const bool ok = GeodesicAcceleration(metric_, y.head(n), y.tail(n), &ws_, &acc_, &rcond);
  if (!ok || !(rcond >= min_rcond_)) {
    failed_rcond_ = rcond;
    failed_q_ = y.head(n);
    return false;
  }
  ydot->resize(2 * n);
  ydot->head(n) = y.tail(n);
  ydot->tail(n) = acc_;
  return true;
}

OdeRhs GeodesicOde::AsRhs() {
  return
      [this](double, const Eigen::VectorXd& y, Eigen::VectorXd* ydot) { return (*this)(y, ydot); };
}

// Geodesic acceleration a(q, v) and its Jacobians, from g a = r with
//   r = -(Σ_j ∂_j g v_j) v + ½ [vᵀ ∂_m g v]_m,
//   ∂a/∂q_l = g⁻¹ (∂r/∂q_l - ∂_l g a),  ∂a/∂v = g⁻¹ ∂r/∂v.
// All scratch is preallocated: this runs six times per integrator step.
bool GeodesicOde::Variational(const Eigen::VectorXd& y, Eigen::VectorXd* ydot) {
  const int n = n_;
  const auto q = y.segment(0, n);
  const auto v = y.segment(n, n);
  metric_.Evaluate(q, 2, &eval2_);
  ++ws_.metric_evaluations;
  llt_.compute(eval2_.g);
  const double rcond = llt_.info() == Eigen::Success ? CholeskyRcond(llt_) : 0.0;
  if (!(rcond >= min_rcond_)) {
    failed_rcond_ = rcond;
    failed_q_ = q;
    return false;
  }
  s_.setZero();
  for (int j = 0; j < n; ++j) {
    s_ += eval2_.dg[j] * v[j];
    dgv_.col(j).noalias() = eval2_.dg[j] * v;  // column j: ∂_j g v
  }
  r_.noalias() = -s_ * v;
  for (int m = 0; m < n; ++m) r_[m] += 0.5 * v.dot(dgv_.col(m));
  a_ = llt_.solve(r_);
  for (int l = 0; l < n; ++l) {
    auto col = drq_.col(l);
    col.noalias() = -eval2_.dg[l] * a_;
    for (int j = 0; j < n; ++j) col.noalias() -= (eval2_.d2g[l * n + j] * v) * v[j];
    for (int m = 0; m < n; ++m) {
      tmp_.noalias() = eval2_.d2g[l * n + m] * v;
      col[m] += 0.5 * v.dot(tmp_);
    }
    // ∂r/∂v_l = -∂_l g v - S e_l + [(∂_m g v)_l]_m
    drv_.col(l) = -dgv_.col(l) - s_.col(l) + dgv_.row(l).transpose();
  }
  aq_ = llt_.solve(drq_);
  av_ = llt_.solve(drv_);
  ydot->resize(y.size());
  ydot->segment(0, n) = v;
  ydot->segment(n, n) = a_;
  const Eigen::Map<const Eigen::MatrixXd> phi_q(y.data() + 2 * n, n, n);
  const Eigen::Map<const Eigen::MatrixXd> phi_v(y.data() + 2 * n + n * n, n, n);
  Eigen::Map<Eigen::MatrixXd>(ydot->data() + 2 * n, n, n) = phi_v;
  Eigen::Map<Eigen::MatrixXd> dphi_v(ydot->data() + 2 * n + n * n, n, n);
  dphi_v.noalias() = aq_ * phi_q;
  dphi_v.noalias() += av_ * phi_v;
  return ydot->allFinite();
}

}  // namespace geodesic::internal
