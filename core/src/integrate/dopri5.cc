// Dormand–Prince 5(4) with FSAL, PI step-size control and Hairer's 4th-order continuous
// extension (Hairer, Nørsett, Wanner, "Solving ODEs I", II.4–II.6; coefficients as in DOPRI5).

#include "geodesic/integrator.h"

#include <algorithm>
#include <cmath>

namespace geodesic {

namespace {

using Eigen::VectorXd;

// Butcher tableau.
constexpr double kC2 = 0.2, kC3 = 0.3, kC4 = 0.8, kC5 = 8.0 / 9.0;
constexpr double kA21 = 0.2;
constexpr double kA31 = 3.0 / 40.0, kA32 = 9.0 / 40.0;
constexpr double kA41 = 44.0 / 45.0, kA42 = -56.0 / 15.0, kA43 = 32.0 / 9.0;
constexpr double kA51 = 19372.0 / 6561.0, kA52 = -25360.0 / 2187.0, kA53 = 64448.0 / 6561.0,
                 kA54 = -212.0 / 729.0;
constexpr double kA61 = 9017.0 / 3168.0, kA62 = -355.0 / 33.0, kA63 = 46732.0 / 5247.0,
                 kA64 = 49.0 / 176.0, kA65 = -5103.0 / 18656.0;
constexpr double kA71 = 35.0 / 384.0, kA73 = 500.0 / 1113.0, kA74 = 125.0 / 192.0,
                 kA75 = -2187.0 / 6784.0, kA76 = 11.0 / 84.0;
// Error estimate: 5th minus 4th order weights.
constexpr double kE1 = 71.0 / 57600.0, kE3 = -71.0 / 16695.0, kE4 = 71.0 / 1920.0,
                 kE5 = -17253.0 / 339200.0, kE6 = 22.0 / 525.0, kE7 = -1.0 / 40.0;
// Dense output.
constexpr double kD1 = -12715105075.0 / 11282082432.0, kD3 = 87487479700.0 / 32700410799.0,
                 kD4 = -10690763975.0 / 1880347072.0, kD5 = 701980252875.0 / 199316789632.0,
                 kD6 = -1453857185.0 / 822651844.0, kD7 = 69997945.0 / 29380423.0;

// PI controller (DOPRI5 defaults).
constexpr double kSafety = 0.9;
constexpr double kBeta = 0.04;
constexpr double kExpo1 = 0.2 - kBeta * 0.75;
constexpr double kFacMin = 0.2;   // h_new >= 0.2 h
constexpr double kFacMax = 10.0;  // h_new <= 10 h
// Absolute floor on the step (at t = 0, where the relative floor is 0).
constexpr double kTinyStep = 1e-300;
// Shrink factor after the right-hand side could not be evaluated at a stage.
constexpr double kRhsFailureShrink = 0.25;

// f at a stage, counted; a failed or non-finite evaluation is a failed stage.
bool EvaluateStage(const OdeRhs& f, double t, const VectorXd& y, VectorXd* out, long* counter) {
  ++*counter;
  return f(t, y, out) && out->allFinite();
}

// The stages k2..k6 of one Dormand–Prince step of size h from (t, y) with k1 = f(t, y), and the
// fifth-order solution y1 = y + h Σ b_i k_i. False when f fails at a stage. ytmp is scratch.
struct Stages {
  VectorXd k2, k3, k4, k5, k6;
};
bool TakeStages(const OdeRhs& f, double t, const VectorXd& y, double h, const VectorXd& k1,
                Stages* k, VectorXd* y1, VectorXd* ytmp, long* counter) {
  *ytmp = y + h * kA21 * k1;
  if (!EvaluateStage(f, t + kC2 * h, *ytmp, &k->k2, counter)) return false;
  *ytmp = y + h * (kA31 * k1 + kA32 * k->k2);
  if (!EvaluateStage(f, t + kC3 * h, *ytmp, &k->k3, counter)) return false;
  *ytmp = y + h * (kA41 * k1 + kA42 * k->k2 + kA43 * k->k3);
  if (!EvaluateStage(f, t + kC4 * h, *ytmp, &k->k4, counter)) return false;
  *ytmp = y + h * (kA51 * k1 + kA52 * k->k2 + kA53 * k->k3 + kA54 * k->k4);
  if (!EvaluateStage(f, t + kC5 * h, *ytmp, &k->k5, counter)) return false;
  *ytmp = y + h * (kA61 * k1 + kA62 * k->k2 + kA63 * k->k3 + kA64 * k->k4 + kA65 * k->k5);
  if (!EvaluateStage(f, t + h, *ytmp, &k->k6, counter)) return false;
  *y1 = y + h * (kA71 * k1 + kA73 * k->k3 + kA74 * k->k4 + kA75 * k->k5 + kA76 * k->k6);
  return true;
}

class DenseStep final : public Dopri5Step {
 public:
  VectorXd r1, r2, r3, r4, r5;  // Hairer's continuous extension (r1 = y(t0))
  VectorXd k1;                  // f(t0, y(t0))
  const OdeRhs* f = nullptr;
  long* rhs_evaluations = nullptr;

  VectorXd Interpolate(double t) const override {
    const double h = t1 - t0;
    const double s = h > 0 ? (t - t0) / h : 1.0;
    const double s1 = 1.0 - s;
    return r1 + s * (r2 + s1 * (r3 + s * (r4 + s1 * r5)));
  }

  VectorXd Resolve(double t) const override {
    const double h = t - t0;
    if (!(h > 0.0)) return r1;
    if (t >= t1) return r1 + r2;  // the accepted step itself
    Stages k;
    VectorXd y1, ytmp;
    if (!TakeStages(*f, t0, r1, h, k1, &k, &y1, &ytmp, rhs_evaluations)) return Interpolate(t);
    return y1;
  }
};

double ErrorNorm(const VectorXd& e, const VectorXd& y0, const VectorXd& y1, double rtol,
                 double atol, long components) {
  double sum = 0.0;
  const Eigen::Index n = components > 0 ? std::min<Eigen::Index>(components, e.size()) : e.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sk = atol + rtol * std::max(std::abs(y0[i]), std::abs(y1[i]));
    const double r = e[i] / sk;
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(std::max<Eigen::Index>(n, 1)));
}

}  // namespace

const char* Dopri5StatusDescription(Dopri5Status status) {
  switch (status) {
    case Dopri5Status::kCompleted:
      return "completed";
    case Dopri5Status::kRhsFailed:
      return "the right-hand side cannot be evaluated (the metric is singular there)";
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

Dopri5Result IntegrateDopri5(const OdeRhs& f, double t0, const Eigen::VectorXd& y0, double t_final,
                             const Dopri5Options& options, const StepObserver& observer) {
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
  const Eigen::Index n = y0.size();

  VectorXd y = y0, y1(n), ytmp(n), k1(n), k7(n), err(n);
  Stages k;
  double t = t0;
  const auto eval = [&](double tt, const VectorXd& yy, VectorXd* out) {
    return EvaluateStage(f, tt, yy, out, &result.rhs_evaluations);
  };
  if (!eval(t, y, &k1)) {
    result.status = Dopri5Status::kRhsFailed;
    return result;
  }

  // Initial step size (Hairer's heuristic, HINIT in DOPRI5).
  double h = options.h_initial;
  if (!(h > 0.0)) {
    VectorXd sk = (atol + rtol * y.cwiseAbs().array()).matrix();
    const double dnf = std::sqrt((k1.array() / sk.array()).square().mean());
    const double dny = std::sqrt((y.array() / sk.array()).square().mean());
    h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * dny / dnf;
    h = std::min(h, h_max);
    ytmp = y + h * k1;
    double der2 = 0.0;
    if (eval(t + h, ytmp, &k7)) {
      der2 = std::sqrt(((k7 - k1).array() / sk.array()).square().mean()) / h;
    }
    const double der12 = std::max(std::abs(der2), dnf);
    const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 0.2);
    h = std::min({100.0 * h, h1, h_max});
  }
  h = std::min(h, h_max);

  DenseStep dense;
  dense.f = &f;
  dense.rhs_evaluations = &result.rhs_evaluations;
  double fac_old = 1e-4;
  bool last_rejected = false;
  const double h_floor = 1e-14;  // relative to |t|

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
    const double h_min = std::max(h_floor * std::abs(t), kTinyStep);
    bool last = false;
    if (t + 1.01 * h >= t_final) {
      h = t_final - t;
      last = true;
    }

    // Stages; a failed or non-finite evaluation rejects the step with a smaller h.
    const bool ok =
        TakeStages(f, t, y, h, k1, &k, &y1, &ytmp, &result.rhs_evaluations) && eval(t + h, y1, &k7);
    if (!ok) {
      ++result.rejected;
      last_rejected = true;
      h *= kRhsFailureShrink;
      if (h < h_min) {
        result.status = Dopri5Status::kRhsFailed;
        break;
      }
      continue;
    }

    err = h * (kE1 * k1 + kE3 * k.k3 + kE4 * k.k4 + kE5 * k.k5 + kE6 * k.k6 + kE7 * k7);
    const double e = ErrorNorm(err, y, y1, rtol, atol, options.error_components);
    if (!std::isfinite(e)) {
      ++result.rejected;
      last_rejected = true;
      h *= kRhsFailureShrink;
      if (h < h_min) {
        result.status = Dopri5Status::kNonFinite;
        break;
      }
      continue;
    }

    const double fac11 = std::pow(e, kExpo1);
    if (e <= 1.0) {
      // Accepted. PI control: h_new = h · safety · err^-expo1 · err_old^beta.
      fac_old = std::max(e, 1e-4);
      double fac = fac11 / std::pow(fac_old, kBeta) / kSafety;
      fac = std::clamp(fac, 1.0 / kFacMax, 1.0 / kFacMin);
      double h_new = std::min(h / fac, h_max);
      if (last_rejected) h_new = std::min(h_new, h);
      last_rejected = false;

      const double t_new = last ? t_final : t + h;
      if (observer) {
        dense.t0 = t;
        dense.t1 = t_new;
        dense.r1 = y;
        dense.r2 = y1 - y;
        dense.r3 = h * k1 - dense.r2;
        dense.r4 = dense.r2 - h * k7 - dense.r3;
        dense.r5 = h * (kD1 * k1 + kD3 * k.k3 + kD4 * k.k4 + kD5 * k.k5 + kD6 * k.k6 + kD7 * k7);
        dense.k1 = k1;
      }
      k1.swap(k7);  // FSAL
      y.swap(y1);
      t = t_new;
      ++result.steps;
      result.t_reached = t;
      if (observer && !observer(dense)) {
        result.status = Dopri5Status::kCompleted;
        break;
      }
      if (last) {
        result.status = Dopri5Status::kCompleted;
        break;
      }
      if (h_new < h_min) {
        result.status = Dopri5Status::kStepUnderflow;
        break;
      }
      h = h_new;
    } else {
      ++result.rejected;
      h /= std::min(1.0 / kFacMin, fac11 / kSafety);
      last_rejected = true;
      if (h < h_min) {
        result.status = Dopri5Status::kStepUnderflow;
        break;
      }
    }
  }
  result.y = y;
  return result;
}

}  // namespace geodesic
