#pragma once
// Limits between grid points for the velocity/acceleration optimum, and the local tightening that
// makes them hold there.
//
// On grid interval k the time law has constant s̈ = u_k, so x = ṡ² = x_k + 2u_k(s − s_k) is linear
// in s, and every limited quantity is a smooth function of s on the interval (for a C² path):
//   velocity      w_i(s) = q'_i(s)²·x(s) / v_i²          (the squared ratio: no square root)
//   acceleration  r_i(s) = |q''_i(s)·x(s) + q'_i(s)·u_k| / a_i
// The limits (w, r <= 1) hold at the grid points by construction (TOPP-RA's interpolation
// scheme); between them a concave stretch can exceed them by O(Δs²). Each interval is checked at
// its two ends and m interior points equally spaced in s (spacing h = Δs/(m + 1)), and bounded by
//   B = max_j f_j + max(0, max_j −(f_{j−1} − 2f_j + f_{j+1}))
// over those points. For a smooth f the excess over the chord of one spacing is h²/8·|f''| ≈
// 1/8 of the second difference; for a kink of f' inside a spacing (a knot of a spline path, where
// q''' jumps), at most the second difference of a triple covering it (shown in the .cc). So B
// bounds f on the whole interval with a margin of 1x to 8x the excess it covers; the error of the
// bound itself is O(h³·|f'''|), third order.
//
// The refinement: intervals with B > 1 + kIntervalTolerance get their grid points' limits scaled
// down (VaRequest::scale) by B (velocity: B of w, which scales with x) plus a margin, and the
// profile is solved again, until every interval's B is within the tolerance.

#include <vector>

#include <Eigen/Core>

#include "geodesic/status.h"
#include "geodesic/stop.h"
#include "geodesic/time_optimal.h"
#include "timing/reachability.h"

namespace geodesic::internal {

/// B above 1 by at most this is accepted (the LP keeps the grid-point limits to ~1e-12).
inline constexpr double kIntervalTolerance = 1e-10;

/// q' and q'' at the interior check points s_k + jΔs/(m + 1), j = 1..m, of every grid interval.
struct InteriorPoints {
  int per_interval = 0;     ///< m
  Eigen::MatrixXd dq, ddq;  ///< n × (N·m): column k·m + j − 1
};

/// Evaluates the path at the interior check points. Errors: kFailedPrecondition ("path") for a
/// non-finite derivative. Checks `stop` every kStopInterval points; on a stop returns OK with
/// *stopped set.
Status EvaluateInterior(const GeometricPath& path, const PathGrid& grid, int per_interval,
                        const StopSignal* stop, InteriorPoints* points, StopReason* stopped);

/// One interval of a profile.
struct IntervalCheck {
  double velocity = 0.0;      ///< largest |q̇_i|/v_i at the check points
  double acceleration = 0.0;  ///< largest |q̈_i|/a_i at the check points
  int velocity_joint = 0, acceleration_joint = 0;
  double velocity_bound = 0.0;      ///< B of w (squared velocity ratio) on the interval
  double acceleration_bound = 0.0;  ///< B of r on the interval
};

/// Checks every interval of `profile` (x and u on `grid`) at its ends and interior points.
/// `out` gets N entries. O(N·(m + 2)·n), no path evaluations.
void CheckIntervals(const PathGrid& grid, const InteriorPoints& points,
                    const KinematicLimits& limits, const VaProfile& profile,
                    std::vector<IntervalCheck>* out);

/// The result of RefineVa.
struct RefinedVa {
  VaStatus status = VaStatus::kOk;
  StopReason stop_reason = StopReason::kNone;
  VaProfile profile;                  ///< the last profile solved
  double grid_duration = 0.0;         ///< duration of the first (grid-only) profile
  Eigen::VectorXd scale;              ///< N + 1 factors applied to the limits (1: none)
  std::vector<IntervalCheck> checks;  ///< of the final profile
  int passes = 0;                     ///< solves after the first
  double worst_bound = 0.0;  ///< max over intervals of max(B_w, B_r) of the final profile (both
                             ///< scale with the limits and as 1/λ² under a time stretch λ)
  int worst_interval = -1;
};

/// Solves the velocity/acceleration problem (`request`, whose scale must be null) and tightens it
/// where an interval's bound exceeds the limits, at most `max_passes` times. The grid points of
/// moving ends (x_start > 0: point 0; x_end > 0: point N) are never tightened (that would change
/// what their boundary speed is checked against). On a failed solve, status and profile say why
/// (of the first solve, or of the tightened one after it).
void RefineVa(const PathGrid& grid, const InteriorPoints& points, const KinematicLimits& limits,
              const VaRequest& request, int max_passes, VaWorkspace* ws, RefinedVa* out);

}  // namespace geodesic::internal
