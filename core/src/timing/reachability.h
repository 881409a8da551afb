#pragma once
// TOPP-RA for per-joint velocity and acceleration limits (Pham & Pham, IEEE T-RO 34(3), 2018):
// the discretized problem on a uniform s-grid, its backward pass (controllable sets K_k of
// x = ṡ²) and its greedy forward pass (the paper's Algorithm 1), with every stage solved by the
// closed-form two-variable LP of stage_lp.h.
//
// Discretization: the paper's first-order interpolation scheme. Stage k owns (u_k, x_k) with
// x_{k+1} = x_k + 2Δs·u_k (constant s̈ on [s_k, s_{k+1}]) and imposes the limits at both ends of
// its interval: at s_k on (u_k, x_k) and at s_{k+1} on (u_k, x_k + 2Δs·u_k). The time law built
// from the profile has exactly this constant s̈, so both one-sided path accelerations at every grid
// point satisfy the limits (collocation, the paper's other scheme, checks s_k only and lets the
// sampled trajectory overshoot by O(Δs) at s_{k+1}).

#include <vector>

#include <Eigen/Core>

#include "geodesic/status.h"
#include "geodesic/stop.h"
#include "geodesic/time_optimal.h"
#include "timing/stage_lp.h"

namespace geodesic::internal {

/// The path's derivatives on the grid s_k = k/N, evaluated once per request.
struct PathGrid {
  int n = 0;                  ///< joints
  int intervals = 0;          ///< N
  double ds = 0.0;            ///< 1/N
  Eigen::MatrixXd dq, ddq;    ///< n × (N + 1): q'(s_k), q''(s_k)
  Eigen::VectorXd speed_cap;  ///< N + 1: min_i (v_i/|q'_i(s_k)|)², finite (see EvaluateGrid)
  bool zero_length = false;   ///< q' = 0 at every grid point

  double s(int k) const { return static_cast<double>(k) / intervals; }
};

/// Evaluates q' and q'' at the N + 1 grid points and the velocity caps on x (at most 1e300).
/// Points where every q'_i = 0 have no velocity cap; they get the largest cap found elsewhere on
/// the path so that x stays finite (their acceleration limits |q''_i|·x <= a_i bind first in
/// practice). zero_length: q' = 0 at every grid point. Returns kFailedPrecondition ("path") for a
/// non-finite derivative, kInvalidArgument ("max_velocity") when a cap underflows to 0.
/// Checks `stop` (may be null) every kStopInterval points; on a stop returns OK with *stopped
/// set (and the grid unfinished).
Status EvaluateGrid(const GeometricPath& path, const KinematicLimits& limits, int intervals,
                    const StopSignal* stop, PathGrid* grid, StopReason* stopped);

/// Points, stages or pieces between checks of a StopSignal.
inline constexpr int kStopInterval = 4096;

/// One velocity/acceleration problem on the grid.
struct VaRequest {
  double x_start = 0.0;  ///< ṡ² at s = 0
  double x_end = 0.0;    ///< ṡ² at s = 1
  /// Per grid point (N + 1 entries, in (0, 1]), or null for 1: the velocity cap on x and the
  /// acceleration limits at s_k are multiplied by scale[k] (a local slow-down used by the jerk
  /// refinement: scaling x by c scales ṡ by √c and s̈ by about c).
  const Eigen::VectorXd* scale = nullptr;
  int coast_start = 0;               ///< the first coast_start intervals have s̈ = 0
  int coast_end = 0;                 ///< and the last coast_end
  const StopSignal* stop = nullptr;  ///< checked every kStopInterval stages; may be null
};

enum class VaStatus {
  kOk,
  kStartTooFast,     ///< x_start > max K_0
  kStartTooSlow,     ///< x_start < min K_0 (the end speed cannot be reached)
  kEndTooFast,       ///< x_end is not admissible at s = 1 (K_N ∩ limits empty)
  kNotControllable,  ///< some K_k is empty, k < N
  kStopped,          ///< request.stop said so (stop_reason)
};

struct VaProfile {
  VaStatus status = VaStatus::kOk;
  StopReason stop_reason = StopReason::kNone;
  int failed_stage = -1;                    ///< the stage whose controllable set is empty
  double start_max = 0.0, start_min = 0.0;  ///< K_0 = [start_min, start_max] when not empty
  std::vector<double> x;                    ///< N + 1: ṡ² at s_k
  std::vector<double> u;  ///< N: s̈ on [s_k, s_{k+1}] (= (x_{k+1} − x_k)/(2Δs) to rounding)
  std::vector<double> lo, hi;  ///< N + 1: the controllable sets K_k
};

/// Per-thread scratch.
struct VaWorkspace {
  StageLines stage;
};

/// Solves the problem: backward pass, then forward pass. On failure only status, failed_stage
/// and (if K_0 is not empty) start_min/start_max are meaningful.
void SolveVa(const PathGrid& grid, const KinematicLimits& limits, const VaRequest& request,
             VaWorkspace* ws, VaProfile* profile);

/// The time law of a profile: one piece per grid interval with constant s̈ = u_k, of duration
/// Δt_k = 2Δs/(ṡ_k + ṡ_{k+1}) (exact for constant s̈, including a start or end at rest). Returns
/// false if an interval has ṡ_k = ṡ_{k+1} = 0 (infinite duration).
bool BuildVaTimeLaw(const PathGrid& grid, const VaProfile& profile, PathTimeLaw* law);

}  // namespace geodesic::internal
