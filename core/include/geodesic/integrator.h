#pragma once
// Dormand–Prince 5(4) for a general first-order system y' = f(t, y), with error control and
// dense output. Shooting and the two-point solver's Newton polish (state + variational
// equations) are both built on it.

#include <functional>
#include <string>

#include <Eigen/Core>

#include "geodesic/stop.h"

namespace geodesic {

struct Dopri5Options {
  double rtol = 1e-10;
  double atol = 1e-12;
  double h_initial = 0.0;  ///< 0: chosen automatically (Hairer's heuristic)
  double h_max = 0.0;      ///< 0: t_final - t0
  long max_steps = 1'000'000;
  const StopSignal* stop = nullptr;
  /// Only the first error_components components of y enter the error norm (0: all). For
  /// systems carrying sensitivities alongside the state (variational equations), whose accuracy
  /// follows the state's.
  long error_components = 0;
};

enum class Dopri5Status {
  kCompleted,
  kRhsFailed,  ///< f returned false (e.g. singular metric); state at t_reached is trusted
  kStepLimit,
  kStepUnderflow,  ///< step size fell below 1e-14·|t|
  kNonFinite,
  kCancelled,
  kDeadline,
};

/// What a status means, for messages: "integrator step size underflow", ...
const char* Dopri5StatusDescription(Dopri5Status status);

/// Right-hand side: computes ydot = f(t, y); returns false if f cannot be evaluated at y.
using OdeRhs = std::function<bool(double t, const Eigen::VectorXd& y, Eigen::VectorXd* ydot)>;

/// Called after each accepted step [t0, t1] with a dense-output interpolant valid on it.
/// Return false to stop integration early (reported as kCompleted at t1).
class Dopri5Step {
 public:
  double t0, t1;
  /// y(t) for t in [t0, t1] from the 4th-order continuous extension (local error O(h⁵); no
  /// right-hand side evaluations).
  virtual Eigen::VectorXd Interpolate(double t) const = 0;
  /// y(t) for t in [t0, t1] by one Dormand–Prince step of size t − t0 from the step's start:
  /// as accurate as an accepted step (local error O(h⁶)), for 5 right-hand side evaluations
  /// (counted in Dopri5Result::rhs_evaluations). Falls back to Interpolate(t) if f fails.
  virtual Eigen::VectorXd Resolve(double t) const { return Interpolate(t); }
  virtual ~Dopri5Step() = default;
};
using StepObserver = std::function<bool(const Dopri5Step& step)>;

struct Dopri5Result {
  Dopri5Status status = Dopri5Status::kCompleted;
  double t_reached = 0.0;  ///< end of the last accepted step
  Eigen::VectorXd y;       ///< state at t_reached
  long steps = 0, rejected = 0, rhs_evaluations = 0;
};

/// Integrates from (t0, y0) to t_final (> t0). observer may be empty.
/// Input that allows no step (t_final <= t0, rtol or atol not > 0) returns kStepUnderflow with
/// no step taken; non-finite y0, t0 or t_final return kNonFinite. A step whose stages cannot be
/// evaluated (f false or non-finite) is retried with h/4 and reported when h gets too small.
Dopri5Result IntegrateDopri5(const OdeRhs& f, double t0, const Eigen::VectorXd& y0, double t_final,
                             const Dopri5Options& options, const StepObserver& observer = {});

}  // namespace geodesic
