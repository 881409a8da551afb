// The Lagrange-multiplier (inertia-weighted pseudo-inverse) baseline of a redundant arm (paper
// Fig. 9b): q' = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁻¹ v with v = x(q1) − x(q0), integrated over s in [0, 1] together
// with its length and energy under the metric asked for.

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include <Eigen/Cholesky>

#include "common/format.h"
#include "geodesic/baseline.h"
#include "geodesic/robot.h"
#include "geodesic/trajectory.h"
#include "integrate/dop853.h"

namespace geodesic {

using internal::FormatDouble;
using internal::FormatPoint;

namespace {

// The pseudo-inverse joint rate with its scratch. Not shared between threads.
class PinvRate {
 public:
  PinvRate(const Robot& robot, double min_rcond) : robot_(robot), min_rcond_(min_rcond) {
    m_.Resize(robot.dof(), 0);
  }

  // q' = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁻¹ v at q; false (with reason()) where M or J M⁻¹ Jᵀ is singular.
  bool Compute(const VectorXd& q, const VectorXd& v, VectorXd* qd) {
    robot_.EndEffectorJacobian(q, &jv_, &jw_);
    const MatrixXd j = jv_.topRows(robot_.task_dim());
    robot_.WeightedMetric(q, MetricWeights{0.0, 0.0, 1.0}, 0, &m_);
    llt_m_.compute(m_.g);
    if (llt_m_.info() != Eigen::Success || !(CholeskyRcond(llt_m_) >= min_rcond_)) {
      rcond_ = 0.0;
      reason_ = "the inertia matrix M is singular at q = " + FormatPoint(q);
      return false;
    }
    const MatrixXd minv_jt = llt_m_.solve(j.transpose());
    llt_a_.compute(j * minv_jt);
    rcond_ = llt_a_.info() == Eigen::Success ? CholeskyRcond(llt_a_) : 0.0;
    if (!(rcond_ >= min_rcond_)) {
      reason_ = "J M⁻¹ Jᵀ is singular at q = " + FormatPoint(q) + " (rcond " +
                FormatDouble(rcond_, 3) + " < " + FormatDouble(min_rcond_, 3) +
                "): a kinematic singularity";
      return false;
    }
    *qd = minv_jt * llt_a_.solve(v);
    return qd->allFinite();
  }

  int task_dim() const { return robot_.task_dim(); }
  double rcond() const { return rcond_; }  ///< of J M⁻¹ Jᵀ at the last Compute()
  const std::string& reason() const { return reason_; }

 private:
  const Robot& robot_;
  double min_rcond_;
  MetricEval m_;
  Eigen::Matrix3Xd jv_, jw_;
  Eigen::LLT<MatrixXd> llt_m_, llt_a_;
  double rcond_ = 0.0;
  std::string reason_;
};

// The right-hand side on y = (q, length, energy). One per call (not shared between threads).
class PinvRhs {
 public:
  PinvRhs(const Metric& metric, const Robot& robot, const VectorXd& v, double min_rcond)
      : metric_(metric), rate_(robot, min_rcond), v_(v) {
    g_.Resize(metric.dim(), 0);
  }

  bool operator()(double /*s*/, const VectorXd& y, VectorXd* ydot) {
    const int n = metric_.dim();
    const VectorXd q = y.head(n);
    VectorXd qd(n);
    if (!rate_.Compute(q, v_, &qd)) return false;
    metric_.Evaluate(q, 0, &g_);
    const double speed_sq = std::max(0.0, qd.dot(g_.g * qd));
    ydot->resize(n + 2);
    ydot->head(n) = qd;
    (*ydot)[n] = std::sqrt(speed_sq);
    (*ydot)[n + 1] = 0.5 * speed_sq;
    return ydot->allFinite();
  }

  PinvRate& rate() { return rate_; }

 private:
  const Metric& metric_;
  PinvRate rate_;
  VectorXd v_;
  MetricEval g_;
};

Status ValidateOptions(const PinvBaselineOptions& o) {
  if (o.samples < 2 || o.samples > Sampling::kMaxSamples) {
    return InvalidArgumentError("samples", "must be in [2, " +
                                               std::to_string(Sampling::kMaxSamples) + "], got " +
                                               std::to_string(o.samples));
  }
  if (!(o.rtol > 0.0 && o.atol > 0.0 && o.min_rcond > 0.0 && o.max_steps > 0)) {
    return InvalidArgumentError("options", "rtol, atol, min_rcond and max_steps must be > 0");
  }
  return Status();
}

// How the integration ended, in the baseline's terms. `rate` is evaluated at the last trusted
// state: steps collapsing where J M⁻¹ Jᵀ is nearly singular are the singularity's doing.
void SetOutcome(const Dopri5Result& r, int n, double collapse_rcond, PinvRate* rate,
                PinvBaselineResult* out) {
  const std::string at = " at s = " + FormatDouble(r.t_reached);
  switch (r.status) {
    case Dopri5Status::kCompleted:
      out->outcome = PinvBaselineOutcome::kCompleted;
      return;
    case Dopri5Status::kStepLimit:
      out->outcome = PinvBaselineOutcome::kStepLimit;
      out->message = "reached the integrator's step cap" + at;
      return;
    case Dopri5Status::kCancelled:
    case Dopri5Status::kDeadline:
      out->outcome = PinvBaselineOutcome::kStopped;
      out->message = Dopri5StatusDescription(r.status) + at;
      return;
    default:
      break;
  }
  const std::string reason = rate->reason();
  VectorXd qd;
  rate->Compute(r.y.head(n), VectorXd::Zero(rate->task_dim()), &qd);
  if (!reason.empty() || rate->rcond() < collapse_rcond) {
    out->outcome = PinvBaselineOutcome::kSingular;
    out->message = "J M⁻¹ Jᵀ is nearly singular (rcond " + FormatDouble(rate->rcond(), 3) +
                   ") at q = " + FormatPoint(r.y.head(n)) +
                   ": the line runs into a kinematic singularity; stopped" + at;
  } else {
    out->outcome = PinvBaselineOutcome::kNumericalFailure;
    out->message = Dopri5StatusDescription(r.status) + at;
  }
}

}  // namespace

const char* PinvBaselineOutcomeName(PinvBaselineOutcome outcome) {
  switch (outcome) {
    case PinvBaselineOutcome::kCompleted:
      return "COMPLETED";
    case PinvBaselineOutcome::kSingular:
      return "SINGULAR";
    case PinvBaselineOutcome::kStepLimit:
      return "STEP_LIMIT";
    case PinvBaselineOutcome::kStopped:
      return "STOPPED";
    case PinvBaselineOutcome::kNumericalFailure:
      return "NUMERICAL_FAILURE";
  }
  return "UNKNOWN";
}

Status CheckPinvBaseline(const Metric& metric, const std::string& field) {
  const Robot* robot = metric.robot();
  if (robot == nullptr) {
    return InvalidArgumentError(
        field, "the pseudo-inverse baseline needs a robot (" + metric.Describe() + " has none)");
  }
  if (robot->dof() < robot->task_dim()) {
    return InvalidArgumentError(
        field,
        "the pseudo-inverse baseline needs at least as many joints as end-effector "
        "coordinates: " +
            robot->name() + " has " + std::to_string(robot->dof()) + " joints for " +
            std::to_string(robot->task_dim()) + " coordinates");
  }
  return Status();
}

StatusOr<PinvBaselineResult> PinvBaseline(const Metric& metric, const VectorRef& q0,
                                          const VectorRef& q1, const PinvBaselineOptions& options) {
  GEODESIC_RETURN_IF_ERROR(CheckPinvBaseline(metric));
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q0, "q0"));
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q1, "q1"));
  GEODESIC_RETURN_IF_ERROR(ValidateOptions(options));
  const Robot* robot_ptr = metric.robot();
  if (robot_ptr == nullptr) return InternalError("CheckPinvBaseline passed without a robot");
  const Robot& robot = *robot_ptr;
  const int n = metric.dim();
  const int k = robot.task_dim();
  const Eigen::Vector3d x0 = robot.EndEffectorPosition(q0);
  const Eigen::Vector3d dx = robot.EndEffectorPosition(q1) - x0;
  PinvRhs rhs(metric, robot, dx.head(k), options.min_rcond);

  PinvBaselineResult out;
  const auto add_sample = [&](double s, const VectorXd& y) {
    out.path.emplace_back(y.head(n));
    out.ee_path.push_back(robot.EndEffectorPosition(out.path.back()));
    out.max_line_error = std::max(out.max_line_error, (out.ee_path.back() - x0 - s * dx).norm());
  };
  VectorXd y0(n + 2);
  y0 << q0, 0.0, 0.0;
  VectorXd ydot;
  if (!rhs(0.0, y0, &ydot)) {
    out.outcome = PinvBaselineOutcome::kSingular;
    out.message =
        (rhs.rate().reason().empty() ? "the joint rate is not finite" : rhs.rate().reason()) +
        " at the start s = 0 (e.g. an outstretched arm cannot move its end effector "
        "inwards at a finite joint rate)";
    add_sample(0.0, y0);
    return out;
  }

  const int last = options.samples - 1;
  int next = 1;  // the next sample index
  add_sample(0.0, y0);
  const StepObserver observer = [&](const Dopri5Step& step) {
    for (; next < last && static_cast<double>(next) / last <= step.t1; ++next) {
      const double s = static_cast<double>(next) / last;
      add_sample(s, step.Interpolate(s));
    }
    return true;
  };
  Dopri5Options dop;
  dop.rtol = options.rtol;
  dop.atol = options.atol;
  dop.max_steps = options.max_steps;
  dop.stop = options.stop;
  const Dopri5Result r = internal::IntegrateDop853(std::ref(rhs), 0.0, y0, 1.0, dop, observer);
  out.steps = r.steps;
  out.s_reached = r.t_reached;
  out.length = r.y[n];
  out.energy = r.y[n + 1];
  // As in shooting: steps collapsing this close to a singular J M⁻¹ Jᵀ are its doing.
  SetOutcome(r, n, options.min_rcond * 1e6, &rhs.rate(), &out);
  if (out.outcome == PinvBaselineOutcome::kCompleted) {
    add_sample(1.0, r.y);
    out.end_distance = (out.path.back() - q1).norm();
  }
  return out;
}

StatusOr<VectorXd> PinvJointRate(const Robot& robot, const VectorRef& q, const VectorRef& xdot,
                                 double min_rcond) {
  if (robot.dof() < robot.task_dim()) {
    return InvalidArgumentError("q", "needs dof >= task_dim");
  }
  GEODESIC_RETURN_IF_ERROR(ValidateCoordinates(q, robot.dof(), "q"));
  GEODESIC_RETURN_IF_ERROR(ValidateFiniteVector(xdot, robot.task_dim(), "xdot"));
  PinvRate rate(robot, min_rcond);
  VectorXd qd;
  if (!rate.Compute(q, xdot, &qd)) return FailedPreconditionError("q", rate.reason());
  return qd;
}

PinvBaselineResult PinvBaselineOrFailure(const Metric& metric, const VectorRef& q0,
                                         const VectorRef& q1, const PinvBaselineOptions& options) {
  StatusOr<PinvBaselineResult> result = PinvBaseline(metric, q0, q1, options);
  if (result.ok()) return std::move(result).value();
  PinvBaselineResult failed;
  failed.message = result.status().ToString();
  return failed;
}

}  // namespace geodesic
