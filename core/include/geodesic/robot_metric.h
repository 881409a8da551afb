#pragma once
// The physical metrics on a robot's joint space, built once on top of any Robot.

#include <string>

#include "geodesic/metric.h"
#include "geodesic/robot.h"
#include "geodesic/status.h"

namespace geodesic {

/// Which physical metric to put on a robot's joint space.
enum class MetricKind {
  kArcLength,  ///< G = J_vᵀJ_v: geodesics move the end effector on straight lines
  kKinetic,    ///< M(q) (+ armature): geodesics are torque-free motions
  kCombined,   ///< c·G + d·M (paper eq. 12–14)
  kPose,       ///< J_vᵀJ_v + ρ²·J_ωᵀJ_ω: straight lines and constant-axis rotations
};

/// Description of a metric choice.
struct MetricSpec {
  MetricKind kind = MetricKind::kKinetic;
  double c = 1.0;    ///< weight of the arc-length metric (kCombined)
  double d = 1.0;    ///< weight of the kinetic-energy metric (kCombined)
  double rho = 1.0;  ///< metres per radian weighing rotation against translation (kPose)
  /// Rotor inertia reflected to each joint, added to M's diagonal wherever M is used (kg·m² or
  /// kg); empty means none, else dof entries, finite and >= 0.
  VectorXd armature = VectorXd();

  static MetricSpec ArcLength() { return Of(MetricKind::kArcLength); }
  static MetricSpec Kinetic() { return Of(MetricKind::kKinetic); }
  static MetricSpec Combined(double c, double d) {
    MetricSpec spec = Of(MetricKind::kCombined);
    spec.c = c;
    spec.d = d;
    return spec;
  }
  static MetricSpec Pose(double rho) {
    MetricSpec spec = Of(MetricKind::kPose);
    spec.rho = rho;
    return spec;
  }
  static MetricSpec Of(MetricKind kind) {
    MetricSpec spec;
    spec.kind = kind;
    return spec;
  }

  /// Checks the weights ("metric.c", "metric.d", "metric.rho": finite, >= 0, c + d > 0, ρ > 0).
  /// The armature's size is checked by MakeRobotMetric, which knows the robot.
  Status Validate() const;
  /// The weights of the metric family (robot.h) this spec stands for.
  MetricWeights Weights() const;
};

/// Builds the metric for a robot. Errors: kInvalidArgument for a null robot ("robot"), an
/// invalid spec ("metric.c", ...) or an armature of the wrong size ("metric.armature").
/// A metric that is rank deficient on this robot by construction (the arc-length metric of a
/// redundant arm, dof > task_dim; the pose metric with dof > task_dim + rotation_dim) is
/// constructible: its StructuralRankDeficiency() makes CheckPositiveDefinite fail with
/// kFailedPrecondition, e.g. "arc-length metric of a planar 3-joint arm has rank 2 < 3; use the
/// kinetic, combined or pose metric" (the pose metric is suggested where it has full rank; for a
/// 7-joint arm the message says that it is rank deficient too).
StatusOr<MetricPtr> MakeRobotMetric(RobotPtr robot, const MetricSpec& spec);

}  // namespace geodesic
