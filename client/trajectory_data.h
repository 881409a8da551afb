#pragma once
// The client's view of a streamed trajectory, independent of the wire format, so that the table,
// CSV and SVG writers can be read (and tested) without protobuf.

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace geodesic::cli {

struct TrajectoryPoint {
  double t = 0.0;                                 ///< s
  std::vector<double> q;                          ///< rad, dof entries
  std::vector<double> qd;                         ///< rad/s, dof entries
  std::vector<double> qdd;                        ///< rad/s², dof entries
  std::array<double, 3> ee = {kNaN, kNaN, kNaN};  ///< end-effector position (x, y, z), m
  double speed = kNaN;  ///< metric speed √(q̇ᵀ g(q) q̇); constant along a geodesic
  /// The arm's stick figure at q (base, joint origins, end effector last), m; empty unless the
  /// request asked for it (Sampling.include_chain_points).
  std::vector<std::array<double, 3>> chain;
  /// Where each body of the robot's collision geometry is at q (RobotGeometryInfo.bodies, base
  /// first): position x, y, z (m), then orientation w, x, y, z; empty unless the request asked
  /// for it (Sampling.include_body_poses).
  std::vector<std::array<double, 7>> body_poses;

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
};

/// A time-optimal law in the phase plane (TimeLaw.phase_plane): ṡ(s) of the trajectory and, on
/// grid points, the velocity limit and the top of the controllable set (1/s).
struct PhasePlaneData {
  std::vector<double> s, sdot;
  std::vector<double> grid_s, velocity_limit, controllable_limit;
};

struct Trajectory {
  int dof = 0;
  /// Joint names and units ("rad", "m") in the order of q, from the answer's chain info; empty
  /// when unknown (then the columns are q0, q1, ...).
  std::vector<std::string> joint_names;
  std::vector<std::string> joint_units;
  /// A spatial arm: its end effector moves in 3-D (drawn in two projections).
  bool spatial = false;
  std::vector<TrajectoryPoint> points;
  /// End-effector path of the joint-interpolation baseline q0 -> q1 (paper Fig. 3b); may be empty.
  std::vector<std::array<double, 3>> baseline_ee;
  /// End-effector path of the pseudo-inverse baseline (paper Fig. 9b), up to where it stopped;
  /// may be empty.
  std::vector<std::array<double, 3>> pinv_ee;
  /// Time-optimal answers: the joint limits applied (rad/s, rad/s²; dof entries, else empty),
  /// drawn as bands in the plots.
  std::vector<double> max_velocity, max_acceleration;
  /// Time-optimal answers asked with a plot: the phase plane (else empty).
  PhasePlaneData phase_plane;

  bool has_end_effector() const { return !points.empty() && std::isfinite(points.front().ee[0]); }
  /// Every sample carries the arm's stick figure.
  bool has_chain() const {
    for (const TrajectoryPoint& p : points) {
      if (p.chain.size() < 2) return false;
    }
    return !points.empty();
  }
  /// Name of joint i: its model name, or "q<i>" when unknown.
  std::string JointName(int i) const {
    return static_cast<size_t>(i) < joint_names.size() ? joint_names[static_cast<size_t>(i)]
                                                       : "q" + std::to_string(i);
  }
  /// Unit of joint i's position: "rad" or "m".
  std::string JointUnit(int i) const {
    return static_cast<size_t>(i) < joint_units.size() ? joint_units[static_cast<size_t>(i)]
                                                       : "rad";
  }
};

}  // namespace geodesic::cli
