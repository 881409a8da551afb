#pragma once
// Initial-value geodesics ("shooting"): integrate q̈ = -Γ(q)(q̇, q̇) from (q0, q̇0).
//
// Integrator: Dormand–Prince 5(4) with FSAL, PI step-size control and 4th-order dense output
// (Hairer, Nørsett, Wanner, "Solving ODEs I", II.4–II.6). Samples are computed inside the
// accepted steps (see ShootingOptions::exact_samples), so sample count does not change the steps
// taken.

#include <string>
#include <vector>

#include "geodesic/metric.h"
#include "geodesic/status.h"
#include "geodesic/stop.h"
#include "geodesic/trajectory.h"

namespace geodesic {

struct ShootingOptions {
  double t_final = 1.0;  ///< integrate over [0, t_final], seconds; > 0
  Sampling sampling = Sampling::Count(101);
  double rtol = 1e-10;  ///< relative tolerance per step, in (0, 1)
  double atol = 1e-12;  ///< absolute tolerance per step, > 0
  long max_steps = 1'000'000;
  /// How samples between steps are computed. true: one Dormand–Prince step from the start of
  /// the enclosing step to the sample time (as accurate as the steps; 5 extra metric
  /// evaluations per sample). false: the 4th-order dense output only (cheaper, local error
  /// O(h⁵): about 10× the step error at rtol 1e-10). Neither changes the steps taken.
  bool exact_samples = true;
  /// Stop with kSingularity when the reciprocal condition number of g drops below this.
  double min_rcond = 1e-10;
  const StopSignal* stop = nullptr;  ///< optional; checked once per step

  /// Names the offending field, e.g. "options.rtol".
  Status Validate() const;
};

enum class ShootingOutcome {
  kCompleted,    ///< reached t_final
  kSingularity,  ///< the metric became singular (e.g. workspace boundary); stopped before
  kStepLimit,    ///< max_steps reached
  kCancelled,
  kDeadline,
  kNumericalFailure,  ///< step size underflow or non-finite state
};
const char* ShootingOutcomeName(ShootingOutcome outcome);

struct ShootingResult {
  ShootingOutcome outcome = ShootingOutcome::kNumericalFailure;
  std::string message;          ///< why it stopped, when not kCompleted
  double t_reached = 0.0;       ///< last time with a trusted state (== t_final when completed)
  std::vector<Sample> samples;  ///< at the requested times up to t_reached
  long steps = 0;               ///< accepted steps
  long rejected_steps = 0;
  long metric_evaluations = 0;
  double seconds = 0.0;  ///< wall time of the solve
};

/// Validates input (sizes, finiteness, options, positive definiteness at q0) and returns an
/// error Status for bad input; otherwise integrates and reports how it ended in the result.
StatusOr<ShootingResult> Shoot(const Metric& metric, const VectorRef& q0, const VectorRef& qd0,
                               const ShootingOptions& options);

}  // namespace geodesic
