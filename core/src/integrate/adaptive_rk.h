#pragma once
// The error-controlled step loop shared by the embedded Runge–Kutta pairs (Dormand–Prince 5(4)
// and DOP853): Hairer's initial step (HINIT), the accept/reject decision with his step-size
// controller (PI when beta > 0), the last step onto t_final, the stop signal and the step limit,
// and the diagnosis of a step that collapses (Hairer, Nørsett, Wanner, "Solving ODEs I", II.4).
//
// A method supplies its stages, its error estimate and its dense output:
//
//   struct Method {
//     static constexpr StepSizeControl kControl;
//     // k1 = f(t, y) (first same as last: kept between steps).
//     Eigen::VectorXd& Slope();
//     // The stages of a step of size h from (t, y), the solution Solution() at t + h and the
//     // slope there. False when f fails or is not finite at a stage.
//     bool Step(double t, const Eigen::VectorXd& y, double h, long* rhs_evaluations);
//     const Eigen::VectorXd& Solution() const;
//     // The scaled error norm of the last Step (<= 1: accept).
//     double Error(const Eigen::VectorXd& y, double h, double rtol, double atol, long components);
//     // The accepted step [t, t_new] from y, valid until Advance.
//     const Dopri5Step& Dense(double t, double t_new, const Eigen::VectorXd& y);
//     // y <- Solution(), and the slope at the end becomes Slope() (FSAL).
//     void Advance(Eigen::VectorXd* y);
//   };

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "geodesic/integrator.h"

namespace geodesic::internal {

struct StepSizeControl {
  double safety;          ///< h_new = h · fac⁻¹ with fac = err^expo / (err_old^beta · safety)
  double fac_min;         ///< h_new >= fac_min · h
  double fac_max;         ///< h_new <= fac_max · h
  double expo;            ///< 1/(order + 1) minus the PI share
  double beta;            ///< PI term (0: plain I controller)
  double hinit_exponent;  ///< 1/(order + 1) in HINIT's second guess
};

/// f at a stage, counted; a failed or non-finite evaluation is a failed stage.
inline bool EvaluateStage(const OdeRhs& f, double t, const Eigen::VectorXd& y, Eigen::VectorXd* out,
                          long* counter) {
  ++*counter;
  return f(t, y, out) && out->allFinite();
}

/// Hairer's initial step (HINIT): from the slope k1 at (t, y) and one trial evaluation of f
/// (into scratch), a step whose local error is about tolerance-sized, at most h_max.
inline double InitialStep(const OdeRhs& f, double t, const Eigen::VectorXd& y,
                          const Eigen::VectorXd& k1, double h_max, double rtol, double atol,
                          double exponent, Eigen::VectorXd* scratch, Eigen::VectorXd* probe,
                          long* counter) {
  const Eigen::VectorXd sk = (atol + rtol * y.cwiseAbs().array()).matrix();
  const double dnf = std::sqrt((k1.array() / sk.array()).square().mean());
  const double dny = std::sqrt((y.array() / sk.array()).square().mean());
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * dny / dnf;
  h = std::min(h, h_max);
  *scratch = y + h * k1;
  double der2 = 0.0;
  if (EvaluateStage(f, t + h, *scratch, probe, counter)) {
    der2 = std::sqrt(((*probe - k1).array() / sk.array()).square().mean()) / h;
  }
  const double der12 = std::max(std::abs(der2), dnf);
  const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, exponent);
  return std::min({100.0 * h, h1, h_max});
}

template <class Method>
Dopri5Result IntegrateAdaptive(Method& method, const OdeRhs& f, double t0,
                               const Eigen::VectorXd& y0, double t_final,
                               const Dopri5Options& options, const StepObserver& observer) {
  constexpr StepSizeControl c = Method::kControl;
  // Absolute floor on the step (at t = 0, where the relative floor is 0).
  constexpr double kTinyStep = 1e-300;
  // Shrink factor after the right-hand side could not be evaluated at a stage.
  constexpr double kRhsFailureShrink = 0.25;
  constexpr double kRelativeFloor = 1e-14;  // of |t|

  Dopri5Result result;
  result.t_reached = t0;
  result.y = y0;
  if (!y0.allFinite() || !std::isfinite(t0) || !std::isfinite(t_final)) {
    result.status = Dopri5Status::kNonFinite;
    return result;
  }
  const double span = t_final - t0;
  if (!(span > 0.0) || !(options.rtol > 0.0) || !(options.atol > 0.0)) {
    // Nothing can be stepped: an empty span or unusable tolerances (callers validate first).
    result.status = Dopri5Status::kStepUnderflow;
    return result;
  }
  const double rtol = options.rtol, atol = options.atol;
  const double h_max = options.h_max > 0.0 ? std::min(options.h_max, span) : span;

  Eigen::VectorXd y = y0;
  double t = t0;
  if (!EvaluateStage(f, t, y, &method.Slope(), &result.rhs_evaluations)) {
    result.status = Dopri5Status::kRhsFailed;
    return result;
  }
  double h = options.h_initial;
  if (!(h > 0.0)) {
    Eigen::VectorXd scratch, probe;
    h = InitialStep(f, t, y, method.Slope(), h_max, rtol, atol, c.hinit_exponent, &scratch, &probe,
                    &result.rhs_evaluations);
  }
  h = std::min(h, h_max);

  double fac_old = 1e-4;
  bool last_rejected = false;
  // A rejected step is retried with h_retry; below h_min the integration ends with `status`.
  const auto reject = [&](double h_retry, double h_min, Dopri5Status status) {
    ++result.rejected;
    last_rejected = true;
    h = h_retry;
    if (h >= h_min) return false;
    result.status = status;
    return true;
  };

  while (true) {
    if (options.stop != nullptr) {
      const StopReason reason = options.stop->Check();
      if (reason == StopReason::kCancelled) {
        result.status = Dopri5Status::kCancelled;
        break;
      }
      if (reason == StopReason::kDeadline) {
        result.status = Dopri5Status::kDeadline;
        break;
      }
    }
    if (result.steps >= options.max_steps) {
      result.status = Dopri5Status::kStepLimit;
      break;
    }
    // A step is too small only when t + h no longer resolves it (~45 ulp of t), not relative to
    // the span: a long span (t_final = 1e12) must not forbid the steps its dynamics need (it
    // stops at max_steps), and a singularity is approached until the step collapses at t.
    const double h_min = std::max(kRelativeFloor * std::abs(t), kTinyStep);
    bool last = false;
    if (t + 1.01 * h >= t_final) {
      h = t_final - t;
      last = true;
    }

    // A failed or non-finite evaluation rejects the step with a smaller h.
    if (!method.Step(t, y, h, &result.rhs_evaluations)) {
      if (reject(h * kRhsFailureShrink, h_min, Dopri5Status::kRhsFailed)) break;
      continue;
    }
    const double e = method.Error(y, h, rtol, atol, options.error_components);
    if (!std::isfinite(e)) {
      if (reject(h * kRhsFailureShrink, h_min, Dopri5Status::kNonFinite)) break;
      continue;
    }

    const double fac11 = std::pow(e, c.expo);
    if (e > 1.0) {
      if (reject(h / std::min(1.0 / c.fac_min, fac11 / c.safety), h_min,
                 Dopri5Status::kStepUnderflow)) {
        break;
      }
      continue;
    }
    // Accepted: h_new = h · safety · err^-expo · err_old^beta.
    fac_old = std::max(e, 1e-4);
    const double fac =
        std::clamp(fac11 / std::pow(fac_old, c.beta) / c.safety, 1.0 / c.fac_max, 1.0 / c.fac_min);
    double h_new = std::min(h / fac, h_max);
    if (last_rejected) h_new = std::min(h_new, h);
    last_rejected = false;

    const double t_new = last ? t_final : t + h;
    ++result.steps;
    result.t_reached = t_new;
    const bool go_on = !observer || observer(method.Dense(t, t_new, y));
    method.Advance(&y);
    t = t_new;
    if (!go_on || last) {
      result.status = Dopri5Status::kCompleted;
      break;
    }
    if (h_new < h_min) {
      result.status = Dopri5Status::kStepUnderflow;
      break;
    }
    h = h_new;
  }
  result.y = y;
  return result;
}

}  // namespace geodesic::internal
