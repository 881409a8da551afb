#pragma once
// Robots and the metrics they induce on joint space.
//
// A Robot is an immutable kinematic/inertial model shared by all requests. It knows how to
// evaluate its two physical metrics, with exact derivatives:
//  - the arc-length metric G(q) = J_eeᵀ J_ee (J_ee: translational Jacobian of the end effector),
//  - the kinetic-energy metric M(q) (the joint-space inertia matrix).
// The metric classes (ArcLengthMetric, KineticMetric, CombinedMetric) wrap a Robot and implement
// the Metric interface, so everything downstream (Christoffel symbols, shooting, two-point
// solver) is written once. A spatial URDF arm is another Robot subclass; nothing else changes.

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/status.h"

namespace geodesic {

/// Per-joint bounds (radians for revolute joints). ±infinity means unbounded.
struct JointLimits {
  VectorXd lower;
  VectorXd upper;
  /// True for joints whose configuration is the same modulo 2π (revolute without limits).
  std::vector<bool> periodic;

  static JointLimits Unbounded(int n, bool periodic);
  bool IsBounded(int joint) const;
  /// Checks sizes, lower <= upper, no NaN. Fields are named "<prefix>.lower[i]" etc.
  Status Validate(int n, const std::string& prefix) const;
  /// Checks lower <= q <= upper; returns kOutOfRange naming field[i] otherwise.
  Status Contains(const VectorRef& q, const std::string& field) const;
};

/// A serial manipulator model.
class Robot {
 public:
  virtual ~Robot() = default;

  virtual const std::string& name() const = 0;
  virtual int dof() const = 0;
  /// Dimension of the end-effector position used by the arc-length metric (2 planar, 3 spatial).
  virtual int task_dim() const = 0;
  virtual const JointLimits& limits() const = 0;

  /// End-effector position (x, y, z); planar arms have z = 0. q has dof() entries.
  virtual Eigen::Vector3d EndEffectorPosition(const VectorRef& q) const = 0;

  /// G(q) = J_eeᵀJ_ee and derivatives up to `order` (<= 2).
  virtual void ArcLengthMetric(const VectorRef& q, int order, MetricEval* out) const = 0;
  /// M(q) and derivatives up to `order` (<= 2).
  virtual void KineticMetric(const VectorRef& q, int order, MetricEval* out) const = 0;
  /// Highest exact derivative order of the two metric evaluations.
  virtual int max_metric_order() const { return 2; }
  /// c·G(q) + d·M(q) and derivatives up to `order` (<= 2). The default evaluates both metrics
  /// (the second into thread-local scratch) and adds them; subclasses may fuse the two passes.
  virtual void CombinedMetric(const VectorRef& q, double c, double d, int order,
                              MetricEval* out) const;
};

using RobotPtr = std::shared_ptr<const Robot>;

/// Planar serial arm of n revolute joints, link lengths l_i and a point mass m_i at each link tip
/// (the paper's model, Fig. 1 and 7). Joint angles are relative: link i points at θ_1 + … + θ_i.
class PlanarArm final : public Robot {
 public:
  /// Largest supported number of joints (scratch lives on the stack in the hot path).
  static constexpr int kMaxJoints = 64;

  /// Validates: 1 <= n <= kMaxJoints, lengths.size() == masses.size(), all finite and > 0.
  /// Errors name "lengths[i]" / "masses[i]" (kInvalidArgument). Joints are periodic and
  /// unbounded unless limits are given (validated with prefix "limits").
  static StatusOr<std::shared_ptr<const PlanarArm>> Create(std::string name,
                                                           std::vector<double> lengths,
                                                           std::vector<double> masses);
  static StatusOr<std::shared_ptr<const PlanarArm>> Create(std::string name,
                                                           std::vector<double> lengths,
                                                           std::vector<double> masses,
                                                           JointLimits limits);

  const std::string& name() const override { return name_; }
  int dof() const override { return static_cast<int>(lengths_.size()); }
  int task_dim() const override { return 2; }
  const JointLimits& limits() const override { return limits_; }
  const std::vector<double>& lengths() const { return lengths_; }
  const std::vector<double>& masses() const { return masses_; }

  Eigen::Vector3d EndEffectorPosition(const VectorRef& q) const override;
  /// Position of the tip of link i (0-based), z = 0.
  Eigen::Vector3d TipPosition(const VectorRef& q, int link) const;
  void ArcLengthMetric(const VectorRef& q, int order, MetricEval* out) const override;
  void KineticMetric(const VectorRef& q, int order, MetricEval* out) const override;
  /// One fused pass with per-pair weights c + d·(tail mass).
  void CombinedMetric(const VectorRef& q, double c, double d, int order,
                      MetricEval* out) const override;

 private:
  // g_ab = Σ_{j>=a, k>=b} w_max(j,k) l_j l_k cos(φ_j − φ_k) for the given weights w.
  void WeightedMetric(const VectorRef& q, const double* weights, int order, MetricEval* out) const;
  PlanarArm(std::string name, std::vector<double> lengths, std::vector<double> masses,
            JointLimits limits);
  std::string name_;
  std::vector<double> lengths_;
  std::vector<double> masses_;
  JointLimits limits_;
};

/// The paper's arms: "planar2r" and "planar3r", unit lengths and unit tip masses.
std::shared_ptr<const PlanarArm> PaperPlanar2R();
std::shared_ptr<const PlanarArm> PaperPlanar3R();

/// Which physical metric to put on a robot's joint space.
enum class MetricKind { kArcLength, kKinetic, kCombined };

/// Description of a metric choice; c and d are used only for kCombined (paper eq. 12).
struct MetricSpec {
  MetricKind kind = MetricKind::kKinetic;
  double c = 1.0;  ///< weight of the arc-length metric
  double d = 1.0;  ///< weight of the kinetic-energy metric
  /// Checks c, d finite, >= 0, and c + d > 0. Fields "metric.c", "metric.d".
  Status Validate() const;
};

/// Builds the metric for a robot. kCombined gives c·G + d·M (paper eq. 12–14).
/// Errors: kInvalidArgument for a null robot ("robot") or an invalid spec ("metric.c", ...).
/// An arc-length metric on a redundant robot (dof > task_dim) is constructible; its
/// StructuralRankDeficiency() makes CheckPositiveDefinite (hence Shoot) fail with
/// kFailedPrecondition, e.g. "arc-length metric of a planar 3-joint arm has rank 2 < 3; use the
/// kinetic or combined metric". The same holds for kCombined with d = 0.
StatusOr<MetricPtr> MakeRobotMetric(RobotPtr robot, const MetricSpec& spec);

/// Verification manifolds with closed-form geodesics and distances.
/// Unit sphere in coordinates (θ, φ): g = diag(1, sin²θ), valid for 0 < θ < π.
MetricPtr MakeSphereMetric();
/// Great-circle distance between (θ, φ) points of the unit sphere.
double SphereDistance(const VectorRef& a, const VectorRef& b);
/// Poincaré half-plane (x, y), y > 0: g = I / y².
MetricPtr MakePoincareMetric();
/// Hyperbolic distance: arccosh(1 + |a-b|² / (2 a_y b_y)).
double PoincareDistance(const VectorRef& a, const VectorRef& b);

}  // namespace geodesic
