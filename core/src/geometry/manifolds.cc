// Verification manifolds with closed-form geodesics: the unit sphere and the Poincaré half-plane.

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "geodesic/manifolds.h"

namespace geodesic {

namespace {

// g = diag(1, sin²θ) in (θ, φ).
class SphereMetric final : public Metric {
 public:
  int dim() const override { return 2; }
  std::string Describe() const override { return "unit-sphere metric in (theta, phi)"; }
  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    out->Resize(2, order);
    const double s = std::sin(q[0]), c = std::cos(q[0]);
    out->g << 1.0, 0.0, 0.0, s * s;
    if (order >= 1) {
      out->dg[0] << 0.0, 0.0, 0.0, 2.0 * s * c;  // d(sin²θ)/dθ = sin 2θ
      out->dg[1].setZero();
    }
    if (order >= 2) {
      out->d2g[0] << 0.0, 0.0, 0.0, 2.0 * (c * c - s * s);  // d²/dθ² = 2 cos 2θ
      out->d2g[1].setZero();
      out->d2g[2].setZero();
      out->d2g[3].setZero();
    }
  }
};

// g = I / y² in (x, y), y > 0.
class PoincareMetric final : public Metric {
 public:
  int dim() const override { return 2; }
  std::string Describe() const override { return "Poincare half-plane metric in (x, y)"; }
  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    out->Resize(2, order);
    const double y = q[1];
    const double inv2 = 1.0 / (y * y);
    out->g.setIdentity();
    out->g *= inv2;
    if (order >= 1) {
      out->dg[0].setZero();
      out->dg[1].setIdentity();
      out->dg[1] *= -2.0 * inv2 / y;
    }
    if (order >= 2) {
      out->d2g[0].setZero();
      out->d2g[1].setZero();
      out->d2g[2].setZero();
      out->d2g[3].setIdentity();
      out->d2g[3] *= 6.0 * inv2 * inv2;
    }
  }
};

Eigen::Vector3d SpherePoint(const VectorRef& q) {
  return {std::sin(q[0]) * std::cos(q[1]), std::sin(q[0]) * std::sin(q[1]), std::cos(q[0])};
}

}  // namespace

MetricPtr MakeSphereMetric() { return std::make_shared<SphereMetric>(); }
MetricPtr MakePoincareMetric() { return std::make_shared<PoincareMetric>(); }

double SphereDistance(const VectorRef& a, const VectorRef& b) {
  // atan2 of |a×b| and a·b is accurate for both tiny and near-antipodal separations.
  const Eigen::Vector3d pa = SpherePoint(a), pb = SpherePoint(b);
  return std::atan2(pa.cross(pb).norm(), pa.dot(pb));
}

double PoincareDistance(const VectorRef& a, const VectorRef& b) {
  // arccosh(1 + x) = log1p(x + sqrt(x (x + 2))) keeps precision for small x.
  const double x = (a - b).squaredNorm() / (2.0 * a[1] * b[1]);
  return std::log1p(x + std::sqrt(x * (x + 2.0)));
}

}  // namespace geodesic
