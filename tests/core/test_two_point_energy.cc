// The two-point solver's discrete energy: gradient and block-tridiagonal Hessian against finite
// differences, Ipopt's own derivative checker, and the midpoint rule's second order.

#include <cmath>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "core/test_util.h"
#include "geodesic/baseline.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "two_point/energy.h"
#include "two_point/ipopt.h"

namespace geodesic {
namespace {

using internal::DiscreteEnergy;
using testing::RandomVector;
using testing::SeededRng;

MetricPtr Kinetic2R() { return *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic}); }
MetricPtr Combined3R() {
  return *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1.0, 1.0});
}

struct NamedMetric {
  const char* name;
  MetricPtr metric;
};

std::vector<NamedMetric> Metrics() {
  return {{"kinetic2r", Kinetic2R()}, {"combined3r", Combined3R()}, {"sphere", MakeSphereMetric()}};
}

// Random nodes near a straight line, away from the sphere's coordinate poles.
VectorXd RandomNodes(std::mt19937_64& rng, int n, int segments) {
  const VectorXd a = RandomVector(rng, n, 0.6, 1.2), b = RandomVector(rng, n, 1.6, 2.4);
  VectorXd x(n * (segments + 1));
  for (int k = 0; k <= segments; ++k) {
    const double t = static_cast<double>(k) / segments;
    x.segment(k * n, n) = (1 - t) * a + t * b + RandomVector(rng, n, -0.05, 0.05);
  }
  return x;
}

TEST(TwoPointEnergy, GradientMatchesCentralDifferences) {
  auto rng = SeededRng(20261213);
  for (const NamedMetric& m : Metrics()) {
    SCOPED_TRACE(m.name);
    const int n = m.metric->dim(), segments = 7;
    const VectorXd x = RandomNodes(rng, n, segments);
    DiscreteEnergy energy(*m.metric, segments);
    energy.SetNodes(x);
    VectorXd grad;
    energy.Gradient(&grad);
    ASSERT_EQ(grad.size(), x.size());
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      VectorXd xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      energy.SetNodes(xp);
      const double ep = energy.Energy();
      energy.SetNodes(xm);
      const double em = energy.Energy();
      EXPECT_NEAR(grad[i], (ep - em) / (2 * h), 1e-7 * std::max(1.0, std::abs(grad[i])))
          << "component " << i;
    }
  }
}

TEST(TwoPointEnergy, HessianBlocksMatchDifferencesOfTheGradient) {
  auto rng = SeededRng(7);
  for (const NamedMetric& m : Metrics()) {
    SCOPED_TRACE(m.name);
    const int n = m.metric->dim(), segments = 5;
    const int size = n * (segments + 1);
    const VectorXd x = RandomNodes(rng, n, segments);
    DiscreteEnergy energy(*m.metric, segments);
    energy.SetNodes(x);
    // Assemble the dense Hessian from the segment blocks.
    MatrixXd hess = MatrixXd::Zero(size, size);
    const auto& blocks = energy.Hessian();
    for (int k = 0; k < segments; ++k) {
      hess.block(k * n, k * n, n, n) += blocks[k].aa;
      hess.block((k + 1) * n, (k + 1) * n, n, n) += blocks[k].bb;
      hess.block((k + 1) * n, k * n, n, n) += blocks[k].ba;
      hess.block(k * n, (k + 1) * n, n, n) += blocks[k].ba.transpose();
    }
    const double h = 1e-6;
    MatrixXd fd(size, size);
    for (int j = 0; j < size; ++j) {
      VectorXd xp = x, xm = x, gp(size), gm(size);
      xp[j] += h;
      xm[j] -= h;
      energy.SetNodes(xp);
      energy.Gradient(&gp);
      energy.SetNodes(xm);
      energy.Gradient(&gm);
      fd.col(j) = (gp - gm) / (2 * h);
    }
    double worst = 0.0, scale = 1.0;
    for (int i = 0; i < size; ++i) {
      for (int j = 0; j < size; ++j) {
        worst = std::max(worst, std::abs(hess(i, j) - fd(i, j)));
        scale = std::max(scale, std::abs(fd(i, j)));
      }
    }
    EXPECT_LT(worst / scale, 1e-7);
    // Block tridiagonal: nothing couples nodes two apart.
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) EXPECT_LT(std::abs(fd(2 * n + i, j)), 1e-9);
    }
  }
}

// A metric whose first derivative is deliberately wrong by 30%: the negative control that shows
// the derivative-checker report is parsed, not assumed clean.
class WrongDerivativeMetric final : public Metric {
 public:
  explicit WrongDerivativeMetric(MetricPtr base) : base_(std::move(base)) {}
  int dim() const override { return base_->dim(); }
  std::string Describe() const override { return "metric with wrong derivatives"; }
  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    base_->Evaluate(q, order, out);
    if (order >= 1) out->dg[1] *= 1.3;  // g of the 2R arm depends on q_2 only
  }

 private:
  MetricPtr base_;
};

internal::IpoptRun RunChecker(const Metric& metric, std::mt19937_64& rng) {
  const int n = metric.dim(), segments = 6;
  internal::EnergyProblem p;
  p.metric = &metric;
  p.segments = segments;
  const VectorXd x = RandomNodes(rng, n, segments);
  for (int k = 0; k <= segments; ++k) p.start.push_back(x.segment(k * n, n));
  p.q0 = p.start.front();
  p.q1 = p.start.back();
  p.lower = VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  p.upper = VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  const SolveControl control;
  internal::IterationMonitor monitor(control);
  internal::IpoptSettings s;
  s.derivative_test = true;
  s.max_iterations = 1;
  s.monitor = &monitor;
  return internal::SolveEnergyWithIpopt(p, s);
}

TEST(TwoPointIpopt, PassesIpoptSecondOrderDerivativeChecker) {
  auto rng = SeededRng(99);
  for (const NamedMetric& m : Metrics()) {
    SCOPED_TRACE(m.name);
    const internal::IpoptRun run = RunChecker(*m.metric, rng);
    EXPECT_EQ(run.derivative_errors, 0) << run.journal;
  }
}

TEST(TwoPointIpopt, DerivativeCheckerCatchesAWrongGradient) {
  auto rng = SeededRng(99);
  const WrongDerivativeMetric wrong(Kinetic2R());
  const internal::IpoptRun run = RunChecker(wrong, rng);
  EXPECT_GT(run.derivative_errors, 0) << run.journal;
}

// The midpoint rule is second order: on a fixed smooth curve (the joint-space straight line) the
// discrete energy approaches the exact integral (Gauss–Legendre baseline) 4× closer per doubling.
TEST(TwoPointEnergy, MidpointRuleIsSecondOrder) {
  const MetricPtr metric = Kinetic2R();
  VectorXd q0(2), q1(2);
  q0 << std::numbers::pi / 6, 2 * std::numbers::pi / 3;
  q1 << -1.0, 0.6;
  const BaselineResult exact = *JointInterpolationBaseline(*metric, q0, q1, 2, 64);
  std::vector<double> errors;
  for (int segments : {8, 16, 32, 64}) {
    VectorXd x(2 * (segments + 1));
    for (int k = 0; k <= segments; ++k) {
      const double t = static_cast<double>(k) / segments;
      x.segment(2 * k, 2) = (1 - t) * q0 + t * q1;
    }
    DiscreteEnergy energy(*metric, segments);
    energy.SetNodes(x);
    errors.push_back(std::abs(energy.Energy() - exact.energy));
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_NEAR(errors[i - 1] / errors[i], 4.0, 0.3) << "step " << i;
  }
}

}  // namespace
}  // namespace geodesic
