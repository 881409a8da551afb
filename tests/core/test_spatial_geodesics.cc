// Geodesics on the real arms: two-point solves on every built-in arm, with and without active
// URDF joint limits; conservation of kinetic energy on the Panda; and the pose metric's closed
// form on the UR5e (its geodesics are the pullback of R³ × SO(3) with the product metric
// |v|² + ρ²|ω|²: the end effector moves on a straight line at constant speed and turns about a
// fixed axis at a constant rate).

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/test_util.h"
#include "geodesic/robot_metric.h"
#include "geodesic/robots.h"
#include "geodesic/shooting.h"
#include "geodesic/spatial_arm.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

using testing::IsOk;
using testing::SeededRng;

std::shared_ptr<const SpatialArm> Arm(const std::string& name) { return *BuiltinSpatialArm(name); }

// Uniform in the middle 60 % of every joint's range.
VectorXd RandomInside(std::mt19937_64& rng, const SpatialArm& arm) {
  std::uniform_real_distribution<double> u(0.2, 0.8);
  VectorXd q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const double lo = std::max(arm.limits().lower[i], -3.0);
    const double hi = std::min(arm.limits().upper[i], 3.0);
    q[i] = lo + u(rng) * (hi - lo);
  }
  return q;
}

ShootingResult ShootUnitInterval(const Metric& metric, const VectorXd& q0, const VectorXd& v0) {
  ShootingSettings settings;
  settings.rtol = 1e-12;
  settings.atol = 1e-14;
  return *Shoot(metric, {q0, v0, 1.0, Sampling::Count(2)}, settings);
}

class EveryArm : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryArm, TwoPointKineticGeodesicLandsOnQ1AndMatchesItsShot) {
  const auto arm = Arm(GetParam());
  const MetricPtr metric = *MakeRobotMetric(arm, MetricSpec::Kinetic());
  auto rng = SeededRng(std::hash<std::string>()(GetParam()) % 1000);
  const VectorXd q0 = RandomInside(rng, *arm);
  VectorXd q1 = q0 + testing::RandomVector(rng, arm->dof(), -0.4, 0.4);
  q1 = q1.cwiseMax(arm->limits().lower).cwiseMin(arm->limits().upper);
  TwoPointProblem problem;
  problem.q0 = q0;
  problem.q1 = q1;
  problem.nodes = 32;
  problem.limits = arm->limits();  // the URDF's, inactive here
  const auto r = SolveTwoPoint(*metric, problem);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
  ASSERT_TRUE(r->polish_succeeded) << r->message;
  EXPECT_FALSE(r->constrained);
  EXPECT_LE(r->endpoint_residual, 1e-10);
  EXPECT_LT((r->samples.back().q - q1).lpNorm<Eigen::Infinity>(), 1e-9);  // re-shot samples
  // BVP ⇄ IVP: the geodesic shot from q0 with the answer's v0 reaches q1.
  const ShootingResult shot = ShootUnitInterval(*metric, q0, r->v0);
  ASSERT_EQ(shot.outcome, ShootingOutcome::kCompleted) << shot.message;
  EXPECT_LT((shot.samples.back().q - q1).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LE(r->length, r->baseline.length * (1 + 1e-12));
  // End-effector positions come with the answer.
  EXPECT_LT((r->samples.back().ee - arm->EndEffectorPosition(q1)).norm(), 1e-8);
}

TEST_P(EveryArm, ActiveUrdfLimitIsRespected) {
  // Joint 2 pinned at one end of its URDF range at both ends of the path: the free geodesic
  // moves it (the joints are coupled through M), to one side or the other. On that side the
  // bound becomes active, and the answer stays inside.
  const auto arm = Arm(GetParam());
  const MetricPtr metric = *MakeRobotMetric(arm, MetricSpec::Kinetic());
  auto rng = SeededRng(17 + std::hash<std::string>()(GetParam()) % 1000);
  const VectorXd mid = RandomInside(rng, *arm);
  int constrained = 0;
  for (bool at_upper : {false, true}) {
    VectorXd q0 = mid, q1 = mid + testing::RandomVector(rng, arm->dof(), -0.5, 0.5);
    q1 = q1.cwiseMax(arm->limits().lower).cwiseMin(arm->limits().upper);
    const int j = 1;
    q0[j] = q1[j] = at_upper ? arm->limits().upper[j] : arm->limits().lower[j];
    TwoPointProblem problem;
    problem.q0 = q0;
    problem.q1 = q1;
    problem.nodes = 24;
    problem.limits = arm->limits();
    const auto r = SolveTwoPoint(*metric, problem);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
    for (const VectorXd& q : r->nodes) {
      EXPECT_TRUE((q.array() >= arm->limits().lower.array() - 1e-12).all());
      EXPECT_TRUE((q.array() <= arm->limits().upper.array() + 1e-12).all());
    }
    EXPECT_EQ(r->nodes.front(), q0);
    EXPECT_EQ(r->nodes.back(), q1);
    EXPECT_LE(r->length, r->baseline.length * (1 + 1e-9));  // the chord is feasible too
    if (r->constrained) {
      ++constrained;
      EXPECT_FALSE(r->polish_succeeded);
      EXPECT_NE(r->solver.find("ipopt"), std::string::npos) << r->solver;
    }
  }
  EXPECT_GE(constrained, 1);
}

INSTANTIATE_TEST_SUITE_P(BuiltinArms, EveryArm, ::testing::Values("ur5e", "ur5", "panda", "iiwa14"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(SpatialGeodesic, PandaKineticEnergyIsConserved) {
  const auto arm = Arm("panda");
  const MetricPtr metric = *MakeRobotMetric(arm, MetricSpec::Kinetic());
  auto rng = SeededRng(2024);
  const VectorXd q0 = RandomInside(rng, *arm);
  const VectorXd qd0 = testing::RandomVector(rng, 7, -1.0, 1.0);
  ShootingSettings settings;
  settings.rtol = 1e-10;
  const auto r = Shoot(*metric, {q0, qd0, 3.0, Sampling::Count(301)}, settings);
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, ShootingOutcome::kCompleted) << r->message;
  const double e0 = r->samples.front().speed_sq;
  double drift = 0.0;
  for (const Sample& s : r->samples) drift = std::max(drift, std::abs(s.speed_sq - e0) / e0);
  std::cout << "[ drift    ] " << drift << " over " << r->steps << " steps\n";
  EXPECT_LE(drift, 1e-10);
}

TEST(SpatialGeodesic, Ur5ePoseGeodesicIsAStraightLineAndAConstantAxisRotation) {
  const auto arm = Arm("ur5e");
  const double rho = 0.4;
  const MetricPtr metric = *MakeRobotMetric(arm, MetricSpec::Pose(rho));
  // Away from the UR5e's singularities: elbow bent (q3), wrist 2 off zero (q5), the wrist
  // centre away from the shoulder axis.
  VectorXd q0(6), qd0(6);
  q0 << 0.3, -1.2, 1.5, -1.0, 1.2, 0.4;
  qd0 << 0.2, -0.1, 0.15, 0.1, -0.2, 0.3;
  ShootingSettings settings;
  settings.rtol = 1e-12;
  settings.atol = 1e-14;
  const auto r = Shoot(*metric, {q0, qd0, 1.0, Sampling::Count(51)}, settings);
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, ShootingOutcome::kCompleted) << r->message;
  Eigen::Matrix3Xd jv, jw;
  arm->EndEffectorJacobian(q0, &jv, &jw);
  const Eigen::Vector3d v = jv * qd0, w = jw * qd0;  // world-frame velocity and angular velocity
  const Eigen::Vector3d p0 = arm->EndEffectorPosition(q0);
  const Eigen::Matrix3d r0 = arm->EndEffectorRotation(q0);
  double position_error = 0.0, rotation_error = 0.0;
  for (const Sample& s : r->samples) {
    position_error =
        std::max(position_error, (arm->EndEffectorPosition(s.q) - (p0 + s.t * v)).norm());
    const Eigen::Matrix3d expected =
        Eigen::AngleAxisd(s.t * w.norm(), w.normalized()).toRotationMatrix() * r0;
    rotation_error =
        std::max(rotation_error, (arm->EndEffectorRotation(s.q) - expected).cwiseAbs().maxCoeff());
    const double speed_sq = v.squaredNorm() + rho * rho * w.squaredNorm();
    EXPECT_NEAR(s.speed_sq, speed_sq, 1e-10 * speed_sq);
  }
  std::cout << "[ pose     ] position " << position_error << " m, rotation " << rotation_error
            << "\n";
  EXPECT_LT(position_error, 1e-9);
  EXPECT_LT(rotation_error, 1e-9);
}

}  // namespace
}  // namespace geodesic
