// The two-point solver against independent truths: straight end-effector segments under the
// arc-length metric, closed-form distances on the sphere and the Poincaré half-plane, shooting
// (IVP) against the BVP both ways, and the midpoint rule's convergence order.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/solver_args.h"
#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/shooting.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

using testing::Shoot;
using testing::ShootArgs;
using testing::SolveArgs;
using testing::SolveTwoPoint;

using std::numbers::pi;
using testing::IsOk;
using testing::Vec;

MetricPtr RobotMetric(RobotPtr robot, MetricKind kind) { return *MakeRobotMetric(robot, {kind}); }

TEST(TwoPoint, ArcLengthGeodesicIsTheStraightEndEffectorSegment) {
  const auto arm = PaperPlanar2R();
  const MetricPtr metric = RobotMetric(arm, MetricKind::kArcLength);
  // Both elbow-up (q2 in (0, π)); the segment between the end-effector positions stays at radius
  // >= 0.86, away from the singular stretched (r = 2) and folded (r = 0) configurations.
  const VectorXd q0 = Vec({pi / 6, 2 * pi / 3}), q1 = Vec({-pi / 6, 2 * pi / 3});
  const auto result = SolveTwoPoint(*metric, q0, q1, {});
  ASSERT_THAT(result, IsOk());
  EXPECT_EQ(result->outcome, TwoPointOutcome::kConverged) << result->message;
  ASSERT_TRUE(result->polish_succeeded) << result->message;
  EXPECT_LE(result->endpoint_residual, 1e-10);
  const Eigen::Vector3d a = arm->EndEffectorPosition(q0), b = arm->EndEffectorPosition(q1);
  const double distance = (b - a).norm();
  EXPECT_NEAR(result->length, distance, 1e-9 * distance);
  // Every resampled node's end effector lies on the segment a-b.
  const Eigen::Vector3d u = (b - a) / distance;
  for (const VectorXd& q : result->nodes) {
    const Eigen::Vector3d p = arm->EndEffectorPosition(q) - a;
    EXPECT_LT((p - p.dot(u) * u).norm(), 1e-9);
    EXPECT_GE(p.dot(u), -1e-9);
    EXPECT_LE(p.dot(u), distance + 1e-9);
  }
  // The geodesic is shorter than the paper's joint-interpolation baseline.
  EXPECT_LT(result->length, result->baseline.length);
}

TEST(TwoPoint, SphereLengthMatchesGreatCircleDistance) {
  const MetricPtr metric = MakeSphereMetric();
  for (const auto& [q0, q1] : std::vector<std::pair<VectorXd, VectorXd>>{
           {Vec({1.0, 0.2}), Vec({2.0, 1.5})},
           {Vec({0.5, -1.0}), Vec({1.2, 0.7})},
           {Vec({pi / 2, 0.0}), Vec({pi / 2, 2.0})}}) {  // along the equator
    const auto result = SolveTwoPoint(*metric, q0, q1, {});
    ASSERT_THAT(result, IsOk());
    ASSERT_TRUE(result->polish_succeeded) << result->message;
    const double truth = SphereDistance(q0, q1);
    EXPECT_NEAR(result->length, truth, 1e-9 * truth);
    EXPECT_NEAR(result->energy, 0.5 * truth * truth, 1e-9 * truth * truth);
  }
}

TEST(TwoPoint, PoincareLengthMatchesHyperbolicDistance) {
  const MetricPtr metric = MakePoincareMetric();
  for (const auto& [q0, q1] : std::vector<std::pair<VectorXd, VectorXd>>{
           {Vec({0.0, 1.0}), Vec({1.5, 0.7})},
           {Vec({-1.0, 0.5}), Vec({2.0, 2.0})},
           {Vec({0.3, 0.2}), Vec({0.3, 3.0})}}) {  // a vertical geodesic
    const auto result = SolveTwoPoint(*metric, q0, q1, {});
    ASSERT_THAT(result, IsOk());
    ASSERT_TRUE(result->polish_succeeded) << result->message;
    const double truth = PoincareDistance(q0, q1);
    EXPECT_NEAR(result->length, truth, 1e-9 * truth);
  }
}

ShootingResult ShootUnitInterval(const Metric& metric, const VectorXd& q0, const VectorXd& v0) {
  ShootArgs options;
  options.t_final = 1.0;
  options.sampling = Sampling::Count(2);
  options.rtol = 1e-12;
  options.atol = 1e-14;
  return *Shoot(metric, q0, v0, options);
}

TEST(TwoPoint, ShootingFromTheReturnedVelocityLandsOnTheTarget) {
  const MetricPtr metric = RobotMetric(PaperPlanar3R(), MetricKind::kKinetic);
  const VectorXd q0 = Vec({0.0, 0.0, 0.0}), q1 = Vec({0.8, -0.5, 1.1});
  const auto result = SolveTwoPoint(*metric, q0, q1, {});
  ASSERT_THAT(result, IsOk());
  ASSERT_TRUE(result->polish_succeeded) << result->message;
  const ShootingResult shot = ShootUnitInterval(*metric, q0, result->v0);
  ASSERT_EQ(shot.outcome, ShootingOutcome::kCompleted);
  EXPECT_LT((shot.samples.back().q - q1).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(TwoPoint, SolvingBackTheShotTargetRecoversTheInitialVelocity) {
  const MetricPtr metric = RobotMetric(PaperPlanar2R(), MetricKind::kKinetic);
  const VectorXd q0 = Vec({pi / 6, 2 * pi / 3});
  for (const VectorXd& v0 : {Vec({1.0, 1.0}), Vec({0.7, -0.4}), Vec({-1.5, 0.3})}) {
    const ShootingResult shot = ShootUnitInterval(*metric, q0, v0);
    ASSERT_EQ(shot.outcome, ShootingOutcome::kCompleted);
    const VectorXd q1 = shot.samples.back().q;
    const auto result = SolveTwoPoint(*metric, q0, q1, {});
    ASSERT_THAT(result, IsOk());
    ASSERT_TRUE(result->polish_succeeded) << result->message;
    EXPECT_LT((result->v0 - v0).lpNorm<Eigen::Infinity>(), 1e-8) << result->v0.transpose();
  }
}

// Without polish the nodes carry the midpoint rule's O(h²) error: about 4× smaller per doubling
// of N, measured against the polished geodesic (exact to 1e-10) at the same s.
TEST(TwoPoint, UnpolishedNodeErrorIsSecondOrder) {
  const MetricPtr metric = RobotMetric(PaperPlanar2R(), MetricKind::kKinetic);
  const VectorXd q0 = Vec({pi / 6, 2 * pi / 3}), q1 = Vec({-1.0, 0.6});
  SolveArgs exact_options;
  exact_options.nodes = 64;
  const auto exact = SolveTwoPoint(*metric, q0, q1, exact_options);
  ASSERT_THAT(exact, IsOk());
  ASSERT_TRUE(exact->polish_succeeded);
  std::vector<double> errors, estimates;
  for (int segments : {8, 16, 32, 64}) {
    SolveArgs options;
    options.nodes = segments;
    options.polish = false;
    const auto r = SolveTwoPoint(*metric, q0, q1, options);
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TwoPointOutcome::kConverged);
    EXPECT_FALSE(r->polished);
    double err = 0.0;
    for (int k = 0; k <= segments; ++k) {
      const VectorXd& truth = exact->nodes[static_cast<size_t>(k * (64 / segments))];
      err = std::max(err, (r->nodes[static_cast<size_t>(k)] - truth).lpNorm<Eigen::Infinity>());
    }
    errors.push_back(err);
    estimates.push_back(r->discretization_error);
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_NEAR(errors[i - 1] / errors[i], 4.0, 0.4) << "N = " << (8 << i);
  }
  // The N vs N/2 estimate tracks the true error.
  for (size_t i = 0; i < errors.size(); ++i) {
    EXPECT_GT(estimates[i], 0.5 * errors[i]) << i;
    EXPECT_LT(estimates[i], 2.0 * errors[i]) << i;
  }
}

TEST(TwoPointSample, PolishedSamplesHaveConstantMetricSpeed) {
  const MetricPtr metric = RobotMetric(PaperPlanar3R(), MetricKind::kCombined);
  const VectorXd q0 = Vec({0.0, 0.0, 0.0}), q1 = Vec({0.5, 0.4, -0.3});
  const auto result = SolveTwoPoint(*metric, q0, q1, {});
  ASSERT_THAT(result, IsOk());
  ASSERT_TRUE(result->polish_succeeded);
  TimeScaling scaling;
  scaling.metric_speed = 0.5;
  const auto timed = SampleTwoPoint(*metric, *result, q0, scaling, Sampling::Count(21));
  ASSERT_THAT(timed, IsOk());
  const std::vector<Sample>* samples = &timed->samples;
  ASSERT_EQ(samples->size(), 21u);
  EXPECT_NEAR(samples->back().t, result->length / 0.5, 1e-12);
  EXPECT_LT((samples->back().q - q1).lpNorm<Eigen::Infinity>(), 1e-9);
  for (const Sample& s : *samples) EXPECT_NEAR(s.speed_sq, 0.25, 1e-9);
}

TEST(TwoPointSample, UnpolishedSamplesInterpolateTheNodes) {
  const MetricPtr metric = RobotMetric(PaperPlanar2R(), MetricKind::kKinetic);
  const VectorXd q0 = Vec({0.3, 1.0}), q1 = Vec({-0.4, 1.8});
  SolveArgs options;
  options.nodes = 32;
  options.polish = false;
  const auto result = SolveTwoPoint(*metric, q0, q1, options);
  ASSERT_THAT(result, IsOk());
  TimeScaling scaling;
  scaling.duration = 2.0;
  // 65 samples over 32 segments: every other sample is a node, reproduced exactly.
  const auto timed = SampleTwoPoint(*metric, *result, q0, scaling, Sampling::Count(65));
  ASSERT_THAT(timed, IsOk());
  const std::vector<Sample>* samples = &timed->samples;
  for (int i = 0; i < 65; i += 2) {
    EXPECT_LT(((*samples)[i].q - result->nodes[static_cast<size_t>(i / 2)]).norm(), 1e-12);
  }
  // Speed is close to constant (the discrete geodesic is only O(h²) accurate).
  const double mean = result->length * result->length / 4.0;
  for (const Sample& s : *samples) EXPECT_NEAR(s.speed_sq, mean, 2e-2 * mean);
}

}  // namespace
}  // namespace geodesic
