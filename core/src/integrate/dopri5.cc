// Dormand–Prince 5(4) with FSAL, PI step-size control and Hairer's 4th-order continuous
// extension (Hairer, Nørsett, Wanner, "Solving ODEs I", II.4–II.6; coefficients as in DOPRI5).

#include "geodesic/integrator.h"

#include "integrate/adaptive_rk.h"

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

using internal::EvaluateStage;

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

// The method for the shared step loop (adaptive_rk.h), with DOPRI5's PI controller.
class Dopri5Method {
 public:
  static constexpr internal::StepSizeControl kControl = {.safety = 0.9,
                                                         .fac_min = 0.2,
                                                         .fac_max = 10.0,
                                                         .expo = 0.2 - 0.04 * 0.75,
                                                         .beta = 0.04,
                                                         .hinit_exponent = 0.2};

  Dopri5Method(const OdeRhs& f, Eigen::Index n) : f_(f), y1_(n), ytmp_(n), k1_(n), k7_(n) {}

  VectorXd& Slope() { return k1_; }
  const VectorXd& Solution() const { return y1_; }

  bool Step(double t, const VectorXd& y, double h, long* rhs_evaluations) {
    dense_.rhs_evaluations = rhs_evaluations;  // Resolve's extra stages count there too
    return TakeStages(f_, t, y, h, k1_, &k_, &y1_, &ytmp_, rhs_evaluations) &&
           EvaluateStage(f_, t + h, y1_, &k7_, rhs_evaluations);
  }

  double Error(const VectorXd& y, double h, double rtol, double atol, long components) {
    ytmp_ = h * (kE1 * k1_ + kE3 * k_.k3 + kE4 * k_.k4 + kE5 * k_.k5 + kE6 * k_.k6 + kE7 * k7_);
    return ErrorNorm(ytmp_, y, y1_, rtol, atol, components);
  }

  const Dopri5Step& Dense(double t, double t_new, const VectorXd& y) {
    const double h = t_new - t;
    dense_.f = &f_;
    dense_.t0 = t;
    dense_.t1 = t_new;
    dense_.r1 = y;
    dense_.r2 = y1_ - y;
    dense_.r3 = h * k1_ - dense_.r2;
    dense_.r4 = dense_.r2 - h * k7_ - dense_.r3;
    dense_.r5 = h * (kD1 * k1_ + kD3 * k_.k3 + kD4 * k_.k4 + kD5 * k_.k5 + kD6 * k_.k6 + kD7 * k7_);
    dense_.k1 = k1_;
    return dense_;
  }

  void Advance(VectorXd* y) {
    k1_.swap(k7_);  // FSAL
    y->swap(y1_);
  }

 private:
  const OdeRhs& f_;
  VectorXd y1_, ytmp_, k1_, k7_;
  Stages k_;
  DenseStep dense_;
};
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
  Dopri5Method method(f, y0.size());
  return internal::IntegrateAdaptive(method, f, t0, y0, t_final, options, observer);
}

}  // namespace geodesic
