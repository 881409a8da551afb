// Paths of answers as piecewise polynomials in s: quintic Hermite between the steps of an
// integrated geodesic, a C² cubic spline through the nodes of a discrete one.

#include "geodesic/geodesic_path.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.h"
#include "geodesic/integrator.h"
#include "integrate/geodesic_ode.h"

namespace geodesic {
namespace {

// Pieces on [knots[i], knots[i+1]]: q(s) = Σ_k c_ik τ^k, τ = (s − knots[i]) / h_i, k = 0..5.
class PiecewisePolynomialPath final : public GeometricPath {
 public:
  static constexpr int kTerms = 6;

  PiecewisePolynomialPath(int n, std::vector<double> knots)
      : n_(n), knots_(std::move(knots)), coefficients_(n, kTerms * (knots_.size() - 1)) {
    coefficients_.setZero();
  }

  int dim() const override { return n_; }

  /// Column block of piece i: n × 6, column k the coefficient of τ^k.
  auto Piece(size_t i) {
    return coefficients_.middleCols(static_cast<Eigen::Index>(kTerms * i), kTerms);
  }

  void Evaluate(double s, VectorXd* q, VectorXd* dq, VectorXd* ddq) const override {
    double tau = 0.0, h = 1.0;
    const auto c = Locate(s, &tau, &h);
    if (q != nullptr) {
      *q = c.col(5);
      for (int k = 4; k >= 0; --k) *q = *q * tau + c.col(k);
    }
    if (dq != nullptr) {
      *dq = 5.0 * c.col(5);
      for (int k = 4; k >= 1; --k) *dq = *dq * tau + static_cast<double>(k) * c.col(k);
      *dq /= h;
    }
    if (ddq != nullptr) {
      *ddq = 20.0 * c.col(5);
      for (int k = 4; k >= 2; --k) *ddq = *ddq * tau + static_cast<double>(k * (k - 1)) * c.col(k);
      *ddq /= h * h;
    }
  }

  bool EvaluateThirdDerivative(double s, VectorXd* dddq) const override {
    double tau = 0.0, h = 1.0;
    const auto c = Locate(s, &tau, &h);
    *dddq = (60.0 * tau * tau) * c.col(5) + (24.0 * tau) * c.col(4) + 6.0 * c.col(3);
    *dddq /= h * h * h;
    return true;
  }

 private:
  using ConstPiece = Eigen::Block<const Eigen::MatrixXd, Eigen::Dynamic, Eigen::Dynamic, true>;
  ConstPiece Locate(double s, double* tau, double* h) const {
    const size_t pieces = knots_.size() - 1;
    s = std::clamp(s, knots_.front(), knots_.back());
    const auto it = std::upper_bound(knots_.begin(), knots_.end(), s);
    size_t i = it == knots_.begin() ? 0 : static_cast<size_t>(it - knots_.begin()) - 1;
    i = std::min(i, pieces - 1);
    *h = knots_[i + 1] - knots_[i];
    *tau = (s - knots_[i]) / *h;
    return coefficients_.middleCols(static_cast<Eigen::Index>(kTerms * i), kTerms);
  }

  int n_;
  std::vector<double> knots_;
  Eigen::MatrixXd coefficients_;
};

}  // namespace

StatusOr<GeometricPathPtr> MakeGeodesicPath(const Metric& metric, const VectorRef& q0,
                                            const VectorRef& v0, const StopSignal* stop) {
  const int n = metric.dim();
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q0, "q0"));
  GEODESIC_RETURN_IF_ERROR(ValidateFiniteVector(v0, n, "v0"));
  internal::GeodesicOde ode(metric, internal::kGeodesicMinRcond, /*with_variational=*/false);
  std::vector<double> knots = {0.0};
  std::vector<VectorXd> states = {ode.InitialState(q0, v0)};
  const StepObserver observer = [&](const Dopri5Step& step) {
    knots.push_back(step.t1);
    states.push_back(step.Interpolate(step.t1));
    return true;
  };
  Dopri5Options options;
  options.rtol = 1e-12;
  options.atol = 1e-14;
  options.max_steps = 100'000;
  options.stop = stop;
  const Dopri5Result r = IntegrateDopri5(ode.AsRhs(), 0.0, states.front(), 1.0, options, observer);
  if (r.status == Dopri5Status::kCancelled) return Status(StatusCode::kCancelled, "", "cancelled");
  if (r.status == Dopri5Status::kDeadline) {
    return Status(StatusCode::kDeadlineExceeded, "", "deadline exceeded");
  }
  if (r.status != Dopri5Status::kCompleted || r.t_reached < 1.0) {
    return FailedPreconditionError("v0", "the geodesic cannot be integrated over s in [0, 1]: " +
                                             std::string(Dopri5StatusDescription(r.status)) +
                                             " at s = " + internal::FormatDouble(r.t_reached));
  }
  states.back() = r.y;  // the accepted end state itself
  knots.back() = 1.0;
  // q'' at every step end, exactly (the interpolant only reproduces it there).
  std::vector<VectorXd> accelerations(states.size());
  VectorXd ydot;
  for (size_t i = 0; i < states.size(); ++i) {
    if (!ode(states[i], &ydot)) {
      return FailedPreconditionError("v0", "the metric is singular along the geodesic");
    }
    accelerations[i] = ydot.tail(n);
  }
  auto path = std::make_shared<PiecewisePolynomialPath>(n, knots);
  for (size_t i = 0; i + 1 < states.size(); ++i) {
    const double h = knots[i + 1] - knots[i];
    const VectorXd p0 = states[i].head(n), p1 = states[i + 1].head(n);
    const VectorXd d0 = h * states[i].tail(n), d1 = h * states[i + 1].tail(n);
    const VectorXd a0 = (h * h) * accelerations[i], a1 = (h * h) * accelerations[i + 1];
    auto c = path->Piece(i);
    c.col(0) = p0;
    c.col(1) = d0;
    c.col(2) = 0.5 * a0;
    // The quintic with these values, slopes and curvatures at τ = 0 and τ = 1.
    const VectorXd P = p1 - p0 - d0 - 0.5 * a0, V = d1 - d0 - a0, A = a1 - a0;
    c.col(3) = 10.0 * P - 4.0 * V + 0.5 * A;
    c.col(4) = -15.0 * P + 7.0 * V - A;
    c.col(5) = 6.0 * P - 3.0 * V + 0.5 * A;
  }
  return GeometricPathPtr(std::move(path));
}

StatusOr<GeometricPathPtr> MakeNodePath(const std::vector<VectorXd>& nodes) {
  if (nodes.size() < 2) return InvalidArgumentError("nodes", "need at least 2 nodes");
  const int n = static_cast<int>(nodes.front().size());
  for (size_t k = 0; k < nodes.size(); ++k) {
    GEODESIC_RETURN_IF_ERROR(ValidateFiniteVector(nodes[k], n, "nodes[" + std::to_string(k) + "]"));
  }
  const int segments = static_cast<int>(nodes.size()) - 1;
  std::vector<double> knots(static_cast<size_t>(segments) + 1);
  for (int k = 0; k <= segments; ++k)
    knots[static_cast<size_t>(k)] = static_cast<double>(k) / segments;
  auto path = std::make_shared<PiecewisePolynomialPath>(n, knots);
  const double h = 1.0 / segments;
  const auto node = [&](int k) -> const VectorXd& { return nodes[static_cast<size_t>(k)]; };
  if (segments == 1) {
    auto c = path->Piece(0);
    c.col(0) = node(0);
    c.col(1) = node(1) - node(0);
    return GeometricPathPtr(std::move(path));
  }
  // Clamped spline: end slopes from second-order one-sided differences; the second derivatives
  // m_k at the nodes solve the tridiagonal system (Thomas algorithm), one column per joint.
  const VectorXd slope0 = (-3.0 * node(0) + 4.0 * node(1) - node(2)) / (2.0 * h);
  const VectorXd slope1 =
      (3.0 * node(segments) - 4.0 * node(segments - 1) + node(segments - 2)) / (2.0 * h);
  const int m = segments + 1;
  std::vector<VectorXd> rhs;
  rhs.reserve(static_cast<size_t>(m));
  rhs.push_back(6.0 / h * ((node(1) - node(0)) / h - slope0));
  for (int k = 1; k < segments; ++k) {
    rhs.push_back(6.0 / (h * h) * (node(k + 1) - 2.0 * node(k) + node(k - 1)));
  }
  rhs.push_back(6.0 / h * (slope1 - (node(segments) - node(segments - 1)) / h));
  // Forward elimination (sub-diagonal 1), then back substitution: rhs becomes m_k.
  // Sub- and super-diagonal are all 1; the diagonal is 2 at the ends and 4 inside. pivot[k] is
  // the diagonal after elimination.
  std::vector<double> pivot;
  pivot.reserve(static_cast<size_t>(m));
  pivot.push_back(2.0);
  for (int k = 1; k < m; ++k) {
    const double w = 1.0 / pivot.back();
    pivot.push_back((k == m - 1 ? 2.0 : 4.0) - w);
    rhs[static_cast<size_t>(k)] -= w * rhs[static_cast<size_t>(k - 1)];
  }
  rhs[static_cast<size_t>(m - 1)] /= pivot.back();
  for (int k = m - 2; k >= 0; --k) {
    rhs[static_cast<size_t>(k)] = (rhs[static_cast<size_t>(k)] - rhs[static_cast<size_t>(k + 1)]) /
                                  pivot[static_cast<size_t>(k)];
  }
  for (int k = 0; k < segments; ++k) {
    const VectorXd& m0 = rhs[static_cast<size_t>(k)];
    const VectorXd& m1 = rhs[static_cast<size_t>(k + 1)];
    auto c = path->Piece(static_cast<size_t>(k));
    // On [s_k, s_k+1] in τ: q = q_k + τ(Δ − h²(2m0 + m1)/6) + τ² h² m0/2 + τ³ h²(m1 − m0)/6.
    c.col(0) = node(k);
    c.col(1) = node(k + 1) - node(k) - (h * h / 6.0) * (2.0 * m0 + m1);
    c.col(2) = (0.5 * h * h) * m0;
    c.col(3) = (h * h / 6.0) * (m1 - m0);
  }
  return GeometricPathPtr(std::move(path));
}

}  // namespace geodesic
