#pragma once
// Trajectory samples and sampling plans shared by the shooting and two-point solvers.

#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/status.h"

namespace geodesic {

/// One sample of a trajectory.
struct Sample {
  double t = 0.0;
  VectorXd q;             ///< configuration, dim n
  VectorXd qd;            ///< velocity dq/dt, dim n
  VectorXd qdd;           ///< acceleration d²q/dt², dim n (empty where a solver has none)
  double speed_sq = 0.0;  ///< q̇ᵀ g(q) q̇, the (squared) metric speed; constant along a geodesic
  Eigen::Vector3d ee = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  ///< end-effector position when a robot is known (AttachEndEffector), NaN otherwise
  /// The arm's stick figure at q (Robot::ChainPoints: base, joint origins, end effector last)
  /// when the sampling asked for it (Sampling::chain_points) and a robot is known; else empty.
  std::vector<Eigen::Vector3d> chain_points;
};

/// Where to sample over [0, T]: either `count` equally spaced times including both ends
/// (count >= 2), or every `step` seconds from 0 (the last sample is at T, possibly closer).
/// Exactly one of count > 0 or step > 0 must be set.
struct Sampling {
  int count = 0;
  double step = 0.0;
  /// Cap on the number of samples (a per-request cap: the server sets its own, <= kMaxSamples).
  long max_samples = kMaxSamples;
  /// Also fill Sample::chain_points (AttachChainPoints).
  bool chain_points = false;

  static Sampling Count(int n) { return Sampling{n, 0.0}; }
  static Sampling Step(double h) { return Sampling{0, h}; }

  /// Upper bound on max_samples.
  static constexpr long kMaxSamples = 1'000'000;

  /// Validates against span T > 0; names "<prefix>.count" / "<prefix>.step". More samples than
  /// max_samples is kInvalidArgument ("... more than the cap of N"): retrying never helps.
  Status Validate(double t_final, const std::string& prefix = "sampling") const;
  /// The sample times, increasing, first 0 and last t_final. Requires Validate() OK.
  std::vector<double> Times(double t_final) const;
};

/// Fills Sample::ee from the forward kinematics of the metric's robot (none: left NaN).
void AttachEndEffector(const Metric& metric, std::vector<Sample>* samples);

/// Fills Sample::chain_points from the metric's robot (Robot::ChainPoints) when
/// sampling.chain_points is set; otherwise, or without a robot, leaves them empty.
void AttachChainPoints(const Metric& metric, const Sampling& sampling,
                       std::vector<Sample>* samples);

}  // namespace geodesic
