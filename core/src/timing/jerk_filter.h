#pragma once
// Jerk limits by a moving-average (FIR) filter of the path acceleration (Biagiotti & Melchiorri,
// "FIR filters for online trajectory planning with time- and frequency-domain specifications",
// Control Engineering Practice 20(12), 2012; also their "Trajectory Planning for Automatic
// Machines and Robots", Springer 2008, on jerk-limited profiles from filtered trapezoids).
//
// S(t) = (1/τ) ∫ s(σ) dσ over [t − τ/2, t + τ/2], with s extended at constant speed outside
// [0, T]. Then Ṡ and S̈ are window averages of ṡ and s̈ (so S is monotone, and on a straight
// joint-space line, where the limits on ṡ and s̈ do not depend on s, within the same limits), and
// S⃛(t) = (s̈(t + τ/2) − s̈(t − τ/2))/τ is bounded by the jumps of s̈ over τ. Filtering a trapezoidal
// s̈ profile whose acceleration phase lasts at least τ gives the time-optimal jerk-limited
// (7-segment) profile for jerk (peak s̈)/τ.

#include <string>

#include "timing/check.h"
#include "geodesic/time_optimal.h"
#include "timing/reachability.h"

namespace geodesic::internal {

/// The filtered law of `va` (from BuildVaTimeLaw on a grid of `intervals`), whose boundary speeds
/// are sd_start and sd_end. From rest, the output spans [−τ/2, T + τ/2] of va's time (S starts at
/// 0 with zero rates); with a non-zero boundary speed va must coast (s̈ = 0) for τ/2 at that end
/// and the output ends there (S = 0 or 1 with Ṡ = the boundary speed, S̈ = 0). The output starts at
/// t = 0; *t_offset is va's time at the output's t = 0. Pieces: one per interval between the
/// breakpoints t_k ± τ/2 (S⃛ is constant on each). O(N).
void FilterTimeLaw(const PathTimeLaw& va, int intervals, double sd_start, double sd_end, double tau,
                   PathTimeLaw* out, double* t_offset);

/// s(t/λ): q̇, q̈ and q⃛ scale exactly by 1/λ, 1/λ² and 1/λ³; the duration by λ.
void StretchTimeLaw(double lambda, PathTimeLaw* law);

/// The jerk-limited trajectory (see TimeOptimalScaling in time_optimal.h).
struct JerkResult {
  bool met = false;     ///< within all limits at every checked point (to kCheckTolerance)
  std::string message;  ///< why not, when !met
  PathTimeLaw law;
  CheckReport report;  ///< the final check of law
  double tau = 0.0;
  double stretch = 1.0;
  int iterations = 0;
  double acceleration_scale = 1.0;  ///< beta: the optimum was computed with limits beta·a_i
  StopReason stop_reason = StopReason::kNone;  ///< options.stop said so (nothing else is valid)
};

/// Runs the refinement from the velocity/acceleration problem on `grid` with boundary speeds
/// √x_start, √x_end, whose optimum takes `optimal_duration`; when the window comes out long
/// against the motion, again with the acceleration limits of the underlying optimum lowered.
/// Errors: only those of CheckTimeLaw (non-finite path derivatives).
Status SolveJerkLimited(const GeometricPath& path, const KinematicLimits& limits,
                        const TimeOptimalOptions& options, const PathGrid& grid, double x_start,
                        double x_end, double optimal_duration, VaWorkspace* ws, JerkResult* result);

}  // namespace geodesic::internal
