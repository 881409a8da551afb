#pragma once
// The paper's baselines, what a geodesic is compared against under the same metric, s in [0, 1]:
//  - joint-space linear interpolation q(s) = q0 + s (q1 - q0) (paper Fig. 3b);
//  - the Lagrange-multiplier (inertia-weighted pseudo-inverse) path of a redundant arm (paper
//    Fig. 9b): the end effector moves on the straight line from x(q0) to x(q1) at constant speed
//    and q' = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁻¹ x', the joint rate of least kinetic energy ½ q'ᵀ M q' that
//    produces x'.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/status.h"
#include "geodesic/stop.h"

namespace geodesic {

class Robot;

struct BaselineResult {
  double length = 0.0;  ///< ∫₀¹ √(q'ᵀ g q') ds
  double energy = 0.0;  ///< ½ ∫₀¹ q'ᵀ g q' ds (>= length²/2, equality iff constant speed)
  std::vector<VectorXd> path;            ///< samples of q at s_i = i/(samples-1)
  std::vector<Eigen::Vector3d> ee_path;  ///< end-effector positions (when the metric has a robot)
  double quadrature_error = 0.0;  ///< |length(segments) − length(segments/2)|, an upper estimate
};

/// Evaluates the joint-interpolation baseline with composite Gauss–Legendre quadrature
/// (`segments` panels of 5 points; exact to ~1e-12 for smooth metrics). `samples` >= 2 points
/// of the path are returned, with their end-effector positions when metric.robot() is set. g
/// only needs to be positive semidefinite.
/// Errors: kInvalidArgument for bad q0/q1 ("q0[1]: is NaN"), samples outside
/// [2, Sampling::kMaxSamples] or segments outside [1, 1e6]; kFailedPrecondition ("q1") when the
/// metric is non-finite along the path or the quadrature does not converge (relative error
/// > 1e-6, e.g. a singular point on the path).
StatusOr<BaselineResult> JointInterpolationBaseline(const Metric& metric, const VectorRef& q0,
                                                    const VectorRef& q1, int samples = 101,
                                                    int segments = 64);

/// How the pseudo-inverse baseline ended.
enum class PinvBaselineOutcome {
  kCompleted,         ///< reached s = 1
  kSingular,          ///< J M⁻¹ Jᵀ (or M) became singular on the line; stopped before it
  kStepLimit,         ///< the integrator's step cap was reached
  kStopped,           ///< cancelled or past the deadline
  kNumericalFailure,  ///< step-size underflow or a non-finite state
};
const char* PinvBaselineOutcomeName(PinvBaselineOutcome outcome);  ///< "COMPLETED", ...

struct PinvBaselineOptions {
  int samples = 101;    ///< samples of q at s_i = i/(samples-1), in [2, Sampling::kMaxSamples]
  double rtol = 1e-12;  ///< DOP853 tolerances on (q, length, energy)
  double atol = 1e-13;
  double min_rcond = 1e-10;  ///< J M⁻¹ Jᵀ counts as singular below this reciprocal condition
  long max_steps = 200'000;
  const StopSignal* stop = nullptr;  ///< checked once per step; may be null
};

struct PinvBaselineResult {
  PinvBaselineOutcome outcome = PinvBaselineOutcome::kNumericalFailure;
  std::string message;     ///< why it stopped, when not kCompleted
  double s_reached = 0.0;  ///< last s with a trusted state (1 when completed)
  double length = 0.0;     ///< ∫₀^s_reached √(q'ᵀ g q') ds under the metric asked for
  double energy = 0.0;     ///< ½ ∫₀^s_reached q'ᵀ g q' ds
  /// ‖q(1) − q1‖₂ (joint-space Euclidean distance of the end from q1, radians); NaN unless
  /// completed.
  double end_distance = std::numeric_limits<double>::quiet_NaN();
  /// max over the samples of ‖x(q(s_i)) − (x0 + s_i (x1 − x0))‖, metres: how closely the end
  /// effector followed the line at constant speed.
  double max_line_error = 0.0;
  std::vector<VectorXd> path;            ///< q at s_i = i/(samples-1) <= s_reached
  std::vector<Eigen::Vector3d> ee_path;  ///< end-effector positions at the same s_i
  long steps = 0;                        ///< accepted integrator steps
};

/// Whether the pseudo-inverse baseline can be computed under `metric`: it needs the metric's
/// robot (for J and M) with at least as many joints as task coordinates (dof >= task_dim: 2, x
/// and y, for planar arms; 3, the position, for spatial arms; dof == task_dim gives the unique
/// inverse-kinematics rate). Errors: kInvalidArgument naming `field`.
Status CheckPinvBaseline(const Metric& metric, const std::string& field = "baseline_kind");

/// The pseudo-inverse baseline from q0 towards q1 (end effector on the line x(q0) -> x(q1)),
/// integrated over s in [0, 1] by DOP853 with error control on q, the length and the energy.
/// M is the robot's inertia matrix (MetricWeights{kinetic = 1}, without armature); length and
/// energy are under `metric`. Errors (a Status): CheckPinvBaseline's, bad q0/q1, samples out of
/// range. A singular J M⁻¹ Jᵀ on the line (a kinematic singularity; for instance an outstretched
/// arm cannot start moving its end effector inwards at a finite joint rate), the step cap, a stop
/// or a numerical failure are outcomes in the result, with the path up to s_reached.
StatusOr<PinvBaselineResult> PinvBaseline(const Metric& metric, const VectorRef& q0,
                                          const VectorRef& q1,
                                          const PinvBaselineOptions& options = {});

/// The inertia-weighted pseudo-inverse rate q' = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁻¹ xdot at q (xdot: task_dim()
/// entries), the joint rate of least kinetic energy with J q' = xdot. Errors: kInvalidArgument
/// for dof < task_dim or bad sizes ("q", "xdot"); kFailedPrecondition ("q") where M or J M⁻¹ Jᵀ
/// has reciprocal condition < min_rcond (a kinematic singularity).
StatusOr<VectorXd> PinvJointRate(const Robot& robot, const VectorRef& q, const VectorRef& xdot,
                                 double min_rcond = 1e-10);

/// PinvBaseline() for solvers that validated its input already: an error Status becomes the
/// outcome kNumericalFailure with the status as message.
PinvBaselineResult PinvBaselineOrFailure(const Metric& metric, const VectorRef& q0,
                                         const VectorRef& q1,
                                         const PinvBaselineOptions& options = {});

}  // namespace geodesic
