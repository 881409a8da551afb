#pragma once
// Test shorthand: a solver call stated in one flat struct, as the cases in these tests read best,
// mapped onto core's API (problem, settings and control apart). Only for tests.

#include <optional>
#include <vector>

#include "geodesic/shooting.h"
#include "geodesic/two_point.h"

namespace geodesic::testing {

struct ShootArgs {
  double t_final = 1.0;
  Sampling sampling = Sampling::Count(101);
  double rtol = 1e-10;
  double atol = 1e-12;
  long max_steps = 1'000'000;
  bool exact_samples = true;
  double min_rcond = 1e-10;
  const StopSignal* stop = nullptr;
};

inline StatusOr<ShootingResult> Shoot(const Metric& metric, const VectorRef& q0,
                                      const VectorRef& qd0, const ShootArgs& a) {
  ShootingProblem problem{q0, qd0, a.t_final, a.sampling};
  ShootingSettings settings;
  settings.rtol = a.rtol;
  settings.atol = a.atol;
  settings.max_steps = a.max_steps;
  settings.exact_samples = a.exact_samples;
  settings.min_rcond = a.min_rcond;
  return geodesic::Shoot(metric, problem, settings, a.stop);
}

struct SolveArgs {
  int nodes = 64;
  JointLimits limits;  ///< none when empty (plain, not optional: GCC 12 misreads optional copies)
  std::vector<ViaPoint> vias;
  std::vector<VectorXd> initial_guess;
  double tolerance = 1e-10;
  int max_iterations = 200;
  bool polish = true;
  double polish_tolerance = 1e-10;
  bool try_wraparound = true;
  TwoPointMethod method = TwoPointMethod::kAuto;
  TwoPointSearch search = TwoPointSettings{}.search;
  const StopSignal* stop = nullptr;
  /// No samples unless asked for: most tests look at the nodes.
  std::optional<Sampling> sampling;
  TimeScaling time_scaling = TimeScaling::Duration(1.0);

  TwoPointProblem Problem(const VectorRef& q0, const VectorRef& q1) const {
    TwoPointProblem p;
    p.q0 = q0;
    p.q1 = q1;
    p.nodes = nodes;
    if (limits.lower.size() > 0) p.limits = limits;
    p.vias = vias;
    p.initial_guess = initial_guess;
    p.sampling = sampling;
    p.time_scaling = time_scaling;
    return p;
  }
  TwoPointSettings Settings() const {
    TwoPointSettings s;
    s.tolerance = tolerance;
    s.max_iterations = max_iterations;
    s.polish = polish;
    s.polish_tolerance = polish_tolerance;
    s.try_wraparound = try_wraparound;
    s.method = method;
    s.search = search;
    return s;
  }
};

inline StatusOr<TwoPointResult> SolveTwoPoint(const Metric& metric, const VectorRef& q0,
                                              const VectorRef& q1, const SolveArgs& a,
                                              const ProgressCallback& progress = {}) {
  return geodesic::SolveTwoPoint(metric, a.Problem(q0, q1), a.Settings(),
                                 SolveControl{a.stop, progress});
}

}  // namespace geodesic::testing
