#pragma once
// The analytic test problem and fixed-step options shared by the integrator tests.

#include <Eigen/Core>
#include <cmath>

#include "geodesic/integrator.h"

namespace geodesic::testing {

// Harmonic oscillator x'' = −x as y = (x, v): exact y(t) = (cos t, −sin t) from (1, 0).
inline bool Oscillator(double, const Eigen::VectorXd& y, Eigen::VectorXd* ydot) {
  ydot->resize(2);
  (*ydot)[0] = y[1];
  (*ydot)[1] = -y[0];
  return true;
}
inline Eigen::VectorXd OscillatorExact(double t) {
  return (Eigen::VectorXd(2) << std::cos(t), -std::sin(t)).finished();
}
inline const Eigen::VectorXd kY0 = (Eigen::VectorXd(2) << 1.0, 0.0).finished();

// Fixed steps: the controller is neutralised by huge tolerances and h_initial = h_max = h.
inline Dopri5Options FixedStep(double h) {
  Dopri5Options o;
  o.rtol = 1e6;
  o.atol = 1e6;
  o.h_initial = h;
  o.h_max = h;
  return o;
}

}  // namespace geodesic::testing
