#pragma once
// The dense clearance check of a continuous path: the "independent" check every answer reports
// (proto Clearance), and the first contact along a path (a shot under a scene stops there).
//
// The argument. Let the path q(s), s ∈ [0, 1], be checked at s_0 = 0 < s_1 < … < s_m = 1. On an
// interval I = [s_i, s_{i+1}] of length h, joint j travels at most
//   Δq_j = h · (|q'_j(s_i)| + |q'_j(s_{i+1})| + h·M_j) / 2,   M_j = max(|q''_j(s_i)|,
//   |q''_j(s_{i+1})|),
// which is max|q'_j| over I times h when |q''_j| <= M_j on I (a function whose slope is bounded by
// M rises from both ends at most at rate M: the tent bound). A sphere centre c on body B moves with
// joints j < B at speed |ċ| <= Σ_j |q̇_j|·|c − o_j| (revolute; o_j a point on joint j's axis, the
// origin of body j + 1) or |q̇_j| (prismatic). |c − o_j| itself changes only through the joints
// k with j < k < B, at rate <= |q̇_k|·|c − o_k| (revolute) or |q̇_k| (prismatic), and |c − o_k| <=
// L_k, a configuration-independent chain length (the distances between consecutive body origins,
// constant for revolute joints, plus the travel of prismatic ones, plus |c| in its body). So over I
//   |c(s) − c(s_i)| <= δ_c = Σ_{j<B} Δq_j · (|c(s_i) − o_j(s_i)| + Σ_{j<k<B} Δq_k·L_k)
// (prismatic j: Δq_j·1; prismatic k: Δq_k·1 inside the sum). The signed distance of a sphere to an
// obstacle is 1-Lipschitz in the centre, and that of two spheres 1-Lipschitz in each, so every
// checked pair keeps d(s) >= d(s_i) − δ_c (− δ_c' for two spheres) on all of I. The path keeps the
// margin when, for every interval, every pair has d(s_i) − δ ≥ margin (margin_holds below).
//
// Cost: about (sphere motion along the path)/max_sphere_step configurations, plus the halvings
// near points where d approaches the margin. Where the path grazes the margin tangentially (d
// within micrometres of it over a stretch), the proof needs intervals with δ below d − margin and
// can cost 10⁵ configurations or more (capped by max_configurations); an optimizer should keep
// its node clearance above the margin by the node spacing's δ, so that the proof has room.
//
// The one assumption is |q''_j| <= M_j on each interval (q'' bounded by its values at the ends).
// It holds exactly for the node paths (MakeNodePath: a cubic spline, q'' linear between knots)
// when the spline's knots are grid points (PathClearanceOptions::knots), and to O(h²) relative
// otherwise (the geodesic's quintic Hermite interpolant, on intervals where spheres move <= 1 mm).
//
// Steps: each interval is as long as keeps every sphere and the end effector within
// max_sphere_step (1 mm) by the bound above; where d(s_i) >= margin but d(s_i) − δ < margin the
// interval is halved, at most max_halvings times and not below min_step in s (then it is checked
// as it is and the proof fails there: margin_holds = false). Where d(s_i) < margin the margin is
// violated. Once the proof has failed, the check goes on at the normal step without subdividing, to
// find the minimum.

#include <limits>
#include <vector>

#include "geodesic/collision.h"
#include "geodesic/status.h"
#include "geodesic/time_optimal.h"

namespace geodesic {

struct PathClearanceOptions {
  /// Largest motion bound δ of any sphere (and of the end effector) over one interval, metres.
  double max_sphere_step = 1e-3;
  /// Smallest interval in s that the adaptive subdivision makes, and the most halvings of one
  /// interval (1/1024 of its first length): where neither suffices the proof fails there. The
  /// halving cap keeps a margin within micrometres of the path's minimum from costing a Zeno
  /// approach (intervals shrinking towards the point where d reaches the margin).
  double min_step = 1e-7;
  int max_halvings = 10;
  /// Cap on the configurations checked; past it the check stops (complete = false).
  long max_configurations = 4'000'000;
  /// Values of s that must be grid points (a spline's knots, e.g. k/N for MakeNodePath), in
  /// [0, 1], any order.
  std::vector<double> knots;
  /// The margin to prove; NaN: the checker's (the scene's).
  double margin = std::numeric_limits<double>::quiet_NaN();
};

/// What CheckPathClearance found (the proto Clearance's fields, s for its time).
struct PathClearance {
  /// Smallest clearance at the checked configurations, metres (+∞ when nothing is checked), the
  /// s where it occurs and the pair (CollisionChecker::spheres() / obstacles() indices, points).
  double min_distance = std::numeric_limits<double>::infinity();
  double s = 0.0;
  Contact contact;
  double margin = 0.0;
  /// Whether the whole continuous path provably keeps the margin (every interval passed).
  bool margin_holds = false;
  /// The first s where the proof failed (a violation, or an interval at min_step that could not
  /// be proven); NaN when margin_holds.
  double first_failure = std::numeric_limits<double>::quiet_NaN();
  /// Configurations at which the clearance was evaluated (each s_i once, subdivision retries
  /// included), and the largest δ_i of the intervals, metres.
  long configurations_checked = 0;
  double max_sphere_step = 0.0;
  /// False when max_configurations stopped the check before s = 1 (margin_holds is false).
  bool complete = true;
};

/// Checks the path q(s), s ∈ [0, 1] (path.dim() == checker.dof()) densely against the checker's
/// scene. ws: the caller's (per thread). Errors: kInvalidArgument ("path") for a dimension
/// mismatch; kFailedPrecondition ("path") where the path gives a non-finite q, q' or q''.
StatusOr<PathClearance> CheckPathClearance(const CollisionChecker& checker,
                                           const GeometricPath& path,
                                           const PathClearanceOptions& options,
                                           CollisionWorkspace* ws);

/// The first contact along a path (a shot under a scene).
struct FirstContact {
  bool found = false;  ///< some s had clearance < margin
  /// The contact lies in [s_before, s]: clearance >= margin at s_before and < margin at s,
  /// s − s_before <= 1e-9 (bisection). 1 and 1 when not found.
  double s = 1.0;
  double s_before = 1.0;
  Contact contact;  ///< the closest pair at s
  long configurations_checked = 0;
  /// False when the walk left unproven gaps (intervals of min_step that could not be shown
  /// free and had no contact at their end): a contact that enters and leaves within such a gap
  /// would be missed. Also false when max_configurations stopped it.
  bool rigorous = true;
};

/// Walks the path from s = 0 as CheckPathClearance does and stops at the first s where the
/// clearance drops below the margin, located by bisection to 1e-9 in s (clearance < margin at
/// s = 0: found at 0). Errors as CheckPathClearance.
StatusOr<FirstContact> FindFirstContact(const CollisionChecker& checker, const GeometricPath& path,
                                        const PathClearanceOptions& options,
                                        CollisionWorkspace* ws);

}  // namespace geodesic
