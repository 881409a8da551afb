#pragma once
// The dense check of a time law against the limits: every piece boundary (both one-sided values
// of s̈ and s⃛) and `interior` equally spaced times inside every piece. Gives the result's peaks and
// active constraints, and for the jerk refinement where and by how much the limits are exceeded.

#include <vector>

#include "geodesic/time_optimal.h"
#include "timing/reachability.h"

namespace geodesic::internal {

struct CheckSettings {
  int interior = 3;   ///< points inside each piece
  bool jerk = false;  ///< also check jerk (needs limits.max_jerk)
  /// For a time law from BuildVaTimeLaw on this grid: piece k is grid interval k, its ends are
  /// grid points, and their derivatives are taken from the grid instead of the path.
  const PathGrid* va_grid = nullptr;
  const StopSignal* stop = nullptr;  ///< checked every kStopInterval pieces; may be null
};

/// A checked point where velocity, acceleration or the path-curvature part of the jerk is over
/// its limit: rho = max(|q̇|/v, √(|q̈|/a), √(|q⃛|/j)) over the joints, > 1, is the local slow-down
/// factor of the time law that would fix it (ṡ ∝ 1/rho, s̈ ∝ 1/rho²).
struct Excess {
  double t = 0.0;
  double rho = 1.0;
};

struct CheckReport {
  PeakRatios peaks;
  std::vector<ActiveConstraint> active;  ///< per grid interval
  double max_ratio = 0.0;                ///< largest ratio of any kind
  std::vector<Excess> excess;
  /// Jerk only: over the points and joints where the jerk is dominated by the filter part
  /// q'·s⃛ (the curvature part q'''ṡ³ + 3q''ṡs̈ is at most half the limit), the largest factor
  /// |q'·s⃛| / (j − |curvature part|) by which the filter window must grow so that the jerk meets
  /// its limit there (< 1: it may shrink). 0 when there is no such point.
  double filter_need = 0.0;
  /// Set when settings.stop said so; the report is then incomplete.
  StopReason stop_reason = StopReason::kNone;
};

/// Checks `law` (whose s runs along `path`) on the grid of `grid_intervals` intervals (for the
/// per-interval active constraints). Returns kFailedPrecondition ("path") if the path gives a
/// non-finite derivative at a checked point.
Status CheckTimeLaw(const GeometricPath& path, const KinematicLimits& limits,
                    const PathTimeLaw& law, int grid_intervals, const CheckSettings& settings,
                    CheckReport* report);

/// The ratio above 1 tolerated before a point counts as over a limit.
inline constexpr double kCheckTolerance = 1e-9;

}  // namespace geodesic::internal
