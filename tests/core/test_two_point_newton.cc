// The Newton back end of the two-point solver: it finds the same discrete minimizer as Ipopt,
// converges quadratically, handles vias, hands over to Ipopt when a bound becomes active, and
// reports what it did.

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/solver_args.h"
#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

using testing::SolveArgs;
using testing::SolveTwoPoint;

using testing::IsOk;
using testing::Vec;

struct NamedCase {
  const char* name;
  MetricPtr metric;
  VectorXd q0, q1;
};

std::vector<NamedCase> Cases() {
  const MetricPtr kinetic = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  const MetricPtr combined = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1.0, 1.0});
  return {
      {"kinetic2r", kinetic, Vec({std::numbers::pi / 6, 2 * std::numbers::pi / 3}),
       Vec({1.2, 2.9})},
      // A long move: the Hessian of the straight-line start is far from the final one.
      {"kinetic2r_long", kinetic, Vec({0.0, 0.3}), Vec({2.8, -2.0})},
      {"combined3r", combined, Vec({0.0, 0.0, 0.0}), Vec({1.0, -0.8, 1.5})},
      {"sphere", MakeSphereMetric(), Vec({1.0, 0.2}), Vec({2.0, 1.5})},
  };
}

SolveArgs Unpolished(TwoPointMethod method, int nodes) {
  SolveArgs o;
  o.method = method;
  o.nodes = nodes;
  o.polish = false;
  o.tolerance = 1e-11;
  o.try_wraparound = false;
  return o;
}

// Moving the 2R shoulder from 0 to 2.5 at elbow 0.8 swings the elbow out of [0.6, 1.0] unless the
// bound stops it: the bound becomes active.
SolveArgs ElbowLimited() {
  JointLimits limits = JointLimits::Unbounded(2, false);
  limits.lower[1] = 0.6;
  limits.upper[1] = 1.0;
  SolveArgs o;
  o.nodes = 24;
  o.limits = limits;
  return o;
}

double MaxNodeDistance(const std::vector<VectorXd>& a, const std::vector<VectorXd>& b) {
  double d = 0.0;
  for (size_t k = 0; k < a.size(); ++k) d = std::max(d, (a[k] - b[k]).lpNorm<Eigen::Infinity>());
  return d;
}

// Two independent minimizers of the same discrete energy (Ipopt's interior point with MUMPS, and
// Newton with the block-tridiagonal solve) must agree on the minimizer.
TEST(TwoPointNewton, FindsTheSameDiscreteMinimizerAsIpopt) {
  for (const NamedCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const auto newton =
        SolveTwoPoint(*c.metric, c.q0, c.q1, Unpolished(TwoPointMethod::kNewton, 40));
    const auto ipopt = SolveTwoPoint(*c.metric, c.q0, c.q1, Unpolished(TwoPointMethod::kIpopt, 40));
    ASSERT_THAT(newton, IsOk());
    ASSERT_THAT(ipopt, IsOk());
    EXPECT_EQ(newton->outcome, TwoPointOutcome::kConverged) << newton->message;
    EXPECT_EQ(ipopt->outcome, TwoPointOutcome::kConverged) << ipopt->message;
    EXPECT_EQ(newton->solver, "newton");
    EXPECT_EQ(ipopt->solver, "ipopt");
    EXPECT_EQ(newton->solver_status, "Newton_Converged");
    EXPECT_LT(MaxNodeDistance(newton->nodes, ipopt->nodes), 1e-8);
    EXPECT_NEAR(newton->energy, ipopt->energy, 1e-10 * ipopt->energy);
    EXPECT_GT(newton->timings.newton_s, 0.0);
    EXPECT_EQ(newton->timings.ipopt_s, 0.0);
  }
}

// Near the minimizer the gradient norm must fall quadratically: g_{k+1} <= C g_k² with a modest
// C, until round-off.
TEST(TwoPointNewton, ConvergesQuadratically) {
  for (const NamedCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    std::vector<double> gnorm;
    SolveArgs o = Unpolished(TwoPointMethod::kNewton, 64);
    o.tolerance = 1e-13;
    o.search = TwoPointSearch::kLocal;  // one descent, whose iterations the progress reports
    const auto r = SolveTwoPoint(*c.metric, c.q0, c.q1, o,
                                 [&](const SolverProgress& p) { gnorm.push_back(p.inf_du); });
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
    EXPECT_LE(r->iterations, 12);
    ASSERT_GE(gnorm.size(), 3u);
    // The last steps from g < 1e-3 down to round-off: each squares the error (up to a constant).
    // Steps that start below 1e-8 end on the round-off floor (~1e-13 here) and are not counted.
    int quadratic_steps = 0;
    for (size_t k = 0; k + 1 < gnorm.size(); ++k) {
      if (gnorm[k] > 1e-3 || gnorm[k] < 1e-8) continue;
      EXPECT_LT(gnorm[k + 1], 1e3 * gnorm[k] * gnorm[k]) << "iteration " << k;
      ++quadratic_steps;
    }
    EXPECT_GE(quadratic_steps, 1);
  }
}

// Pinned nodes split the problem; Newton eliminates them and must agree with Ipopt.
TEST(TwoPointNewton, ViasAgreeWithIpopt) {
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  SolveArgs newton = Unpolished(TwoPointMethod::kNewton, 30);
  newton.vias = {{10, Vec({0.8, 1.9})}, {11, Vec({0.9, 1.8})}, {20, Vec({1.4, 1.0})}};
  SolveArgs ipopt = newton;
  ipopt.method = TwoPointMethod::kIpopt;
  const auto a = SolveTwoPoint(*metric, Vec({0.0, 0.5}), Vec({0.4, 2.2}), newton);
  const auto b = SolveTwoPoint(*metric, Vec({0.0, 0.5}), Vec({0.4, 2.2}), ipopt);
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  ASSERT_EQ(a->outcome, TwoPointOutcome::kConverged) << a->message;
  EXPECT_EQ(a->nodes[10], newton.vias[0].q);
  EXPECT_EQ(a->nodes[11], newton.vias[1].q);
  EXPECT_EQ(a->nodes[20], newton.vias[2].q);
  EXPECT_LT(MaxNodeDistance(a->nodes, b->nodes), 1e-8);
}

// A bound that becomes active: auto hands over to Ipopt and gets Ipopt's constrained answer;
// Newton alone says it was blocked instead of returning a point outside the box.
TEST(TwoPointNewton, ActiveBoundHandsOverToIpopt) {
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  const VectorXd q0 = Vec({0.0, 0.8}), q1 = Vec({2.5, 0.8});
  SolveArgs o = ElbowLimited();
  const auto autos = SolveTwoPoint(*metric, q0, q1, o);
  o.method = TwoPointMethod::kIpopt;
  const auto ipopt = SolveTwoPoint(*metric, q0, q1, o);
  o.method = TwoPointMethod::kNewton;
  const auto newton = SolveTwoPoint(*metric, q0, q1, o);
  ASSERT_THAT(autos, IsOk());
  ASSERT_THAT(ipopt, IsOk());
  ASSERT_THAT(newton, IsOk());
  EXPECT_EQ(autos->outcome, TwoPointOutcome::kConverged) << autos->message;
  EXPECT_EQ(autos->solver, "newton+ipopt");
  EXPECT_TRUE(autos->constrained);
  EXPECT_TRUE(ipopt->constrained);
  EXPECT_LT(MaxNodeDistance(autos->nodes, ipopt->nodes), 1e-6);
  EXPECT_NEAR(autos->energy, ipopt->energy, 1e-9 * ipopt->energy);
  EXPECT_EQ(newton->outcome, TwoPointOutcome::kNumericalFailure);
  EXPECT_EQ(newton->solver_status, "Newton_Blocked_By_Bound");
  EXPECT_NE(newton->message.find("bound"), std::string::npos) << newton->message;
  for (const VectorXd& q : newton->nodes) {
    EXPECT_GE(q[1], 0.6);
    EXPECT_LE(q[1], 1.0);
  }
}

// Progress numbering continues across the hand-over, so a stream never repeats an iteration.
TEST(TwoPointNewton, ProgressIterationsIncreaseAcrossTheHandOver) {
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  const SolveArgs o = ElbowLimited();
  std::vector<int> seen;
  const auto r = SolveTwoPoint(*metric, Vec({0.0, 0.8}), Vec({2.5, 0.8}), o,
                               [&](const SolverProgress& p) { seen.push_back(p.iteration); });
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->solver, "newton+ipopt");
  ASSERT_FALSE(seen.empty());
  for (size_t k = 1; k < seen.size(); ++k) EXPECT_GT(seen[k], seen[k - 1]) << k;
  EXPECT_EQ(seen.back(), r->iterations);
}

// At large N a tight tolerance lies below the gradient's round-off floor (the terms (g d)/h round
// like N·eps). Newton must notice the stall, stop within a few iterations instead of spending its
// iteration cap, and say that it stopped on the floor.
TEST(TwoPointNewton, StopsOnTheRoundOffFloorAndSaysSo) {
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1.0, 1.0});
  SolveArgs o = Unpolished(TwoPointMethod::kNewton, 20000);
  o.tolerance = 1e-13;
  o.search = TwoPointSearch::kLocal;  // one descent: its iterations are the back end's
  const auto r = SolveTwoPoint(*metric, Vec({0.0, 0.0, 0.0}), Vec({0.318, 0.169, 0.192}), o);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
  EXPECT_NE(r->message.find("round-off floor"), std::string::npos) << r->message;
  EXPECT_LE(r->iterations, 15);
  // The floor is a real stationary point: the answer agrees with a coarser, well-resolved solve
  // to the discretization error (O(h²) between N and N/4 nodes at the common nodes).
  SolveArgs coarse = Unpolished(TwoPointMethod::kNewton, 5000);
  const auto c = SolveTwoPoint(*metric, Vec({0.0, 0.0, 0.0}), Vec({0.318, 0.169, 0.192}), coarse);
  ASSERT_THAT(c, IsOk());
  ASSERT_EQ(c->outcome, TwoPointOutcome::kConverged);
  for (int k = 0; k <= 5000; k += 500) {
    EXPECT_LT((r->nodes[static_cast<size_t>(4 * k)] - c->nodes[static_cast<size_t>(k)]).norm(),
              1e-7)
        << k;
  }
}

}  // namespace
}  // namespace geodesic
