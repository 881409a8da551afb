#pragma once
// Dormand–Prince 8(5,3) ("DOP853", Hairer, Nørsett, Wanner, "Solving ODEs I", II.10): an
// eighth-order explicit Runge–Kutta pair with the 5th/3rd-order error estimate and the 7th-order
// dense output, for tight tolerances. Same options, result and step observer as Dormand–Prince
// 5(4) (integrator.h): at rtol 1e-11 it takes about a third of the steps for twice the stages
// per step. The dense output costs three extra stages per step, and only for steps whose
// interpolant is asked for.

#include <Eigen/Core>

#include "geodesic/integrator.h"

namespace geodesic::internal {

/// As IntegrateDopri5 (integrator.h), with DOP853. Dopri5Step::Resolve is Interpolate here
/// (the dense output is already of the method's accuracy class).
Dopri5Result IntegrateDop853(const OdeRhs& f, double t0, const Eigen::VectorXd& y0, double t_final,
                             const Dopri5Options& options, const StepObserver& observer = {});

}  // namespace geodesic::internal
