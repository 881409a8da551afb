// The pseudo-inverse (Lagrange-multiplier) baseline, paper Fig. 9b: the end effector on the
// straight line at constant speed, least kinetic energy at each instant (against null-space
// perturbations), closed forms (arc-length metric, 2R inverse kinematics), singularities and
// refusals, and the paper's case (c) beside the geodesic and the joint baseline.

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/LU>

#include "core/solver_args.h"
#include "core/test_util.h"
#include "geodesic/baseline.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/robots.h"
#include "geodesic/shooting.h"

namespace geodesic {
namespace {

using testing::IsErrorWithField;
using testing::IsOk;
using testing::Vec;

// Linear Jacobian rows of the task (x, y for planar arms; x, y, z for spatial ones).
MatrixXd TaskJacobian(const Robot& robot, const VectorXd& q) {
  Eigen::Matrix3Xd jv, jw;
  robot.EndEffectorJacobian(q, &jv, &jw);
  return jv.topRows(robot.task_dim());
}

MatrixXd Inertia(const Robot& robot, const VectorXd& q) {
  MetricEval m;
  robot.WeightedMetric(q, MetricWeights{0.0, 0.0, 1.0}, 0, &m);
  return m.g;
}

// Every sample lies on the line x0 -> x1, at the fraction s_i of it (constant speed).
void ExpectOnLineAtConstantSpeed(const Robot& robot, const PinvBaselineResult& r,
                                 const VectorXd& q0, const VectorXd& q1, double tol) {
  const Eigen::Vector3d x0 = robot.EndEffectorPosition(q0);
  const Eigen::Vector3d d = robot.EndEffectorPosition(q1) - x0;
  const Eigen::Vector3d u = d.normalized();
  const int last = static_cast<int>(r.path.size()) - 1;
  for (int i = 0; i <= last; ++i) {
    const double s = static_cast<double>(i) / last;
    const Eigen::Vector3d e = robot.EndEffectorPosition(r.path[i]) - x0;
    EXPECT_LT((e - e.dot(u) * u).norm(), tol) << "off the line at s = " << s;
    EXPECT_NEAR(e.dot(u), s * d.norm(), tol) << "not at constant speed at s = " << s;
  }
}

TEST(PinvBaseline, RedundantArmFollowsTheLineWithLeastKineticEnergy) {
  const auto arm = PaperPlanar3R();
  const MetricPtr metric = *MakeRobotMetric(arm, MetricSpec::Combined(1.0, 1.0));
  const VectorXd q0 = Vec({0.2, 0.9, 0.7}), q1 = Vec({1.1, 0.4, 1.2});
  const StatusOr<PinvBaselineResult> r = PinvBaseline(*metric, q0, q1);
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, PinvBaselineOutcome::kCompleted) << r->message;
  ASSERT_EQ(r->path.size(), 101u);
  EXPECT_DOUBLE_EQ(r->s_reached, 1.0);
  ExpectOnLineAtConstantSpeed(*arm, *r, q0, q1, 1e-9);
  EXPECT_LT(r->max_line_error, 1e-9);
  // The redundant arm does not end at q1 in general; the reported distance is the path's own.
  EXPECT_NEAR(r->end_distance, (r->path.back() - q1).norm(), 1e-15);
  EXPECT_GT(r->end_distance, 1e-3);

  const Eigen::Vector3d v =
      arm->EndEffectorPosition(q1) - arm->EndEffectorPosition(q0);  // x' for s in [0, 1]
  std::mt19937_64 rng = testing::SeededRng(9);
  for (size_t i = 0; i < r->path.size(); i += 10) {
    const VectorXd& q = r->path[i];
    const StatusOr<VectorXd> rate = PinvJointRate(*arm, q, v.head(2));
    ASSERT_THAT(rate, IsOk());
    const VectorXd qd = *rate;
    const MatrixXd j = TaskJacobian(*arm, q), m = Inertia(*arm, q);
    EXPECT_LT((j * qd - v.head(2)).norm(), 1e-12);
    const MatrixXd kernel = Eigen::FullPivLU<MatrixXd>(j).kernel();
    ASSERT_EQ(kernel.cols(), 1);
    const VectorXd null = kernel.col(0);
    const double ke = 0.5 * qd.dot(m * qd);
    // First order: q' is M-orthogonal to the null space (no descent direction along it)...
    EXPECT_LT(std::abs(null.dot(m * qd)), 1e-12 * null.norm() * (m * qd).norm());
    // ... and every other rate with the same x' costs more (|z| >= 1e-4 keeps the gain, about
    // z² NᵀMN, above the round-off of the energies).
    std::uniform_real_distribution<double> magnitude(0.1, 1.0);
    for (double scale : {1e-3, 1e-1, 1.0, 10.0}) {
      for (int trial = 0; trial < 6; ++trial) {
        const double z = (trial % 2 == 0 ? 1.0 : -1.0) * scale * magnitude(rng);
        const VectorXd other = qd + z * null;
        EXPECT_LT((j * other - v.head(2)).norm(), 1e-10 * (1.0 + scale));
        EXPECT_LE(ke, 0.5 * other.dot(m * other)) << "at sample " << i << ", scale " << scale;
      }
    }
    // The path's derivative is that rate (central differences, O(h²) with h = 0.01).
    if (i > 0 && i + 1 < r->path.size()) {
      const VectorXd fd = (r->path[i + 1] - r->path[i - 1]) / 0.02;
      EXPECT_LT((fd - qd).norm(), 1e-3 * qd.norm()) << "at sample " << i;
    }
  }
}

TEST(PinvBaseline, ArcLengthMetricGivesTheLinesLength) {
  // Under G = J_vᵀJ_v the metric speed is |x'| = |x1 − x0| for all s: length and energy in
  // closed form (G is only semidefinite on the 3R arm, which is fine for a baseline).
  const auto arm = PaperPlanar3R();
  const MetricPtr arc = *MakeRobotMetric(arm, MetricSpec::ArcLength());
  const VectorXd q0 = Vec({-0.3, 1.0, 0.5}), q1 = Vec({0.6, 0.2, 1.4});
  const StatusOr<PinvBaselineResult> r = PinvBaseline(*arc, q0, q1, {.samples = 11});
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, PinvBaselineOutcome::kCompleted) << r->message;
  const double d = (arm->EndEffectorPosition(q1) - arm->EndEffectorPosition(q0)).norm();
  EXPECT_NEAR(r->length, d, 1e-10);
  EXPECT_NEAR(r->energy, 0.5 * d * d, 1e-10);
  EXPECT_EQ(r->path.size(), 11u);
}

TEST(PinvBaseline, NonRedundantArmIsInverseKinematicsAlongTheLine) {
  // dof == task_dim: the unique rate J⁻¹x'. Closed-form IK of the 2R arm on q0's elbow branch
  // gives the path, and it ends at q1.
  const auto arm = PaperPlanar2R();
  const MetricPtr kinetic = *MakeRobotMetric(arm, MetricSpec::Kinetic());
  const VectorXd q0 = Vec({std::numbers::pi / 6, 2 * std::numbers::pi / 3});
  const VectorXd q1 = Vec({0.9, 1.2});
  const StatusOr<PinvBaselineResult> r = PinvBaseline(*kinetic, q0, q1);
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, PinvBaselineOutcome::kCompleted) << r->message;
  const Eigen::Vector3d x0 = arm->EndEffectorPosition(q0), x1 = arm->EndEffectorPosition(q1);
  for (size_t i = 0; i < r->path.size(); ++i) {
    const Eigen::Vector3d x = x0 + (static_cast<double>(i) / 100.0) * (x1 - x0);
    const double c2 = (x.squaredNorm() - 2.0) / 2.0;  // unit links
    const double t2 = std::acos(c2);                  // elbow up, as q0 and q1
    const double t1 = std::atan2(x.y(), x.x()) - std::atan2(std::sin(t2), 1.0 + c2);
    EXPECT_NEAR(r->path[i][0], t1, 1e-9) << i;
    EXPECT_NEAR(r->path[i][1], t2, 1e-9) << i;
  }
  EXPECT_LT(r->end_distance, 1e-9);
}

TEST(PinvBaseline, SpatialArmUsesThePosition) {
  const RobotPtr panda = *FindBuiltinRobot("panda");
  const MetricPtr kinetic = *MakeRobotMetric(panda, MetricSpec::Kinetic());
  const VectorXd q0 = Vec({0, -0.5, 0, -2, 0, 1.5, 0.8}),
                 q1 = Vec({0.6, -0.2, 0.3, -1.7, 0, 1.8, 0});
  const StatusOr<PinvBaselineResult> r = PinvBaseline(*kinetic, q0, q1, {.samples = 21});
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, PinvBaselineOutcome::kCompleted) << r->message;
  ExpectOnLineAtConstantSpeed(*panda, *r, q0, q1, 1e-9);
  EXPECT_GT(r->length, 0.0);
  EXPECT_GE(r->energy, 0.5 * r->length * r->length * (1 - 1e-12));  // Cauchy–Schwarz
}

TEST(PinvBaseline, LineThroughTheUnreachableHoleStopsAtTheSingularity) {
  // Links 1 and 0.5: the workspace is the annulus 0.5 <= r <= 1.5. The line (1, 0) -> (-1, 0)
  // reaches r = 0.5 (the folded arm, q2 = π, singular) at s = 0.25 and cannot go on.
  const auto arm = *PlanarArm::Create("arm", {1.0, 0.5}, {1.0, 1.0});
  const MetricPtr kinetic = *MakeRobotMetric(arm, MetricSpec::Kinetic());
  const double c = std::acos((1.0 - 1.25) / 1.0);  // q2 with |x| = 1 (law of cosines)
  const VectorXd q0 = Vec({-std::atan2(0.5 * std::sin(c), 1.0 + 0.5 * std::cos(c)), c});
  const VectorXd q1 = Vec({std::numbers::pi + q0[0], c});
  ASSERT_NEAR((arm->EndEffectorPosition(q0) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
  ASSERT_NEAR((arm->EndEffectorPosition(q1) - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  const StatusOr<PinvBaselineResult> r = PinvBaseline(*kinetic, q0, q1);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, PinvBaselineOutcome::kSingular) << r->message;
  EXPECT_THAT(r->message, ::testing::HasSubstr("singular"));
  EXPECT_GT(r->s_reached, 0.24);
  EXPECT_LE(r->s_reached, 0.25);
  EXPECT_TRUE(std::isnan(r->end_distance));
  EXPECT_TRUE(std::isfinite(r->length));
  EXPECT_TRUE(std::isfinite(r->energy));
  ASSERT_FALSE(r->path.empty());
  EXPECT_LE(r->path.size(), 26u);  // samples at s <= s_reached only
  EXPECT_LT(r->max_line_error, 1e-6);
}

TEST(PinvBaseline, RefusesWhatItCannotCompute) {
  // Fewer joints than task coordinates, no robot, bad input.
  const auto one = *PlanarArm::Create("one", {1.0}, {1.0});
  const MetricPtr m1 = *MakeRobotMetric(one, MetricSpec::Kinetic());
  EXPECT_THAT(PinvBaseline(*m1, Vec({0.0}), Vec({1.0})),
              IsErrorWithField(StatusCode::kInvalidArgument, "baseline_kind"));
  EXPECT_THAT(PinvBaseline(*MakeSphereMetric(), Vec({1, 1}), Vec({1, 2})),
              IsErrorWithField(StatusCode::kInvalidArgument, "baseline_kind"));
  const MetricPtr m3 = *MakeRobotMetric(PaperPlanar3R(), MetricSpec::Kinetic());
  EXPECT_THAT(PinvBaseline(*m3, Vec({0, 0}), Vec({1, 1, 1})),
              IsErrorWithField(StatusCode::kInvalidArgument, "q0"));
  EXPECT_THAT(PinvBaseline(*m3, Vec({0, 1, 1}), Vec({1, NAN, 1})),
              IsErrorWithField(StatusCode::kInvalidArgument, "q1[1]"));
  EXPECT_THAT(PinvBaseline(*m3, Vec({0, 1, 1}), Vec({1, 1, 1}), {.samples = 1}),
              IsErrorWithField(StatusCode::kInvalidArgument, "samples"));
  // q0 == q1: x' = 0, the arm stays put.
  const StatusOr<PinvBaselineResult> still = PinvBaseline(*m3, Vec({0, 1, 1}), Vec({0, 1, 1}));
  ASSERT_THAT(still, IsOk());
  EXPECT_EQ(still->outcome, PinvBaselineOutcome::kCompleted);
  EXPECT_EQ(still->length, 0.0);
  EXPECT_EQ(still->end_distance, 0.0);
}

// The paper's case (c): 3R, c = d = 1, q0 = 0, q̇0 = (1, 1, 1).
ShootingProblem CaseC(const VectorXd& q0, double t_final) {
  ShootingProblem p{q0, Vec({1, 1, 1}), t_final, Sampling::Count(11)};
  p.baseline_samples = 101;
  p.pinv_baseline_samples = 101;
  return p;
}

TEST(PinvBaseline, PaperCaseCStartsOutstretched) {
  // At q0 = 0 the arm is stretched along x: J's x row is zero (rank 1), and every end-effector
  // motion along the line into the workspace needs an unbounded joint rate (the bend grows like
  // √s, so even its energy ½∫q'ᵀMq' ds diverges). The joint baseline is computed; the pinv
  // baseline says why it is not.
  const auto arm = PaperPlanar3R();
  EXPECT_EQ(TaskJacobian(*arm, Vec({0, 0, 0})).row(0).norm(), 0.0);
  const MetricPtr metric = *MakeRobotMetric(arm, MetricSpec::Combined(1.0, 1.0));
  const StatusOr<ShootingResult> shot = Shoot(*metric, CaseC(Vec({0, 0, 0}), 0.25));
  ASSERT_THAT(shot, IsOk());
  ASSERT_EQ(shot->outcome, ShootingOutcome::kCompleted);
  ASSERT_TRUE(shot->pinv_baseline.has_value());
  EXPECT_EQ(shot->pinv_baseline->outcome, PinvBaselineOutcome::kSingular);
  EXPECT_THAT(shot->pinv_baseline->message, ::testing::HasSubstr("s = 0"));
  EXPECT_EQ(shot->pinv_baseline->s_reached, 0.0);
  const double geodesic = std::sqrt(shot->samples.front().speed_sq) * 0.25;
  EXPECT_GE(shot->baseline.length, geodesic * (1 - 1e-9));
}

TEST(PinvBaseline, PaperCaseCFromABentStartBesideTheGeodesic) {
  // Case (c)'s metric and rates from a bent start: both baselines complete. The joint baseline
  // shares the geodesic's ends, so it is no shorter; the pinv baseline follows the line and
  // ends elsewhere (its distance from q1 as reported).
  const auto arm = PaperPlanar3R();
  const MetricPtr metric = *MakeRobotMetric(arm, MetricSpec::Combined(1.0, 1.0));
  const VectorXd q0 = Vec({0.0, 0.6, 0.6});
  const StatusOr<ShootingResult> shot = Shoot(*metric, CaseC(q0, 0.25));
  ASSERT_THAT(shot, IsOk());
  ASSERT_EQ(shot->outcome, ShootingOutcome::kCompleted);
  ASSERT_TRUE(shot->pinv_baseline.has_value());
  const PinvBaselineResult& pinv = *shot->pinv_baseline;
  ASSERT_EQ(pinv.outcome, PinvBaselineOutcome::kCompleted) << pinv.message;
  const VectorXd q1 = shot->samples.back().q;
  ExpectOnLineAtConstantSpeed(*arm, pinv, q0, q1, 1e-9);
  EXPECT_NEAR(pinv.end_distance, (pinv.path.back() - q1).norm(), 1e-15);
  const double geodesic = std::sqrt(shot->samples.front().speed_sq) * 0.25;
  EXPECT_GE(shot->baseline.length, geodesic * (1 - 1e-9));
  EXPECT_GT(pinv.length, 0.0);
  // An independent integration of the same rate by explicit midpoint steps on a fine grid.
  const Eigen::Vector3d v = arm->EndEffectorPosition(q1) - arm->EndEffectorPosition(q0);
  VectorXd q = q0;
  const int steps = 4000;
  for (int i = 0; i < steps; ++i) {
    const VectorXd k1 = *PinvJointRate(*arm, q, v.head(2));
    const VectorXd mid = q + 0.5 / steps * k1;
    q += *PinvJointRate(*arm, mid, v.head(2)) / steps;
  }
  EXPECT_NEAR((q - q1).norm(), pinv.end_distance, 1e-6);
}

}  // namespace
}  // namespace geodesic
