#pragma once
// Initial-value geodesics ("shooting"): integrate q̈ = -Γ(q)(q̇, q̇) from (q0, q̇0).
//
// Integrator: Dormand–Prince 5(4) with FSAL, PI step-size control and 4th-order dense output
// (Hairer, Nørsett, Wanner, "Solving ODEs I", II.4–II.6). Samples are computed inside the
// accepted steps (see ShootingSettings::exact_samples), so sample count does not change the steps
// taken.
//
// Fields in error Statuses are named as the service's ShootRequest names them ("q0[1]",
// "t_final", "rtol", "sampling.count").

#include <optional>
#include <string>
#include <vector>

#include "geodesic/baseline.h"
#include "geodesic/metric.h"
#include "geodesic/status.h"
#include "geodesic/stop.h"
#include "geodesic/time_law.h"
#include "geodesic/trajectory.h"

namespace geodesic {

/// What to integrate: the start state, the span and where to sample it.
struct ShootingProblem {
  VectorXd q0;           ///< start configuration, dim n, finite; g must be definite here
  VectorXd qd0;          ///< start velocity, dim n, finite
  double t_final = 1.0;  ///< integrate over [0, t_final], seconds; > 0
  Sampling sampling = Sampling::Count(101);
  /// Samples of the joint-interpolation baseline to return (ShootingResult::baseline); 0: none.
  int baseline_samples = 0;
  /// Samples of the pseudo-inverse baseline to return (ShootingResult::pinv_baseline), from q0
  /// towards the last sample; 0: none. Needs CheckPinvBaseline(metric) (baseline.h).
  int pinv_baseline_samples = 0;
  /// Unset: samples in the geodesic's own time over [0, t_final]. Set: the path the geodesic
  /// traces over [0, t_final] retimed by this law, sampled over the new span (time_law.h).
  std::optional<TimeScaling> time_scaling = std::nullopt;
};

/// How to integrate.
struct ShootingSettings {
  double rtol = 1e-10;  ///< relative tolerance per step, in [1e-14, 1)
  double atol = 1e-12;  ///< absolute tolerance per step, > 0
  long max_steps = 1'000'000;
  /// How samples between steps are computed. true: one Dormand–Prince step from the start of
  /// the enclosing step to the sample time (as accurate as the steps; 5 extra metric
  /// evaluations per sample). false: the 4th-order dense output only (cheaper, local error
  /// O(h⁵): about 10× the step error at rtol 1e-10). Neither changes the steps taken.
  bool exact_samples = true;
  /// Stop with kSingularity when the reciprocal condition number of g drops below this.
  double min_rcond = 1e-10;

  /// Names the offending field: "rtol", "atol", "max_steps", "min_rcond".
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
  /// With baseline_samples > 0, the paper's comparison: joint interpolation from q0 to the last
  /// sample, under the same metric (with end-effector positions when the metric has a robot).
  /// Empty path when not asked for or when it cannot be evaluated (a singular point on the
  /// chord).
  BaselineResult baseline;
  /// With pinv_baseline_samples > 0 (and at least two samples): the Lagrange-multiplier
  /// comparison (paper Fig. 9b) from q0 towards the last sample.
  std::optional<PinvBaselineResult> pinv_baseline;
  /// With problem.time_scaling: what the time law did (law empty otherwise, or when the shot did
  /// not complete: then the samples keep the geodesic's own time and message says so).
  TimeLawReport time_law;
};

/// A validated initial-value problem, ready to integrate. Immutable; Run() is const and
/// thread-safe. Holds a reference to the metric, which must outlive it.
class ShootingSolver {
 public:
  /// Validates the problem and the settings (sizes, finiteness, span, sampling, tolerances,
  /// positive definiteness at q0) and returns an error Status for bad input.
  static StatusOr<ShootingSolver> Create(const Metric& metric, ShootingProblem problem,
                                         ShootingSettings settings = {});

  /// Integrates and reports how it ended in the result (never an error). `stop` is checked once
  /// per step and may be null.
  ShootingResult Run(const StopSignal* stop = nullptr) const;

  const ShootingProblem& problem() const { return problem_; }

 private:
  ShootingSolver(const Metric& metric, ShootingProblem problem, ShootingSettings settings)
      : metric_(&metric), problem_(std::move(problem)), settings_(settings) {}
  const Metric* metric_;
  ShootingProblem problem_;
  ShootingSettings settings_;
};

/// Create() and Run() in one call.
StatusOr<ShootingResult> Shoot(const Metric& metric, const ShootingProblem& problem,
                               const ShootingSettings& settings = {},
                               const StopSignal* stop = nullptr);

}  // namespace geodesic
