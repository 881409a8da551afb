// Newton shooting polish; see two_point_polish_internal.h.

#include "two_point/polish.h"

#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "common/format.h"
#include "geodesic/integrator.h"
#include "integrate/dop853.h"
#include "integrate/geodesic_ode.h"

namespace geodesic::internal {

ShotResult ShootGeodesic(const Metric& metric, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                         double rtol, bool with_jacobian, const StopSignal* stop, int segments) {
  const int n = metric.dim();
  ShotResult shot;
  // The same singularity cut-off as the re-shot that samples the answer (SampleTwoPoint), so
  // that a geodesic the polish accepts can always be sampled.
  GeodesicOde ode(metric, kGeodesicMinRcond, with_jacobian);
  const Eigen::VectorXd y0 = ode.InitialState(q0, v0);
  Dopri5Options opt;
  opt.rtol = rtol;
  opt.atol = rtol * 1e-2;
  // A geodesic worth polishing takes tens to hundreds of steps over s in [0, 1]; a trial v0 that
  // needs thousands runs into a near-singular region, and Newton gives up on it.
  opt.max_steps = 5'000;
  opt.stop = stop;
  // The Jacobian only steers Newton: its accuracy follows the geodesic's, which alone is
  // error-controlled.
  if (with_jacobian) opt.error_components = 2 * n;
  StepObserver observer;
  int next = 0;
  if (segments > 0) {
    shot.nodes.assign(static_cast<size_t>(segments + 1), Eigen::VectorXd());
    observer = [&](const Dopri5Step& step) {
      while (next <= segments && static_cast<double>(next) / segments <= step.t1) {
        const double s = std::max(step.t0, static_cast<double>(next) / segments);
        shot.nodes[static_cast<size_t>(next)] = step.Interpolate(s).head(n);
        ++next;
      }
      return true;
    };
  }
  // DOP853: at the verification shots' rtol 1e-11 it needs a fifth of Dormand–Prince 5(4)'s
  // steps and half its right-hand side evaluations; at the Jacobian's 1e-7 about as many
  // evaluations in fewer steps.
  const Dopri5Result res = IntegrateDop853(ode.AsRhs(), 0.0, y0, 1.0, opt, observer);
  shot.stopped = res.status == Dopri5Status::kCancelled  ? StopReason::kCancelled
                 : res.status == Dopri5Status::kDeadline ? StopReason::kDeadline
                                                         : StopReason::kNone;
  if (res.status != Dopri5Status::kCompleted || res.t_reached < 1.0) {
    shot.why = "shooting failed at s = " + FormatDouble(res.t_reached) + ": " +
               Dopri5StatusDescription(res.status);
    return shot;
  }
  shot.ok = true;
  shot.q_end = res.y.segment(0, n);
  if (with_jacobian) shot.jacobian = Eigen::Map<const Eigen::MatrixXd>(res.y.data() + 2 * n, n, n);
  if (segments > 0) {
    for (; next <= segments; ++next) shot.nodes[static_cast<size_t>(next)] = shot.q_end;
    shot.nodes.back() = shot.q_end;
  }
  return shot;
}

// Newton's method on R(v0) = q(1; v0) - q1 with two integration accuracies: the Jacobian (and,
// far from the answer, the residual) from the variational equations at a loose tolerance, and
// the residual near the answer from the geodesic alone at a tight one. The Jacobian only steers
// the step; the residual decides convergence, so only it needs full accuracy.
PolishResult PolishByShooting(const Metric& metric, const Eigen::VectorXd& q0,
                              const Eigen::VectorXd& q1, const Eigen::VectorXd& v0_guess,
                              double tolerance, int segments, const StopSignal* stop,
                              int max_iterations) {
  constexpr int kMaxSlowSteps = 3;
  constexpr double kLooseRtol = 1e-7;
  constexpr double kTightRtol = 1e-11;
  // Below this loose residual, its integration error matters: measure it tightly.
  constexpr double kVerifyBelow = 1e-6;
  // Below this residual the Jacobian at the current v0 is within ~this (relative) of the one at
  // the answer, so Newton with it contracts by about that factor per step: keep it, and measure
  // the residual with the tight shot alone. A step that contracts less refreshes it.
  constexpr double kReuseJacobianBelow = 1e-2;
  constexpr double kGoodContraction = 1e-2;
  PolishResult out;
  out.v0 = v0_guess;
  out.residual = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd jac;
  bool jac_fresh_enough = false;
  int slow_steps = 0;
  double previous = std::numeric_limits<double>::infinity();
  Eigen::VectorXd v_previous = out.v0, step_previous;
  for (int it = 0;; ++it) {
    Eigen::VectorXd r;
    bool ok = true;
    std::string why;
    if (!jac_fresh_enough) {
      ShotResult var = ShootGeodesic(metric, q0, out.v0, kLooseRtol, true, stop, 0);
      if (var.stopped != StopReason::kNone) {
        out.stop_reason = var.stopped;
        out.message = var.why;
        return out;
      }
      ok = var.ok;
      why = var.why;
      if (ok) {
        jac = var.jacobian;
        r = var.q_end - q1;
      }
    }
    if (ok && (jac_fresh_enough || r.lpNorm<Eigen::Infinity>() < kVerifyBelow)) {
      ShotResult tight = ShootGeodesic(metric, q0, out.v0, kTightRtol, false, stop, segments);
      if (tight.stopped != StopReason::kNone) {
        out.stop_reason = tight.stopped;
        out.message = tight.why;
        return out;
      }
      ok = tight.ok;
      why = tight.why;
      if (ok) {
        r = tight.q_end - q1;
        const double norm = r.lpNorm<Eigen::Infinity>();
        if (norm <= tolerance) {
          out.residual = norm;
          out.nodes = std::move(tight.nodes);
          out.succeeded = true;
          return out;
        }
      }
    }
    const double norm = ok ? r.lpNorm<Eigen::Infinity>() : std::numeric_limits<double>::infinity();
    if (ok && norm < previous) {
      out.residual = norm;
      // From a good guess Newton at least halves the residual per step. When it repeatedly does
      // not, the guess is not in its basin (the discrete path hugs a bound the exact geodesic
      // would cross, say): stop early instead of spending the iteration budget.
      if (norm > 0.5 * previous && !jac_fresh_enough && ++slow_steps >= kMaxSlowSteps) {
        out.message = "Newton shooting is not converging (endpoint residual " + FormatDouble(norm) +
                      " after " + std::to_string(out.iterations) + " iterations)";
        return out;
      }
    } else if (it > 0 && step_previous.size() > 0 && step_previous.norm() > 1e-14) {
      // The last step made things worse (or left the metric's domain): halve it.
      step_previous *= 0.5;
      out.v0 = v_previous + step_previous;
      jac_fresh_enough = false;
      if (step_previous.norm() > 1e-6 * (1.0 + v_previous.norm())) continue;
      out.message = "Newton shooting stalled at endpoint residual " + FormatDouble(previous);
      out.v0 = v_previous;
      return out;
    } else {
      out.message = ok ? "Newton shooting did not reduce the residual" : why;
      return out;
    }
    if (out.iterations >= max_iterations) {
      out.message = "Newton shooting did not reach the tolerance in " +
                    std::to_string(max_iterations) + " iterations (residual " + FormatDouble(norm) +
                    ")";
      return out;
    }
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(jac);
    const Eigen::VectorXd step = -lu.solve(r);
    if (!step.allFinite() || !(std::abs(lu.determinant()) > 1e-300)) {
      out.message = "shooting Jacobian is singular (conjugate point)";
      return out;
    }
    // Near the answer the Jacobian changes by far less than it could matter: keep it, as long as
    // the last step contracted the residual well.
    jac_fresh_enough = norm < kReuseJacobianBelow && norm <= kGoodContraction * previous;
    ++out.iterations;
    previous = norm;
    v_previous = out.v0;
    step_previous = step;
    out.v0 += step;
  }
}

}  // namespace geodesic::internal
