// The metric kinds built on a robot's metric family: weights, descriptions, rank diagnoses, the
// armature, and the pose metric's closed form (a planar 3R arm's pose metric is the pullback of
// the flat metric of (x, y, ρθ), so its geodesics move the end effector on a straight line at
// constant speed while the tool angle turns at a constant rate).

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/test_util.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/shooting.h"
#include "geodesic/spatial_arm.h"

namespace geodesic {
namespace {

using testing::EvalG;
using testing::IsErrorWithField;
using testing::IsOk;
using testing::RandomVector;
using testing::RelativeMaxDiff;
using testing::SeededRng;
using testing::Vec;

TEST(RobotMetric, KindsAreWeightsOnTheFamily) {
  const auto arm = PaperPlanar3R();
  auto rng = SeededRng(5);
  const VectorXd q = RandomVector(rng, 3, -2, 2);
  Eigen::Matrix3Xd jv, jw;
  arm->EndEffectorJacobian(q, &jv, &jw);
  const MatrixXd g = jv.transpose() * jv;
  const MatrixXd rot = jw.transpose() * jw;
  const MatrixXd m = EvalG(**MakeRobotMetric(arm, MetricSpec::Kinetic()), q);
  EXPECT_LT(RelativeMaxDiff(EvalG(**MakeRobotMetric(arm, MetricSpec::ArcLength()), q), g), 1e-14);
  EXPECT_LT(RelativeMaxDiff(EvalG(**MakeRobotMetric(arm, MetricSpec::Combined(0.4, 1.7)), q),
                            0.4 * g + 1.7 * m),
            1e-14);
  EXPECT_LT(
      RelativeMaxDiff(EvalG(**MakeRobotMetric(arm, MetricSpec::Pose(0.3)), q), g + 0.09 * rot),
      1e-14);
  MetricSpec with_armature = MetricSpec::Kinetic();
  with_armature.armature = Vec({0.5, 0.0, 2.0});
  const MatrixXd expected = m + with_armature.armature.asDiagonal().toDenseMatrix();
  EXPECT_LT(RelativeMaxDiff(EvalG(**MakeRobotMetric(arm, with_armature), q), expected), 1e-14);
}

TEST(RobotMetric, DescribesItselfAndItsRobot) {
  const auto arm = PaperPlanar2R();
  EXPECT_EQ((*MakeRobotMetric(arm, MetricSpec::Kinetic()))->Describe(),
            "kinetic-energy metric of planar2r");
  EXPECT_EQ((*MakeRobotMetric(arm, MetricSpec::Combined(1, 2)))->Describe(),
            "combined metric 1·G + 2·M of planar2r");
  EXPECT_EQ((*MakeRobotMetric(arm, MetricSpec::ArcLength()))->robot(), arm.get());
}

TEST(RobotMetric, StructuralRankFollowsTheTaskDimensions) {
  // Planar: J_v has rank <= 2, J_ω rank 1. 3R arc-length is deficient, 3R pose is not.
  const auto arm3 = PaperPlanar3R();
  EXPECT_TRUE((*MakeRobotMetric(arm3, MetricSpec::ArcLength()))->StructuralRankDeficiency());
  EXPECT_FALSE((*MakeRobotMetric(arm3, MetricSpec::Pose(1.0)))->StructuralRankDeficiency());
  const auto arm4 = *PlanarArm::Create("four", {1, 1, 1, 1}, {1, 1, 1, 1});
  const auto why = (*MakeRobotMetric(arm4, MetricSpec::Pose(1.0)))->StructuralRankDeficiency();
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("pose metric of a planar 4-joint arm has rank at most 3 < 4"),
            std::string::npos)
      << *why;
}

TEST(RobotMetric, RejectsBadSpecs) {
  const auto arm = PaperPlanar2R();
  EXPECT_THAT(MakeRobotMetric(arm, MetricSpec::Pose(0.0)),
              IsErrorWithField(StatusCode::kInvalidArgument, "metric.rho"));
  EXPECT_THAT(MakeRobotMetric(arm, MetricSpec::Pose(std::nan(""))),
              IsErrorWithField(StatusCode::kInvalidArgument, "metric.rho"));
  MetricSpec spec = MetricSpec::Kinetic();
  spec.armature = Vec({1.0});
  EXPECT_THAT(MakeRobotMetric(arm, spec),
              IsErrorWithField(StatusCode::kInvalidArgument, "metric.armature"));
  spec.armature = Vec({1.0, -0.1});
  EXPECT_THAT(MakeRobotMetric(arm, spec),
              IsErrorWithField(StatusCode::kInvalidArgument, "metric.armature[1]"));
  EXPECT_THAT(MakeRobotMetric(nullptr, spec),
              IsErrorWithField(StatusCode::kInvalidArgument, "robot"));
}

TEST(RobotMetric, PoseGeodesicIsAStraightLineAtAConstantTurnRate) {
  // (x, y, ρφ) with φ = q1 + q2 + q3 is a local isometry from (joint space, pose metric) to flat
  // R³, away from its singularities (sin q2 = sin q3 = 0 ... the 3R arm's Jacobian of (x, y, φ)
  // has det = l1 l2 sin q2): geodesics map to straight lines at constant speed.
  const auto arm = PaperPlanar3R();
  const double rho = 0.7;
  const MetricPtr metric = *MakeRobotMetric(arm, MetricSpec::Pose(rho));
  // Elbow at 1.6 rad, moving so that the wrist stays well inside its annulus (q2 ∈ (0.9, 2.1)).
  const VectorXd q0 = Vec({0.2, 1.6, -0.6}), qd0 = Vec({0.2, -0.2, 0.3});
  ShootingProblem problem{q0, qd0, 1.0, Sampling::Count(61)};
  ShootingSettings settings;
  settings.rtol = 1e-12;
  settings.atol = 1e-14;
  const auto r = Shoot(*metric, problem, settings);
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, ShootingOutcome::kCompleted) << r->message;
  const auto pose = [&](const VectorXd& q) {
    const Eigen::Vector3d p = arm->EndEffectorPosition(q);
    return Eigen::Vector3d(p.x(), p.y(), rho * q.sum());
  };
  const Eigen::Vector3d start = pose(q0);
  Eigen::Matrix3Xd jv, jw;
  arm->EndEffectorJacobian(q0, &jv, &jw);
  const Eigen::Vector3d velocity((jv * qd0).x(), (jv * qd0).y(), rho * qd0.sum());
  double worst = 0.0;
  for (const Sample& s : r->samples) {
    EXPECT_GT(std::sin(s.q[1]), 0.5);
    worst = std::max(worst, (pose(s.q) - (start + s.t * velocity)).norm());
    EXPECT_NEAR(s.speed_sq, velocity.squaredNorm(), 1e-10 * velocity.squaredNorm());
  }
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace geodesic

namespace geodesic {
namespace {

TEST(RobotMetric, ArcLengthRankMessageNamesThePoseMetricOnSpatialArms) {
  // 6 joints: the pose metric has full rank, so it is one of the suggestions.
  const MetricPtr ur5 = *MakeRobotMetric(*BuiltinSpatialArm("ur5"), {MetricKind::kArcLength});
  ASSERT_TRUE(ur5->StructuralRankDeficiency().has_value());
  EXPECT_THAT(*ur5->StructuralRankDeficiency(),
              ::testing::HasSubstr("rank at most 3 < 6; use the kinetic, combined or pose metric"));
  // 7 joints: the pose metric is rank deficient too, and the message says so.
  const MetricPtr panda = *MakeRobotMetric(*BuiltinSpatialArm("panda"), {MetricKind::kArcLength});
  ASSERT_TRUE(panda->StructuralRankDeficiency().has_value());
  EXPECT_THAT(*panda->StructuralRankDeficiency(),
              ::testing::HasSubstr("rank at most 3 < 7; use the kinetic or combined metric (the "
                                   "pose metric has rank at most 6 < 7 here too)"));
  // The pose metric's own message on a 7-joint arm suggests the other two only.
  const MetricPtr pose = *MakeRobotMetric(*BuiltinSpatialArm("panda"), {MetricKind::kPose});
  ASSERT_TRUE(pose->StructuralRankDeficiency().has_value());
  EXPECT_THAT(*pose->StructuralRankDeficiency(),
              ::testing::EndsWith("; use the kinetic or combined metric"));
}

}  // namespace
}  // namespace geodesic
