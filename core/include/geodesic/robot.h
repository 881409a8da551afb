#pragma once
// Robots: immutable kinematic and inertial models shared by all requests.
//
// A Robot gives its kinematics (end-effector position and Jacobians, the points of its chain)
// and, with exact first and second derivatives, the one family of metrics every physical metric
// of this project belongs to:
//   g(q) = w_arc·J_vᵀJ_v + w_rot·J_ωᵀJ_ω + w_kin·M(q),
// with J_v, J_ω the end effector's linear and angular Jacobians and M the joint-space inertia
// matrix. The metric kinds (robot_metric.h) are weights on top of that, written once for every
// robot; a planar arm and a URDF arm differ only in how they evaluate the family.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "geodesic/joint_limits.h"
#include "geodesic/metric.h"
#include "geodesic/status.h"

namespace geodesic {

enum class JointType { kRevolute, kContinuous, kPrismatic };
const char* JointTypeName(JointType type);  ///< "revolute", "continuous", "prismatic"

/// One joint of a robot's chain.
struct JointInfo {
  std::string name;
  JointType type = JointType::kContinuous;
  /// Position limits (rad, or m for prismatic joints); ±infinity when unbounded.
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  /// Speed limit (rad/s or m/s); +infinity when the model gives none.
  double max_velocity = std::numeric_limits<double>::infinity();
  /// Effort limit (N·m or N); +infinity when the model gives none.
  double max_effort = std::numeric_limits<double>::infinity();
  /// Acceleration and jerk limits (rad/s², rad/s³ or m/s², m/s³) where the maker publishes
  /// them (the built-in arms cite their source); +infinity when unknown.
  double max_acceleration = std::numeric_limits<double>::infinity();
  double max_jerk = std::numeric_limits<double>::infinity();
};

/// Weights of the metric family g = arc_length·J_vᵀJ_v + rotation·J_ωᵀJ_ω + kinetic·M(q).
struct MetricWeights {
  double arc_length = 0.0;
  double rotation = 0.0;
  double kinetic = 0.0;
};

/// A sphere fixed to a robot link: the robot's collision model is a set of these (proto
/// CollisionSphere). Centre in the link's frame, metres; radius metres, > 0.
struct CollisionSphere {
  std::string link;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Where a link sits on the robot: the rigid body it belongs to (index into
/// Robot::body_names()) and its frame's pose in that body's frame (p_body = rotation·p_link +
/// position).
struct LinkFrame {
  int body = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

/// The robot's rigid bodies and joint axes at one configuration, base frame, metres
/// (Robot::ComputeBodyKinematics). Body b's frame maps to the base frame as
/// p_base = rotation[b]·p_body + position.col(b). Body 0 is the base (identity); body j + 1 is
/// moved by joint j, and its origin position.col(j + 1) lies on joint j's axis.
struct BodyKinematics {
  std::vector<Eigen::Matrix3d> rotation;  ///< body_count() rotations, body → base
  Eigen::Matrix3Xd position;              ///< 3 × body_count() body origins
  Eigen::Matrix3Xd axis;                  ///< 3 × dof() unit joint axes (joint j: column j)

  /// Sizes the members (no allocation when already that size).
  void Resize(int bodies, int dof);
};

/// A serial manipulator model. Implementations are immutable and thread-safe: every evaluation
/// is const and keeps its scratch in the caller's MetricEval (or thread-local storage).
class Robot {
 public:
  virtual ~Robot() = default;

  virtual const std::string& name() const = 0;
  virtual int dof() const = 0;
  /// Dimension of the end-effector position the arc-length metric measures: 2 for planar arms,
  /// 3 for spatial ones. At most this is the rank of J_vᵀJ_v.
  virtual int task_dim() const = 0;
  /// Dimension of the end effector's rotations: 1 for planar arms, 3 for spatial ones.
  virtual int rotation_dim() const = 0;
  /// The chain's joints, base to end effector (dof() entries).
  virtual const std::vector<JointInfo>& joints() const = 0;
  /// Position limits and periodicity of the joints, as the two-point solver takes them.
  virtual const JointLimits& limits() const = 0;

  /// End-effector position (x, y, z) in the base frame, metres; planar arms have z = 0.
  /// q has dof() entries.
  virtual Eigen::Vector3d EndEffectorPosition(const VectorRef& q) const = 0;
  /// The points of the arm's stick figure at q, base first and end effector last (joint
  /// origins along the chain), in the base frame, metres.
  virtual std::vector<Eigen::Vector3d> ChainPoints(const VectorRef& q) const = 0;
  /// End-effector linear (J_v) and angular (J_ω) Jacobians in the base frame, 3 × dof() each
  /// (planar arms: the z rows are zero in J_v, and J_ω has the z row only).
  virtual void EndEffectorJacobian(const VectorRef& q, Eigen::Matrix3Xd* jv,
                                   Eigen::Matrix3Xd* jw) const = 0;

  /// g(q) of the metric family with weights w and, for order >= 1 (<= max_metric_order()), its
  /// exact derivatives, in MetricEval's layout. Resizes *out as needed.
  virtual void WeightedMetric(const VectorRef& q, const MetricWeights& w, int order,
                              MetricEval* out) const = 0;
  /// Highest derivative order WeightedMetric() fills exactly.
  virtual int max_metric_order() const { return 2; }
  /// Metric::GeodesicForce() for the family with weights w; false when the robot has no faster
  /// way than ∂g (the default).
  virtual bool GeodesicForce(const VectorRef& q, const VectorRef& qd, const MetricWeights& w,
                             MatrixXd* g, VectorXd* r) const {
    (void)q, (void)qd, (void)w, (void)g, (void)r;
    return false;
  }

  // --- Collision geometry (collision.h builds its checker on these) ---------------------------

  /// The rigid bodies, dof() + 1 of them: "base" (everything fixed to the base) first, then the
  /// body moved by each chain joint, named after the joint's child link (it includes the links
  /// fixed to it). The order of proto RobotGeometryInfo.bodies and Sample.body_poses.
  virtual const std::vector<std::string>& body_names() const = 0;
  int body_count() const { return dof() + 1; }
  /// The body and pose of a link by name; nullopt for a name that is not a link of the model
  /// (for a URDF arm: links below base_link; a planar arm: "base", "link1" .. "link<n>").
  virtual std::optional<LinkFrame> FindLink(std::string_view link) const = 0;
  /// Body poses and joint axes at q (dof() finite entries). Resizes *out on first use only;
  /// allocation-free afterwards. Thread-safe.
  virtual void ComputeBodyKinematics(const VectorRef& q, BodyKinematics* out) const = 0;
  /// The robot's own collision spheres, link frames (built-in arms: their shipped sphere sets;
  /// URDF arms: their <collision> spheres and cylinders); empty when it has none.
  virtual const std::vector<CollisionSphere>& collision_spheres() const = 0;
  /// Body pairs (a < b, not adjacent) whose spheres the robot's model never checks against each
  /// other (the built-in arms' derived lists, core/robots/collision/SOURCES.md); adjacent bodies
  /// are never checked and are not listed.
  virtual const std::vector<std::pair<int, int>>& allowed_body_pairs() const = 0;
  /// What the robot's collision model left out (e.g. "ignored <collision> box on link 'x'");
  /// empty when nothing. Quoted in the error for a robot without spheres.
  virtual const std::string& collision_note() const = 0;
};

using RobotPtr = std::shared_ptr<const Robot>;

}  // namespace geodesic
