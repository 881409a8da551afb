#pragma once
// The metric interface and the geometry computed once on top of it for every metric:
// positive-definiteness checks, Christoffel symbols (paper eq. 6) and the geodesic acceleration.
//
// Conventions: configurations q have dim() entries (radians for revolute joints). Derivative
// index k refers to ∂/∂q_k. All matrices are dense Eigen types with dynamic size.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "geodesic/status.h"

namespace geodesic {

class Robot;

using Eigen::MatrixXd;
using Eigen::VectorXd;
using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

/// g(q) and its partial derivatives at one configuration. Reused across evaluations to avoid
/// allocation: Resize() is a no-op when the sizes already match.
struct MetricEval {
  MatrixXd g;                 ///< n×n, symmetric.
  std::vector<MatrixXd> dg;   ///< dg[k] = ∂g/∂q_k, n matrices n×n (filled when order >= 1).
  std::vector<MatrixXd> d2g;  ///< d2g[k*n + l] = ∂²g/∂q_k∂q_l (filled when order >= 2).

  void Resize(int n, int order);
};

/// A Riemannian metric on an open subset of R^n, given in coordinates.
///
/// Contract (in the spirit of ceres::CostFunction):
///  - dim() is fixed for the object's lifetime, >= 1.
///  - Evaluate() is const and thread-safe: one Metric is shared by all requests and threads;
///    per-call scratch lives in the caller's MetricEval.
///  - Evaluate() is called with q.size() == dim() and finite q (callers validate; see
///    ValidateConfiguration). It fills out->g and, for order >= 1, out->dg, and for order >= 2,
///    out->d2g, exactly (analytic derivatives). order <= max_order().
///  - Evaluate() does not check definiteness: g may be singular at some q (workspace boundary).
///    CheckPositiveDefinite() below is the one place that decides, for every metric.
class Metric {
 public:
  virtual ~Metric() = default;

  virtual int dim() const = 0;

  /// Human-readable description, e.g. "kinetic-energy metric of planar 2R arm".
  virtual std::string Describe() const = 0;

  /// Highest derivative order Evaluate() fills exactly. At least 1; 2 enables exact Hessians in
  /// the two-point solver.
  virtual int max_order() const { return 2; }

  virtual void Evaluate(const VectorRef& q, int order, MetricEval* out) const = 0;

  /// If g is rank deficient at every q by construction, says why; for example a planar 3-joint
  /// arm's arc-length metric has rank 2 < 3. std::nullopt for metrics that can be definite.
  virtual std::optional<std::string> StructuralRankDeficiency() const { return std::nullopt; }

  /// The robot this metric is induced by, or nullptr (verification manifolds). Solvers use it
  /// to report end-effector positions along their answers.
  virtual const Robot* robot() const { return nullptr; }

  /// Optional fast path of the geodesic equation: fills g(q) (n×n) and r (n) with g·a = r for the
  /// geodesic acceleration a = −Γ(q)(q̇, q̇), i.e. r = −(Σ_j ∂_j g q̇_j) q̇ + ½[q̇ᵀ ∂_m g q̇]_m, by
  /// an algorithm that needs no ∂g (e.g. recursive dynamics). Returns false when the metric has
  /// none (the default); GeodesicAcceleration() then evaluates ∂g. Same thread-safety and input
  /// contract as Evaluate().
  virtual bool GeodesicForce(const VectorRef& q, const VectorRef& qd, MatrixXd* g,
                             VectorXd* r) const {
    (void)q, (void)qd, (void)g, (void)r;
    return false;
  }
};

using MetricPtr = std::shared_ptr<const Metric>;

/// Largest |q_i| of a configuration (radians, or metres for a prismatic joint). Beyond it a
/// double resolves an angle to no better than 0.125 rad, and a wrap-around count of the
/// difference of two such angles would no longer be exact in a double.
inline constexpr double kMaxCoordinate = 1e15;

/// Checks that q has metric.dim() finite entries within ±kMaxCoordinate. The error names `field`
/// and the index: "q0[2]: is NaN", "q0: expected 2 entries, got 3", "q1[0]: must be within
/// ±1e15, got 1e+300".
Status ValidateConfiguration(const Metric& metric, const VectorRef& q, const std::string& field);
/// The same for a configuration of `expected_size` joints without a metric at hand.
Status ValidateCoordinates(const VectorRef& q, int expected_size, const std::string& field);

/// Checks a vector of expected size with finite entries (velocities, weights, ...).
Status ValidateFiniteVector(const VectorRef& v, int expected_size, const std::string& field);

/// Per-thread scratch for the geometry functions: the metric evaluation and its factorization at
/// the current point. Never share one between threads.
struct GeometryWorkspace {
  MetricEval eval;
  Eigen::LLT<MatrixXd> llt;
  VectorXd tmp;
  long metric_evaluations = 0;  ///< Incremented by every Evaluate() made through this workspace.
};

/// Smallest reciprocal condition number at which g still counts as positive definite.
inline constexpr double kDefaultMinRcond = 1e-12;

/// Evaluates g (order 0) at q and checks that it is symmetric positive definite with
/// reciprocal condition number >= min_rcond. On failure returns kFailedPrecondition naming
/// `field`, the point and the reason, e.g. "arc-length metric of planar 3R arm has rank 2 < 3;
/// use the kinetic, combined or pose metric" or "metric is singular at q = (0.5, 0): rcond 3e-17".
Status CheckPositiveDefinite(const Metric& metric, const VectorRef& q, const std::string& field,
                             GeometryWorkspace* ws, double min_rcond = kDefaultMinRcond);

/// Christoffel symbols of the second kind at q: gamma[i](j, k) = Γ^i_jk. Returns
/// kFailedPrecondition if g(q) is not positive definite.
StatusOr<std::vector<MatrixXd>> ChristoffelSymbols(const Metric& metric, const VectorRef& q);

/// Geodesic acceleration a = -Γ(q)(q̇, q̇), i.e. a^i = -Γ^i_jk q̇^j q̇^k, computed without forming Γ:
/// g a = -(Σ_j ∂_j g q̇_j) q̇ + ½ [q̇ᵀ ∂_m g q̇]_m. Uses ws (order-1 evaluation + Cholesky).
/// Returns false if g is not numerically positive definite at q (then *acc is unspecified);
/// *rcond receives the reciprocal condition estimate of g when not null.
bool GeodesicAcceleration(const Metric& metric, const VectorRef& q, const VectorRef& qd,
                          GeometryWorkspace* ws, VectorXd* acc, double* rcond = nullptr);

/// q̇ᵀ g(q) q̇ (the squared metric speed).
double MetricSpeedSquared(const Metric& metric, const VectorRef& q, const VectorRef& qd,
                          GeometryWorkspace* ws);

/// Reciprocal condition estimate of an SPD matrix from its Cholesky factor (min/max of diag(L)²).
double CholeskyRcond(const Eigen::LLT<MatrixXd>& llt);

}  // namespace geodesic
