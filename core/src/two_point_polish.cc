// Newton shooting polish; see two_point_polish_internal.h.

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "geodesic/integrator.h"
#include "two_point_polish_internal.h"

namespace geodesic::internal {
namespace {

// Geodesic acceleration a(q, v) and its Jacobians, from g a = r with
//   r = -(Σ_j ∂_j g v_j) v + ½ [vᵀ ∂_m g v]_m,
//   ∂a/∂q_l = g⁻¹ (∂r/∂q_l - ∂_l g a),  ∂a/∂v = g⁻¹ ∂r/∂v.
class VariationalRhs {
 public:
  explicit VariationalRhs(const Metric& metric) : metric_(metric), n_(metric.dim()) {
    eval_.Resize(n_, 2);
    s_.resize(n_, n_);
    drq_.resize(n_, n_);
    drv_.resize(n_, n_);
    dgv_.resize(n_, n_);
  }

  // y = [q, v, vec(Φq), vec(Φv)] with Φ = ∂(q, v)/∂v0 (n×n each, column-major).
  bool operator()(const Eigen::VectorXd& y, Eigen::VectorXd* ydot) {
    const int n = n_;
    const auto q = y.segment(0, n);
    const auto v = y.segment(n, n);
    metric_.Evaluate(q, 2, &eval_);
    llt_.compute(eval_.g);
    if (llt_.info() != Eigen::Success || CholeskyRcond(llt_) < 1e-13) return false;
    s_.setZero();
    for (int j = 0; j < n; ++j) {
      s_ += eval_.dg[j] * v[j];
      dgv_.col(j).noalias() = eval_.dg[j] * v;  // column j: ∂_j g v
    }
    Eigen::VectorXd r = -s_ * v;
    for (int m = 0; m < n; ++m) r[m] += 0.5 * v.dot(dgv_.col(m));
    const Eigen::VectorXd a = llt_.solve(r);
    for (int l = 0; l < n; ++l) {
      Eigen::VectorXd col = -eval_.dg[l] * a;
      for (int j = 0; j < n; ++j) col.noalias() -= eval_.d2g[l * n + j] * v * v[j];
      for (int m = 0; m < n; ++m) col[m] += 0.5 * v.dot(eval_.d2g[l * n + m] * v);
      drq_.col(l) = col;
      // ∂r/∂v_l = -∂_l g v - S e_l + [(∂_m g v)_l]_m
      drv_.col(l) = -dgv_.col(l) - s_.col(l) + dgv_.row(l).transpose();
    }
    const Eigen::MatrixXd aq = llt_.solve(drq_);
    const Eigen::MatrixXd av = llt_.solve(drv_);
    ydot->resize(y.size());
    ydot->segment(0, n) = v;
    ydot->segment(n, n) = a;
    const Eigen::Map<const Eigen::MatrixXd> phi_q(y.data() + 2 * n, n, n);
    const Eigen::Map<const Eigen::MatrixXd> phi_v(y.data() + 2 * n + n * n, n, n);
    Eigen::Map<Eigen::MatrixXd>(ydot->data() + 2 * n, n, n) = phi_v;
    Eigen::Map<Eigen::MatrixXd>(ydot->data() + 2 * n + n * n, n, n) = aq * phi_q + av * phi_v;
    return ydot->allFinite();
  }

 private:
  const Metric& metric_;
  int n_;
  MetricEval eval_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd s_, drq_, drv_, dgv_;
};

const char* Dopri5StatusReason(Dopri5Status status) {
  switch (status) {
    case Dopri5Status::kCompleted:
      return "completed";
    case Dopri5Status::kRhsFailed:
      return "the metric became singular along the geodesic";
    case Dopri5Status::kStepLimit:
      return "integrator step limit";
    case Dopri5Status::kStepUnderflow:
      return "integrator step size underflow";
    case Dopri5Status::kNonFinite:
      return "non-finite state";
    case Dopri5Status::kCancelled:
      return "cancelled";
    case Dopri5Status::kDeadline:
      return "deadline exceeded";
  }
  return "unknown";
}

}  // namespace

bool ShootWithSensitivity(const Metric& metric, const Eigen::VectorXd& q0,
                          const Eigen::VectorXd& v0, double rtol, const StopSignal* stop,
                          Eigen::VectorXd* q_end, Eigen::MatrixXd* jacobian, StopReason* stopped,
                          std::string* why, std::vector<Eigen::VectorXd>* nodes, int segments) {
  const int n = metric.dim();
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(2 * n + 2 * n * n);
  y0.segment(0, n) = q0;
  y0.segment(n, n) = v0;
  Eigen::Map<Eigen::MatrixXd>(y0.data() + 2 * n + n * n, n, n).setIdentity();
  VariationalRhs rhs(metric);
  const OdeRhs f = [&rhs](double, const Eigen::VectorXd& y, Eigen::VectorXd* ydot) {
    return rhs(y, ydot);
  };
  Dopri5Options opt;
  opt.rtol = rtol;
  opt.atol = rtol * 1e-2;
  opt.max_steps = 100'000;
  opt.stop = stop;
  StepObserver observer;
  int next = 0;
  if (nodes != nullptr && segments > 0) {
    nodes->assign(static_cast<size_t>(segments + 1), Eigen::VectorXd());
    observer = [&](const Dopri5Step& step) {
      while (next <= segments && static_cast<double>(next) / segments <= step.t1) {
        const double s = std::max(step.t0, static_cast<double>(next) / segments);
        (*nodes)[static_cast<size_t>(next)] = step.Interpolate(s).head(n);
        ++next;
      }
      return true;
    };
  }
  const Dopri5Result res = IntegrateDopri5(f, 0.0, y0, 1.0, opt, observer);
  *stopped = res.status == Dopri5Status::kCancelled  ? StopReason::kCancelled
             : res.status == Dopri5Status::kDeadline ? StopReason::kDeadline
                                                     : StopReason::kNone;
  if (res.status != Dopri5Status::kCompleted || res.t_reached < 1.0) {
    *why = std::string("shooting failed at s = ") + std::to_string(res.t_reached) + ": " +
           Dopri5StatusReason(res.status);
    return false;
  }
  *q_end = res.y.segment(0, n);
  *jacobian = Eigen::Map<const Eigen::MatrixXd>(res.y.data() + 2 * n, n, n);
  if (nodes != nullptr && segments > 0) {
    for (; next <= segments; ++next) (*nodes)[static_cast<size_t>(next)] = res.y.head(n);
    nodes->back() = res.y.head(n);
  }
  return true;
}

PolishResult PolishByShooting(const Metric& metric, const Eigen::VectorXd& q0,
                              const Eigen::VectorXd& q1, const Eigen::VectorXd& v0_guess,
                              double tolerance, int segments, const StopSignal* stop) {
  constexpr int kMaxIterations = 12;
  // The residual is measured with this integrator, so it must be well below the tolerance.
  constexpr double kTightRtol = 1e-13;
  PolishResult out;
  out.v0 = v0_guess;
  Eigen::VectorXd q_end;
  Eigen::MatrixXd jac;
  std::string why;
  if (!ShootWithSensitivity(metric, q0, out.v0, kTightRtol, stop, &q_end, &jac, &out.stop_reason,
                            &why, &out.nodes, segments)) {
    out.message = why;
    out.residual = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  Eigen::VectorXd r = q_end - q1;
  out.residual = r.lpNorm<Eigen::Infinity>();
  while (out.residual > tolerance) {
    if (out.iterations >= kMaxIterations) {
      out.message = "Newton shooting did not reach the tolerance in " +
                    std::to_string(kMaxIterations) + " iterations";
      return out;
    }
    ++out.iterations;
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(jac);
    const Eigen::VectorXd step = -lu.solve(r);
    if (!step.allFinite() || std::abs(lu.determinant()) < 1e-300) {
      out.message = "shooting Jacobian is singular (conjugate point)";
      return out;
    }
    // Damped Newton: halve the step until the residual decreases.
    bool accepted = false;
    for (double t = 1.0; t >= 1.0 / 64; t *= 0.5) {
      const Eigen::VectorXd v_try = out.v0 + t * step;
      Eigen::VectorXd q_try;
      Eigen::MatrixXd jac_try;
      std::vector<Eigen::VectorXd> nodes_try;
      StopReason stopped = StopReason::kNone;
      if (!ShootWithSensitivity(metric, q0, v_try, kTightRtol, stop, &q_try, &jac_try, &stopped,
                                &why, &nodes_try, segments)) {
        if (stopped != StopReason::kNone) {
          out.stop_reason = stopped;
          out.message = why;
          return out;
        }
        continue;
      }
      const Eigen::VectorXd r_try = q_try - q1;
      if (r_try.lpNorm<Eigen::Infinity>() < out.residual) {
        out.v0 = v_try;
        r = r_try;
        jac = jac_try;
        out.nodes.swap(nodes_try);
        out.residual = r.lpNorm<Eigen::Infinity>();
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      out.message = "Newton shooting stalled at endpoint residual " + std::to_string(out.residual);
      return out;
    }
  }
  out.succeeded = true;
  return out;
}

}  // namespace geodesic::internal
