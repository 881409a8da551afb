#pragma once
// The paper's planar serial arm: n revolute joints, point masses at the link tips.

#include <memory>
#include <string>
#include <vector>

#include "geodesic/robot.h"

namespace geodesic {

/// Planar serial arm of n revolute joints, link lengths l_i and a point mass m_i at each link tip
/// (the paper's model, Fig. 1 and 7). Joint angles are relative: link i points at θ_1 + … + θ_i.
/// Joints rotate about z; the arm moves in the x-y plane.
class PlanarArm final : public Robot {
 public:
  /// Largest supported number of joints (scratch lives on the stack in the hot path).
  static constexpr int kMaxJoints = 64;

  /// Validates: 1 <= n <= kMaxJoints, link_lengths.size() == tip_masses.size(), all finite and
  /// > 0. Errors (kInvalidArgument) name "link_lengths[i]" / "tip_masses[i]". Joints are periodic
  /// and unbounded unless limits are given (validated; fields "limits.lower[i]", ...).
  static StatusOr<std::shared_ptr<const PlanarArm>> Create(std::string name,
                                                           std::vector<double> link_lengths,
                                                           std::vector<double> tip_masses);
  static StatusOr<std::shared_ptr<const PlanarArm>> Create(std::string name,
                                                           std::vector<double> link_lengths,
                                                           std::vector<double> tip_masses,
                                                           JointLimits limits);

  const std::string& name() const override { return name_; }
  int dof() const override { return static_cast<int>(lengths_.size()); }
  int task_dim() const override { return 2; }
  int rotation_dim() const override { return 1; }
  const std::vector<JointInfo>& joints() const override { return joints_; }
  const JointLimits& limits() const override { return limits_; }
  const std::vector<double>& lengths() const { return lengths_; }
  const std::vector<double>& masses() const { return masses_; }

  Eigen::Vector3d EndEffectorPosition(const VectorRef& q) const override;
  /// Position of the tip of link i (0-based), z = 0.
  Eigen::Vector3d TipPosition(const VectorRef& q, int link) const;
  std::vector<Eigen::Vector3d> ChainPoints(const VectorRef& q) const override;
  void EndEffectorJacobian(const VectorRef& q, Eigen::Matrix3Xd* jv,
                           Eigen::Matrix3Xd* jw) const override;
  /// One closed-form pass (see planar_arm.cc). J_ω = (1, …, 1) on the z row, so the rotation
  /// term is the constant w.rotation·11ᵀ.
  void WeightedMetric(const VectorRef& q, const MetricWeights& w, int order,
                      MetricEval* out) const override;

  /// Collision geometry (robot.h): bodies "base", "link1" .. "link<n>"; link i's frame has its
  /// origin at joint i and its x axis along the link (its tip at (l_i, 0, 0)). A planar arm has
  /// no spheres of its own: a request gives them, or a radius per link (scene.h).
  const std::vector<std::string>& body_names() const override { return body_names_; }
  std::optional<LinkFrame> FindLink(std::string_view link) const override;
  void ComputeBodyKinematics(const VectorRef& q, BodyKinematics* out) const override;
  const std::vector<CollisionSphere>& collision_spheres() const override { return no_spheres_; }
  const std::vector<std::pair<int, int>>& allowed_body_pairs() const override { return no_pairs_; }
  const std::string& collision_note() const override { return no_note_; }

 private:
  PlanarArm(std::string name, std::vector<double> lengths, std::vector<double> masses,
            JointLimits limits);
  // g_ab = Σ_{j>=a, k>=b} w_max(j,k) l_j l_k cos(φ_j − φ_k) for per-tip weights w.
  void TipWeightedMetric(const VectorRef& q, const double* weights, int order,
                         MetricEval* out) const;

  std::string name_;
  std::vector<double> lengths_;
  std::vector<double> masses_;
  JointLimits limits_;
  std::vector<JointInfo> joints_;
  std::vector<std::string> body_names_;
  std::vector<CollisionSphere> no_spheres_;
  std::vector<std::pair<int, int>> no_pairs_;
  std::string no_note_;
};

/// The paper's arms: "planar2r" and "planar3r", unit lengths and unit tip masses.
std::shared_ptr<const PlanarArm> PaperPlanar2R();
std::shared_ptr<const PlanarArm> PaperPlanar3R();

}  // namespace geodesic
