// The two-point solver with constraints: active joint limits, pinned via configurations and
// wrap-around of periodic joints.

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "core/solver_args.h"
#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/two_point.h"
#include "two_point/energy.h"

namespace geodesic {
namespace {

using testing::SolveArgs;
using testing::SolveTwoPoint;

using std::numbers::pi;
using testing::IsOk;
using testing::Vec;

MetricPtr Kinetic2R() { return *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic}); }

struct DiscreteMeasures {
  double energy, length;
};

DiscreteMeasures Measure(const Metric& metric, const std::vector<VectorXd>& nodes) {
  const int n = metric.dim(), segments = static_cast<int>(nodes.size()) - 1;
  VectorXd x(n * (segments + 1));
  for (int k = 0; k <= segments; ++k) x.segment(k * n, n) = nodes[static_cast<size_t>(k)];
  internal::DiscreteEnergy e(metric, segments);
  e.SetNodes(x);
  return {e.Energy(), e.Length()};
}

std::vector<VectorXd> Clip(std::vector<VectorXd> nodes, const JointLimits& limits) {
  for (VectorXd& q : nodes) q = q.cwiseMax(limits.lower).cwiseMin(limits.upper);
  return nodes;
}

// Moving the shoulder under the kinetic metric makes the elbow swing out and back. A limit on
// the elbow at half that swing becomes active.
TEST(TwoPointLimits, ActiveLimitIsRespectedReportedAndOptimal) {
  const MetricPtr metric = Kinetic2R();
  const VectorXd q0 = Vec({0.0, 0.8}), q1 = Vec({2.5, 0.8});
  SolveArgs options;
  options.nodes = 48;
  const auto free = SolveTwoPoint(*metric, q0, q1, options);
  ASSERT_THAT(free, IsOk());
  ASSERT_TRUE(free->polish_succeeded);
  double swing = 0.0;
  for (const VectorXd& q : free->nodes) {
    if (std::abs(q[1] - 0.8) > std::abs(swing)) swing = q[1] - 0.8;
  }
  ASSERT_GT(std::abs(swing), 0.05) << "the test case needs an elbow swing";
  JointLimits limits = JointLimits::Unbounded(2, false);
  if (swing > 0) {
    limits.upper[1] = 0.8 + 0.5 * swing;
  } else {
    limits.lower[1] = 0.8 + 0.5 * swing;
  }
  options.limits = limits;
  const auto r = SolveTwoPoint(*metric, q0, q1, options);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
  EXPECT_TRUE(r->constrained);
  EXPECT_FALSE(r->polish_succeeded);
  EXPECT_TRUE(std::isfinite(r->discretization_error));
  bool touches = false;
  for (const VectorXd& q : r->nodes) {
    EXPECT_GE(q[1], limits.lower[1] - 1e-12);
    EXPECT_LE(q[1], limits.upper[1] + 1e-12);
    touches = touches || std::abs(q[1] - (0.8 + 0.5 * swing)) < 1e-6;
  }
  EXPECT_TRUE(touches);
  const DiscreteMeasures best = Measure(*metric, r->nodes);
  EXPECT_NEAR(best.energy, r->energy, 1e-12 * best.energy);
  // Feasible alternatives: the joint-space straight line, the free geodesic clipped to the
  // limits, and seeded random feasible perturbations of the answer.
  EXPECT_LT(r->length, r->baseline.length);
  const DiscreteMeasures clipped = Measure(*metric, Clip(free->nodes, limits));
  EXPECT_LT(best.energy, clipped.energy);
  EXPECT_LT(best.length, clipped.length);
  auto rng = testing::SeededRng(4242);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<VectorXd> other = r->nodes;
    for (size_t k = 1; k + 1 < other.size(); ++k) {
      for (int i = 0; i < 2; ++i) other[k][i] += noise(rng);
    }
    const DiscreteMeasures m = Measure(*metric, Clip(other, limits));
    EXPECT_LT(best.energy, m.energy) << "trial " << trial;
    EXPECT_LT(best.length, m.length * (1 + 1e-9)) << "trial " << trial;
  }
}

TEST(TwoPointLimits, InactiveLimitsStillPolish) {
  const MetricPtr metric = Kinetic2R();
  JointLimits limits = JointLimits::Unbounded(2, false);
  limits.lower << -3.0, -3.0;
  limits.upper << 3.0, 3.0;
  SolveArgs options;
  options.limits = limits;
  const auto r = SolveTwoPoint(*metric, Vec({0.1, 0.5}), Vec({0.9, 1.4}), options);
  ASSERT_THAT(r, IsOk());
  EXPECT_FALSE(r->constrained);
  EXPECT_TRUE(r->polish_succeeded) << r->message;
}

TEST(TwoPointVias, ViaIsPinnedAndEachLegIsTheFreeDiscreteGeodesic) {
  const MetricPtr metric = Kinetic2R();
  const VectorXd q0 = Vec({0.0, 0.5}), via = Vec({1.0, 1.5}), q1 = Vec({0.4, 2.2});
  SolveArgs options;
  options.nodes = 40;
  options.vias = {{20, via}};
  const auto r = SolveTwoPoint(*metric, q0, q1, options);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
  EXPECT_FALSE(r->polished);
  EXPECT_EQ(r->nodes[20], via);
  EXPECT_TRUE(std::isfinite(r->discretization_error));
  // The energy decouples at a pinned node: the first leg is the 20-segment solution q0 -> via.
  SolveArgs leg;
  leg.nodes = 20;
  leg.polish = false;
  const auto first = SolveTwoPoint(*metric, q0, via, leg);
  ASSERT_THAT(first, IsOk());
  for (int k = 0; k <= 20; ++k) {
    EXPECT_LT((r->nodes[static_cast<size_t>(k)] - first->nodes[static_cast<size_t>(k)]).norm(),
              1e-7)
        << k;
  }
}

TEST(TwoPointWrap, PeriodicJointTakesTheShortWayRound) {
  const MetricPtr metric = Kinetic2R();
  const VectorXd q0 = Vec({0.2, 1.0}), q1 = Vec({0.2 + 2 * pi - 0.6, 1.0});
  SolveArgs options;
  options.limits = JointLimits::Unbounded(2, /*periodic=*/true);
  const auto wrapped = SolveTwoPoint(*metric, q0, q1, options);
  ASSERT_THAT(wrapped, IsOk());
  ASSERT_EQ(wrapped->wrap.size(), 2u);
  EXPECT_EQ(wrapped->wrap[0], -1);
  EXPECT_EQ(wrapped->wrap[1], 0);
  EXPECT_NEAR(wrapped->q1_target[0], q1[0] - 2 * pi, 1e-15);
  // The same as solving to the wrapped target directly.
  const auto direct = SolveTwoPoint(*metric, q0, wrapped->q1_target, {});
  ASSERT_THAT(direct, IsOk());
  EXPECT_NEAR(wrapped->length, direct->length, 1e-9 * direct->length);
  // Non-periodic joints go the long way, which is longer.
  options.limits = JointLimits::Unbounded(2, /*periodic=*/false);
  const auto unwrapped = SolveTwoPoint(*metric, q0, q1, options);
  ASSERT_THAT(unwrapped, IsOk());
  EXPECT_EQ(unwrapped->wrap, std::vector<std::int64_t>({0, 0}));
  EXPECT_GT(unwrapped->length, wrapped->length);
}

TEST(TwoPointWrap, NearlyOppositeTargetPicksTheShorterOfBothWays) {
  const MetricPtr metric = Kinetic2R();
  // Δq1 = 2.9 (< π) one way and 2π − 2.9 = 3.38 the other; the metric decides which is shorter.
  const VectorXd q0 = Vec({0.0, 0.3}), q1 = Vec({2.9, 2.4});
  SolveArgs options;
  options.limits = JointLimits::Unbounded(2, /*periodic=*/true);
  const auto r = SolveTwoPoint(*metric, q0, q1, options);
  ASSERT_THAT(r, IsOk());
  ASSERT_TRUE(r->polish_succeeded);
  double shortest = std::numeric_limits<double>::infinity();
  for (int k0 : {-1, 0}) {
    for (int k1 : {-1, 0}) {
      const VectorXd target = q1 + 2 * pi * Vec({double(k0), double(k1)});
      const auto d = SolveTwoPoint(*metric, q0, target, {});
      ASSERT_THAT(d, IsOk());
      if (d->polish_succeeded) shortest = std::min(shortest, d->length);
    }
  }
  EXPECT_NEAR(r->length, shortest, 1e-9 * shortest);
}

}  // namespace
}  // namespace geodesic
