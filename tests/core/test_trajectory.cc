#include "geodesic/trajectory.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"

namespace geodesic {
namespace {

using testing::IsErrorWithField;
using testing::IsOk;

TEST(Sampling, CountGivesEquallySpacedTimesWithExactEnds) {
  ASSERT_THAT(Sampling::Count(4).Validate(3.0), IsOk());
  EXPECT_THAT(Sampling::Count(4).Times(3.0), ::testing::ElementsAre(0.0, 1.0, 2.0, 3.0));
  const std::vector<double> t = Sampling::Count(7).Times(0.3);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 0.3);
  EXPECT_EQ(Sampling::Count(2).Times(5.0), (std::vector<double>{0.0, 5.0}));
}

TEST(Sampling, StepEndsExactlyAtTFinal) {
  EXPECT_THAT(Sampling::Step(0.5).Times(1.2), ::testing::ElementsAre(0.0, 0.5, 1.0, 1.2));
  // T a multiple of the step (up to rounding): no near-duplicate final sample.
  const std::vector<double> t = Sampling::Step(0.1).Times(0.3);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t.back(), 0.3);
  EXPECT_NEAR(t[2], 0.2, 1e-16);
  // Step longer than the span: both ends only.
  EXPECT_EQ(Sampling::Step(10.0).Times(1.0), (std::vector<double>{0.0, 1.0}));
  for (size_t i = 1; i < t.size(); ++i) EXPECT_LT(t[i - 1], t[i]);
}

TEST(Sampling, ValidateNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(Sampling{}.Validate(1.0), IsErrorWithField(StatusCode::kInvalidArgument, "sampling"));
  EXPECT_THAT((Sampling{3, 0.1}.Validate(1.0)),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling"));
  EXPECT_THAT(Sampling::Count(1).Validate(1.0),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.count"));
  EXPECT_THAT(Sampling::Count(-5).Validate(1.0),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.count"));
  EXPECT_THAT(Sampling::Count(static_cast<int>(Sampling::kMaxSamples) + 1).Validate(1.0),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.count"));
  EXPECT_THAT(Sampling::Count(static_cast<int>(Sampling::kMaxSamples)).Validate(1.0), IsOk());
  EXPECT_THAT(Sampling::Step(-1).Validate(1.0),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.step"));
  EXPECT_THAT(Sampling::Step(nan).Validate(1.0),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.step"));
  EXPECT_THAT(Sampling::Step(1e-300).Validate(1.0),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.step"));
  EXPECT_THAT(Sampling::Step(1e-7).Validate(1.0),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.step"));
  EXPECT_THAT(Sampling::Step(1e-6).Validate(0.999), IsOk());
  EXPECT_THAT(Sampling::Step(0.1).Validate(-1.0),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.step"));
  EXPECT_THAT(Sampling::Count(1).Validate(1.0, "sampling"),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.count"));
}

TEST(AttachEndEffector, UsesTheMetricsRobot) {
  std::vector<Sample> samples(2);
  samples[0].q = Eigen::Vector2d(0.0, 0.0);
  samples[1].q = Eigen::Vector2d(M_PI / 2, -M_PI / 2);
  EXPECT_TRUE(std::isnan(samples[0].ee.x()));  // unset is NaN, never a plausible position
  AttachEndEffector(**MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic}), &samples);
  EXPECT_NEAR((samples[0].ee - Eigen::Vector3d(2, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((samples[1].ee - Eigen::Vector3d(1, 1, 0)).norm(), 0, 1e-15);
}

// Chain points only when the sampling asks: the robot's stick figure, ending at the end effector.
TEST(AttachChainPoints, OnlyWhenAskedAndEndsAtTheEndEffector) {
  std::vector<Sample> samples(1);
  samples[0].q = Eigen::Vector2d(M_PI / 2, -M_PI / 2);
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  AttachEndEffector(*metric, &samples);
  Sampling sampling = Sampling::Count(2);
  AttachChainPoints(*metric, sampling, &samples);
  EXPECT_TRUE(samples[0].chain_points.empty());
  sampling.chain_points = true;
  AttachChainPoints(*metric, sampling, &samples);
  ASSERT_EQ(samples[0].chain_points.size(), 3u);  // base, elbow (0, 1), tip (1, 1)
  EXPECT_NEAR((samples[0].chain_points[1] - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-15);
  EXPECT_EQ(samples[0].chain_points.back(), samples[0].ee);
}

}  // namespace
}  // namespace geodesic
