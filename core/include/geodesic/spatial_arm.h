#pragma once
// A spatial serial arm read from URDF: forward kinematics, end-effector Jacobians, the joint-space
// inertia matrix M(q) from full 6×6 link inertias, and the weighted metric
//   g(q) = w.arc_length·J_vᵀJ_v + w.rotation·J_ωᵀJ_ω + w.kinetic·M(q)
// with exact first and second derivatives (world-frame spatial algebra: CRBA for M, the rules
// ∂S_j/∂q_k = S_k ×ₘ S_j and ∂I/∂q_k = S_k×*·I − I·S_k×ₘ for its derivatives).
//
// The model is immutable and shared between threads (Pinocchio's Model); per-call scratch lives
// in a thread-local workspace that grows to the arm's size on first use in each thread and is
// reused afterwards, so evaluations are allocation-free once `out` is sized.
//
// Frames and units: every result is in the base_link frame, metres and radians (metres for
// prismatic joints), kilograms for masses. Gravity plays no part.

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/robot.h"
#include "geodesic/status.h"

namespace geodesic {

namespace internal {
struct SpatialArmWorkspace;
}  // namespace internal

/// How to read a URDF into a SpatialArm.
struct UrdfOptions {
  std::string end_effector_link;  ///< required; the end effector is this link's origin
  std::string base_link;          ///< empty: the URDF's root link
  std::string name;               ///< label for messages; empty: the URDF's robot name
  size_t max_bytes = 16u << 20;   ///< cap on the URDF text (checked before parsing)
  /// Cap on links, checked on the raw text (occurrences of "<link") before urdfdom sees it.
  int max_links = 1024;
  /// Acceleration and jerk limits of chain joints, by joint name (URDF has no element for them;
  /// the built-in arms use this for their makers' figures): copied into
  /// JointInfo::max_acceleration / max_jerk. Each value must be > 0 (+infinity: unknown).
  struct RateLimits {
    std::string joint;
    double max_acceleration = std::numeric_limits<double>::infinity();
    double max_jerk = std::numeric_limits<double>::infinity();
  };
  std::vector<RateLimits> rate_limits;
  /// The collision model. Empty (the default): the URDF's own, read from its <collision>
  /// elements: a <sphere> becomes that sphere; a <cylinder> (radius r, length L, along the
  /// collision frame's z axis) a chain of m = max(2, ceil(L/r) + 1) spheres (at most 64: then
  /// spacing L/63) centred on its axis from end to end, spacing h = L/(m − 1), each of radius
  /// √(r² + h²/4), whose union contains the cylinder (every point of it is within h/2 along the
  /// axis of a centre); <box> and <mesh> are ignored, and collision_note() says so.
  /// Non-empty: these spheres (link frames) replace the URDF's.
  std::vector<CollisionSphere> collision_spheres;
  /// Pairs of links whose bodies' spheres are never checked against each other (besides
  /// adjacent bodies): the built-in arms' derived lists. Each link must be on the model. A URDF
  /// sent by a client gets none (adjacent bodies only; no sampling per parse): a request allows
  /// further pairs with scene.allowed (see core/robots/collision/SOURCES.md).
  std::vector<std::pair<std::string, std::string>> allowed_collision_links;
};

/// An immutable serial-chain model built from a URDF.
///
/// The chain is the path of joints from base_link down to end_effector_link. Its revolute,
/// continuous and prismatic joints are the coordinates q (dof() of them, base first). Links
/// attached through fixed joints, on the chain or hanging off it (hand, fingers, flange,
/// sensors), are merged into their parent body with exact inertia arithmetic. Movable joints off
/// the chain are locked at q = 0 (their subtrees then count as fixed bodies) and listed in
/// locked_joints(). Bodies not below base_link, and bodies fixed to it, never move and do not
/// enter M(q).
///
/// Every member function is const and thread-safe. Functions taking q expect dof() finite
/// entries (callers validate, as for Metric::Evaluate); they do not check.
class SpatialArm final : public Robot {
 public:
  /// Parses `urdf_xml` (URDF text, not a path) with urdfdom and builds the chain model.
  /// urdfdom's console output is captured (never printed) and its messages are quoted in errors.
  /// Errors, all kInvalidArgument:
  ///  - field "end_effector_link": empty or unknown link; no path from base_link down to it; no
  ///    movable joint on that path;
  ///  - field "base_link": unknown link;
  ///  - field "urdf_xml": text over max_bytes, more than max_links links, XML nested too deeply,
  ///    unparsable XML or URDF (with urdfdom's messages); floating, planar or mimic joints on the
  ///    chain; an off-chain mimic joint that follows a chain joint; negative or NaN mass; mass 0
  ///    with a non-zero inertia tensor; an inertia tensor that is not positive semidefinite or
  ///    violates the triangle inequality of its principal moments; NaN/Inf in origins, axes,
  ///    limits or inertials; a zero-length joint axis (other axes are normalized); lower > upper.
  ///    Messages name the joint or link.
  static StatusOr<std::shared_ptr<const SpatialArm>> FromUrdf(const std::string& urdf_xml,
                                                              const UrdfOptions& options);

  const std::string& name() const override { return name_; }
  int dof() const override { return static_cast<int>(joints_.size()); }
  int task_dim() const override { return 3; }
  int rotation_dim() const override { return 3; }
  /// Chain joints, base to end effector.
  const std::vector<JointInfo>& joints() const override { return joints_; }
  /// Movable joints of the URDF that are not on the chain, held at q = 0.
  const std::vector<std::string>& locked_joints() const { return locked_joints_; }
  /// The chain joints' position limits as robot.h's JointLimits (what Robot::limits() returns):
  /// revolute and prismatic joints bounded by their <limit>, continuous joints unbounded and
  /// periodic.
  const JointLimits& limits() const override { return limits_; }
  const std::string& base_link() const { return base_link_; }
  const std::string& end_effector_link() const { return end_effector_link_; }

  /// Total mass that moves with some chain joint (kg): the bodies that enter M(q).
  double moving_mass() const;

  /// End-effector position (the origin of end_effector_link) in the base_link frame, metres.
  /// q: dof() entries.
  Eigen::Vector3d EndEffectorPosition(const VectorRef& q) const override;
  /// End-effector orientation: the rotation from the end_effector_link frame to the base frame.
  Eigen::Matrix3d EndEffectorRotation(const VectorRef& q) const;

  /// Joint-origin positions along the chain in the base_link frame, metres: the base_link
  /// origin first, then the origin of every chain joint, then the end effector (dof() + 2
  /// points), for drawing the arm.
  std::vector<Eigen::Vector3d> ChainPoints(const VectorRef& q) const override;

  /// End-effector linear (J_v, m/rad or 1 for prismatic) and angular (J_ω, 1 or 0) Jacobians in
  /// the base frame, 3 × dof() each: ṗ_ee = J_v q̇, ω_ee = J_ω q̇. Either pointer may be null.
  void EndEffectorJacobian(const VectorRef& q, Eigen::Matrix3Xd* jv,
                           Eigen::Matrix3Xd* jw) const override;

  /// Exact derivatives of the end-effector Jacobians, 3 × dof() each: djv[k] = ∂J_v/∂q_k and
  /// djw[k] = ∂J_ω/∂q_k (dof() matrices), d2jv[k*n+l] = ∂²J_v/∂q_k∂q_l and likewise d2jw
  /// (dof()² matrices). Any pointer may be null; the second derivatives are computed only when
  /// asked for. Allocates its outputs (diagnostics and tests; WeightedMetric uses the same
  /// formulas without allocating).
  void EndEffectorJacobianDerivatives(const VectorRef& q, std::vector<Eigen::Matrix3Xd>* djv,
                                      std::vector<Eigen::Matrix3Xd>* djw,
                                      std::vector<Eigen::Matrix3Xd>* d2jv,
                                      std::vector<Eigen::Matrix3Xd>* d2jw) const;

  /// g(q) = w.arc_length·J_vᵀJ_v + w.rotation·J_ωᵀJ_ω + w.kinetic·M(q), n × n with n = dof(),
  /// and for order >= 1 its exact derivatives dg[k] = ∂g/∂q_k, for order 2
  /// d2g[k*n+l] = ∂²g/∂q_k∂q_l (see MetricEval in metric.h; calls out->Resize(n, order)).
  /// order in {0, 1, 2}. Thread-safe; allocation-free once `out` is sized (and after the first
  /// call in a thread). Terms with weight 0 cost nothing.
  void WeightedMetric(const VectorRef& q, const MetricWeights& w, int order,
                      MetricEval* out) const override;

  /// The geodesic equation's pieces in O(n²) by recursive algorithms, without ∂g: g(q) (as
  /// WeightedMetric at order 0) and r = −(Σ_j ∂_j g q̇_j) q̇ + ½[q̇ᵀ ∂_m g q̇]_m, so that the
  /// geodesic acceleration a = −Γ(q)(q̇, q̇) solves g a = r. For the kinetic term r = −C(q,q̇)q̇
  /// (RNEA with zero gravity and zero acceleration); for J_vᵀJ_v r = −J_vᵀ(J̇_v q̇); for J_ωᵀJ_ω
  /// r = −J_ωᵀ(J̇_ω q̇). q, qd: dof() entries. g and r are resized to n × n and n.
  /// Always true.
  bool GeodesicForce(const VectorRef& q, const VectorRef& qd, const MetricWeights& w,
                     Eigen::MatrixXd* g, Eigen::VectorXd* r) const override;

  /// Per chain body (the body moved by joint i, with everything fixed to it): its mass (kg),
  /// centre of mass and rotational inertia about the centre of mass, both in the frame of the
  /// child link of joint i. For tests and diagnostics.
  struct BodyInertia {
    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  };
  BodyInertia body_inertia(int i) const;

  /// Collision geometry (robot.h). Bodies: "base" (base_link with everything fixed to it), then
  /// the child link of each chain joint. FindLink knows every link below base_link (links under
  /// locked joints sit on their parent body at q = 0).
  const std::vector<std::string>& body_names() const override { return body_names_; }
  std::optional<LinkFrame> FindLink(std::string_view link) const override;
  void ComputeBodyKinematics(const VectorRef& q, BodyKinematics* out) const override;
  const std::vector<CollisionSphere>& collision_spheres() const override {
    return collision_spheres_;
  }
  const std::vector<std::pair<int, int>>& allowed_body_pairs() const override {
    return allowed_body_pairs_;
  }
  const std::string& collision_note() const override { return collision_note_; }

 private:
  // Chain body i: the child link of chain joint i with every link fixed to it.
  struct Body {
    // Pose of joint i's frame (at q_i = 0) in body i−1's frame (the base frame for i = 0).
    Eigen::Matrix3d rot_fixed;
    Eigen::Vector3d pos_fixed;
    Eigen::Vector3d axis;  // unit, in joint i's frame (= body i's frame)
    bool prismatic = false;
    double mass = 0.0;
    Eigen::Vector3d com;      // body frame
    Eigen::Matrix3d inertia;  // about the centre of mass, body frame
  };
  friend class SpatialArmBuilder;
  SpatialArm() = default;
  // Forward kinematics into ws: body poses, axis twists, J_v, J_ω, the end effector and, with
  // `inertias`, every body's world inertia and the composites.
  void Forward(const VectorRef& q, bool inertias, internal::SpatialArmWorkspace* ws) const;
  // End-effector position, and its orientation into *rotation.
  Eigen::Vector3d EndEffectorPose(const VectorRef& q, Eigen::Matrix3d* rotation) const;

  std::string name_;
  std::string base_link_;
  std::string end_effector_link_;
  std::vector<JointInfo> joints_;
  std::vector<std::string> locked_joints_;
  JointLimits limits_;
  std::vector<Body> bodies_;
  Eigen::Vector3d ee_in_last_ = Eigen::Vector3d::Zero();  // end effector in the last body's frame
  Eigen::Matrix3d ee_rot_in_last_ = Eigen::Matrix3d::Identity();
  std::vector<std::string> body_names_;
  std::vector<std::pair<std::string, LinkFrame>> link_frames_;  // sorted by name
  std::vector<CollisionSphere> collision_spheres_;
  std::vector<std::pair<int, int>> allowed_body_pairs_;
  std::string collision_note_;
};

/// Names of the built-in real arms, embedded in the library: "ur5e", "ur5", "panda", "iiwa14"
/// (core/robots/SOURCES.md gives their provenance and licences).
std::vector<std::string> BuiltinSpatialArmNames();

/// The embedded URDF text of a built-in arm (as parsed by BuiltinSpatialArm); empty for an
/// unknown name. Static storage: the view stays valid for the life of the process.
std::string_view BuiltinSpatialArmUrdf(const std::string& name);

/// A built-in arm, parsed once per process (thread-safe) and shared. End effectors: ur5e and
/// ur5 "tool0", panda "panda_hand_tcp" (fingers closed, counted in M), iiwa14 "iiwa_link_ee".
/// Base: each URDF's root link. iiwa14's reflected rotor inertia (drake:rotor_inertia ·
/// drake:gear_ratio², which Drake adds to M's diagonal) is not included: M is the links' alone.
/// Errors: kInvalidArgument on field "name" for an unknown name (the message lists the known
/// ones).
StatusOr<std::shared_ptr<const SpatialArm>> BuiltinSpatialArm(const std::string& name);

/// A built-in arm's collision spheres as shipped (core/robots/collision/, SOURCES.md there: the
/// Drake sets for panda (66 spheres) and iiwa14 (46), VAMP's for ur5 (23)), link frames; empty for
/// ur5e (no permissively licensed set exists: a request must send its spheres) and for unknown
/// names. BuiltinSpatialArm(name)->collision_spheres() holds the same.
std::vector<CollisionSphere> BuiltinCollisionSpheres(std::string_view name);

/// A built-in arm's allowed self-collision pairs besides adjacent bodies, as pairs of the links
/// that name the bodies (body_names()); BuiltinSpatialArm(name)->allowed_body_pairs() holds them
/// as body indices. Derived by DeriveAllowedBodyPairs (collision.h); see SOURCES.md.
std::vector<std::pair<std::string, std::string>> BuiltinAllowedLinks(std::string_view name);

}  // namespace geodesic
