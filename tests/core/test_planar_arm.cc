// PlanarArm and its metrics against the paper's closed forms (eqs. 9, 11, 14), against
// J_iᵀJ_i built from finite-difference Jacobians, and exact derivatives against finite
// differences.

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"

namespace geodesic {
namespace {

using testing::EvalG;
using testing::EvalMetric;
using testing::FiniteDifferenceD2g;
using testing::FiniteDifferenceDg;
using testing::IsErrorWithField;
using testing::IsOk;
using testing::RandomVector;
using testing::RelativeMaxDiff;
using testing::SeededRng;

MetricPtr Make(RobotPtr robot, MetricKind kind, double c = 1.0, double d = 1.0) {
  StatusOr<MetricPtr> m = MakeRobotMetric(std::move(robot), MetricSpec{kind, c, d});
  EXPECT_THAT(m, IsOk());
  return *m;
}

// Translational Jacobian of tip `link` by central differences (independent of the metric code).
Eigen::MatrixXd FdTipJacobian(const PlanarArm& arm, const VectorXd& q, int link) {
  const double h = 1e-6;
  Eigen::MatrixXd j(2, arm.dof());
  for (int k = 0; k < arm.dof(); ++k) {
    VectorXd qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    j.col(k) = (arm.TipPosition(qp, link) - arm.TipPosition(qm, link)).head<2>() / (2 * h);
  }
  return j;
}

TEST(PlanarArm, ForwardKinematicsOfPaperArm) {
  const auto arm = PaperPlanar2R();
  const VectorXd q = (VectorXd(2) << std::numbers::pi / 6, 2 * std::numbers::pi / 3).finished();
  // Paper eq. 7: r = (l1 c1 + l2 c12, l1 s1 + l2 s12) = (0, 1) at the case (a) start.
  const Eigen::Vector3d r = arm->EndEffectorPosition(q);
  EXPECT_NEAR(r.x(), 0.0, 1e-15);
  EXPECT_NEAR(r.y(), 1.0, 1e-15);
  EXPECT_EQ(r.z(), 0.0);
  EXPECT_NEAR((arm->TipPosition(q, 0) - Eigen::Vector3d(std::sqrt(3) / 2, 0.5, 0)).norm(), 0,
              1e-15);
}

TEST(PlanarArm, ArcLengthMetricIsPaperEq9) {
  auto rng = SeededRng(9);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd len = RandomVector(rng, 2, 0.3, 2.0);
    const auto arm = *PlanarArm::Create("arm", {len[0], len[1]}, {1.0, 2.0});
    const MetricPtr g = Make(arm, MetricKind::kArcLength);
    const VectorXd q = RandomVector(rng, 2, -4, 4);
    const double l1 = len[0], l2 = len[1], c2 = std::cos(q[1]);
    Eigen::Matrix2d expected;
    expected << l1 * l1 + l2 * l2 + 2 * l1 * l2 * c2, l1 * l2 * c2 + l2 * l2,
        l1 * l2 * c2 + l2 * l2, l2 * l2;
    EXPECT_LT(RelativeMaxDiff(EvalG(*g, q), expected), 1e-14) << "q = " << q.transpose();
  }
}

TEST(PlanarArm, KineticMetricIsPaperEq11) {
  auto rng = SeededRng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd p = RandomVector(rng, 4, 0.3, 2.0);
    const double l1 = p[0], l2 = p[1], m1 = p[2], m2 = p[3];
    const auto arm = *PlanarArm::Create("arm", {l1, l2}, {m1, m2});
    const MetricPtr g = Make(arm, MetricKind::kKinetic);
    const VectorXd q = RandomVector(rng, 2, -4, 4);
    const double c2 = std::cos(q[1]);
    Eigen::Matrix2d expected;
    expected << (m1 + m2) * l1 * l1 + 2 * m2 * l1 * l2 * c2 + m2 * l2 * l2,
        m2 * l2 * l2 + m2 * l1 * l2 * c2, m2 * l2 * l2 + m2 * l1 * l2 * c2, m2 * l2 * l2;
    EXPECT_LT(RelativeMaxDiff(EvalG(*g, q), expected), 1e-14) << "q = " << q.transpose();
  }
}

TEST(PlanarArm, CombinedUnitMetricIsPaperEq14) {
  const MetricPtr g = Make(PaperPlanar3R(), MetricKind::kCombined, 1.0, 1.0);
  auto rng = SeededRng(14);
  for (int trial = 0; trial < 25; ++trial) {
    // Trial 0 is q = 0, the case (c) start; the rest are random.
    const VectorXd q = trial == 0 ? VectorXd::Zero(3) : RandomVector(rng, 3, -4, 4);
    const double c2 = std::cos(q[1]), c3 = std::cos(q[2]), c23 = std::cos(q[1] + q[2]);
    Eigen::Matrix3d m;
    m << 9 + 6 * c2 + 4 * c3 + 4 * c23, 5 + 3 * c2 + 4 * c3 + 2 * c23, 2 + 2 * c23 + 2 * c3,
        5 + 3 * c2 + 4 * c3 + 2 * c23, 5 + 4 * c3, 2 + 2 * c3,  //
        2 + 2 * c23 + 2 * c3, 2 + 2 * c3, 2;
    EXPECT_LT(RelativeMaxDiff(EvalG(*g, q), m), 1e-14) << "q = " << q.transpose();
  }
  Eigen::Matrix3d at_zero;
  at_zero << 23, 14, 6, 14, 9, 4, 6, 4, 2;
  EXPECT_LT(RelativeMaxDiff(EvalG(*g, VectorXd::Zero(3)), at_zero), 1e-15);
}

TEST(PlanarArm, MetricsEqualJacobianProductsForGeneralArm) {
  auto rng = SeededRng(4242);
  for (int n : {1, 2, 3, 4, 6}) {
    const VectorXd len = RandomVector(rng, n, 0.2, 1.5);
    const VectorXd mass = RandomVector(rng, n, 0.1, 3.0);
    const auto arm = *PlanarArm::Create("arm", std::vector<double>(len.data(), len.data() + n),
                                        std::vector<double>(mass.data(), mass.data() + n));
    const double c = 0.7, d = 1.9;
    const MetricPtr arc = Make(arm, MetricKind::kArcLength);
    const MetricPtr kin = Make(arm, MetricKind::kKinetic);
    const MetricPtr comb = Make(arm, MetricKind::kCombined, c, d);
    for (int trial = 0; trial < 5; ++trial) {
      const VectorXd q = RandomVector(rng, n, -4, 4);
      Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) {
        const Eigen::MatrixXd j = FdTipJacobian(*arm, q, i);
        m += mass[i] * j.transpose() * j;
      }
      const Eigen::MatrixXd jee = FdTipJacobian(*arm, q, n - 1);
      const Eigen::MatrixXd g = jee.transpose() * jee;
      EXPECT_LT(RelativeMaxDiff(EvalG(*arc, q), g), 1e-8) << "n = " << n;
      EXPECT_LT(RelativeMaxDiff(EvalG(*kin, q), m), 1e-8) << "n = " << n;
      EXPECT_LT(RelativeMaxDiff(EvalG(*comb, q), c * g + d * m), 1e-8) << "n = " << n;
    }
  }
}

TEST(PlanarArm, WeightedMetricIsLinearInTheWeights) {
  // The fused pass with weights (c, ρ², d) equals c·G + ρ²·J_ωᵀJ_ω + d·M evaluated one by one.
  const auto arm = *PlanarArm::Create("arm", {0.9, 1.3, 0.6}, {1.1, 0.4, 2.0});
  auto rng = SeededRng(77);
  const VectorXd q = RandomVector(rng, 3, -3, 3);
  MetricEval fused, g, rot, m;
  arm->WeightedMetric(q, {0.3, 0.7, 2.5}, 2, &fused);
  arm->WeightedMetric(q, {1.0, 0.0, 0.0}, 2, &g);
  arm->WeightedMetric(q, {0.0, 1.0, 0.0}, 2, &rot);
  arm->WeightedMetric(q, {0.0, 0.0, 1.0}, 2, &m);
  EXPECT_LT(RelativeMaxDiff(fused.g, 0.3 * g.g + 0.7 * rot.g + 2.5 * m.g), 1e-14);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(RelativeMaxDiff(fused.dg[k], 0.3 * g.dg[k] + 2.5 * m.dg[k]), 1e-14);
  }
  for (int k = 0; k < 9; ++k) {
    EXPECT_LT(RelativeMaxDiff(fused.d2g[k], 0.3 * g.d2g[k] + 2.5 * m.d2g[k]), 1e-14);
  }
  // The rotation term is J_ωᵀJ_ω, and G is J_vᵀJ_v, from the Jacobians the arm reports.
  Eigen::Matrix3Xd jv, jw;
  arm->EndEffectorJacobian(q, &jv, &jw);
  EXPECT_LT(RelativeMaxDiff(rot.g, jw.transpose() * jw), 1e-15);
  EXPECT_LT(RelativeMaxDiff(g.g, jv.transpose() * jv), 1e-14);
}

TEST(PlanarArm, JacobianAndChainPointsMatchForwardKinematics) {
  const auto arm = *PlanarArm::Create("arm", {0.9, 1.3, 0.6}, {1.1, 0.4, 2.0});
  auto rng = SeededRng(78);
  const VectorXd q = RandomVector(rng, 3, -3, 3);
  Eigen::Matrix3Xd jv, jw;
  arm->EndEffectorJacobian(q, &jv, &jw);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    VectorXd qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    const Eigen::Vector3d fd =
        (arm->EndEffectorPosition(qp) - arm->EndEffectorPosition(qm)) / (2 * h);
    EXPECT_LT((jv.col(k) - fd).norm(), 1e-9) << "column " << k;
  }
  const std::vector<Eigen::Vector3d> points = arm->ChainPoints(q);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points.front(), Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT((points[static_cast<size_t>(i) + 1] - arm->TipPosition(q, i)).norm(), 1e-15);
    EXPECT_NEAR((points[static_cast<size_t>(i) + 1] - points[static_cast<size_t>(i)]).norm(),
                arm->lengths()[static_cast<size_t>(i)], 1e-15);
  }
}

class ArmDerivatives : public ::testing::TestWithParam<MetricKind> {};

TEST_P(ArmDerivatives, ExactDerivativesMatchCentralDifferences) {
  auto rng = SeededRng(1000 + static_cast<int>(GetParam()));
  for (int n : {2, 3, 5}) {
    const VectorXd len = RandomVector(rng, n, 0.3, 1.5);
    const VectorXd mass = RandomVector(rng, n, 0.2, 2.0);
    const auto arm = *PlanarArm::Create("arm", std::vector<double>(len.data(), len.data() + n),
                                        std::vector<double>(mass.data(), mass.data() + n));
    const MetricPtr metric = Make(arm, GetParam(), 0.8, 1.3);
    for (int trial = 0; trial < 5; ++trial) {
      const VectorXd q = RandomVector(rng, n, -3.5, 3.5);
      const MetricEval e = EvalMetric(*metric, q, 2);
      for (int k = 0; k < n; ++k) {
        EXPECT_LT(RelativeMaxDiff(e.dg[k], FiniteDifferenceDg(*metric, q, k)), 1e-8)
            << "n = " << n << ", k = " << k << ", q = " << q.transpose();
        EXPECT_LT((e.dg[k] - e.dg[k].transpose()).cwiseAbs().maxCoeff(), 1e-14);
        for (int l = 0; l < n; ++l) {
          EXPECT_LT(RelativeMaxDiff(e.d2g[k * n + l], FiniteDifferenceD2g(*metric, q, k, l)), 1e-8)
              << "n = " << n << ", k = " << k << ", l = " << l;
          EXPECT_LT(RelativeMaxDiff(e.d2g[k * n + l], e.d2g[l * n + k]), 1e-14);
        }
      }
      // Lower orders fill the same g.
      EXPECT_LT(RelativeMaxDiff(EvalMetric(*metric, q, 0).g, e.g), 1e-15);
      EXPECT_LT(RelativeMaxDiff(EvalMetric(*metric, q, 1).dg[n - 1], e.dg[n - 1]), 1e-15);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ArmDerivatives,
                         ::testing::Values(MetricKind::kArcLength, MetricKind::kKinetic,
                                           MetricKind::kCombined));

TEST(PlanarArm, CreateRejectsBadParameters) {
  const double nan = std::nan("");
  EXPECT_THAT(PlanarArm::Create("a", {}, {}),
              IsErrorWithField(StatusCode::kInvalidArgument, "link_lengths"));
  EXPECT_THAT(PlanarArm::Create("a", {1, 1}, {1}),
              IsErrorWithField(StatusCode::kInvalidArgument, "tip_masses"));
  EXPECT_THAT(PlanarArm::Create("a", {1, -1}, {1, 1}),
              IsErrorWithField(StatusCode::kInvalidArgument, "link_lengths[1]"));
  EXPECT_THAT(PlanarArm::Create("a", {0, 1}, {1, 1}),
              IsErrorWithField(StatusCode::kInvalidArgument, "link_lengths[0]"));
  EXPECT_THAT(PlanarArm::Create("a", {1, nan}, {1, 1}),
              IsErrorWithField(StatusCode::kInvalidArgument, "link_lengths[1]"));
  EXPECT_THAT(PlanarArm::Create("a", {1, 1}, {1, 0}),
              IsErrorWithField(StatusCode::kInvalidArgument, "tip_masses[1]"));
  EXPECT_THAT(PlanarArm::Create("a", {1, 1}, {INFINITY, 1}),
              IsErrorWithField(StatusCode::kInvalidArgument, "tip_masses[0]"));
  EXPECT_THAT(PlanarArm::Create("a", std::vector<double>(PlanarArm::kMaxJoints + 1, 1.0),
                                std::vector<double>(PlanarArm::kMaxJoints + 1, 1.0)),
              IsErrorWithField(StatusCode::kInvalidArgument, "link_lengths"));
  JointLimits bad = JointLimits::Unbounded(2, false);
  bad.lower[1] = 1.0;
  bad.upper[1] = 0.0;
  EXPECT_THAT(PlanarArm::Create("a", {1, 1}, {1, 1}, bad),
              IsErrorWithField(StatusCode::kInvalidArgument, "limits.lower[1]"));
  EXPECT_THAT(PlanarArm::Create("a", {1, 1}, {1, 1}, JointLimits::Unbounded(3, false)),
              IsErrorWithField(StatusCode::kInvalidArgument, "limits.lower"));
}

TEST(JointLimits, ContainsNamesTheJoint) {
  JointLimits limits = JointLimits::Unbounded(3, false);
  limits.lower[2] = -1.0;
  limits.upper[2] = 1.0;
  EXPECT_FALSE(limits.IsBounded(0));
  EXPECT_TRUE(limits.IsBounded(2));
  EXPECT_THAT(limits.Contains(VectorXd::Zero(3), "q0"), IsOk());
  EXPECT_THAT(limits.Contains((VectorXd(3) << 0, 0, 1.5).finished(), "q0"),
              IsErrorWithField(StatusCode::kOutOfRange, "q0[2]"));
  EXPECT_THAT(limits.Contains((VectorXd(3) << 0, std::nan(""), 0).finished(), "q0"),
              IsErrorWithField(StatusCode::kOutOfRange, "q0[1]"));
  EXPECT_THAT(limits.Contains(VectorXd::Zero(2), "q0"),
              IsErrorWithField(StatusCode::kInvalidArgument, "q0"));
}

TEST(MetricSpec, ValidatesWeights) {
  EXPECT_THAT((MetricSpec{MetricKind::kCombined, 1, 1}.Validate()), IsOk());
  EXPECT_THAT((MetricSpec{MetricKind::kCombined, -1, 1}.Validate()),
              IsErrorWithField(StatusCode::kInvalidArgument, "metric.c"));
  EXPECT_THAT((MetricSpec{MetricKind::kCombined, 1, std::nan("")}.Validate()),
              IsErrorWithField(StatusCode::kInvalidArgument, "metric.d"));
  EXPECT_THAT((MetricSpec{MetricKind::kCombined, 0, 0}.Validate()),
              IsErrorWithField(StatusCode::kInvalidArgument, "metric"));
  EXPECT_THAT((MetricSpec{MetricKind::kCombined, INFINITY, 1}.Validate()),
              IsErrorWithField(StatusCode::kInvalidArgument, "metric.c"));
  EXPECT_THAT(MakeRobotMetric(nullptr, MetricSpec{}),
              IsErrorWithField(StatusCode::kInvalidArgument, "robot"));
  EXPECT_THAT(MakeRobotMetric(PaperPlanar2R(), MetricSpec{MetricKind::kCombined, -1, 1}),
              IsErrorWithField(StatusCode::kInvalidArgument, "metric.c"));
}

TEST(RobotMetric, ArcLengthOnRedundantArmIsConstructibleButRejectedAtCheck) {
  // Design choice: MakeRobotMetric succeeds; the metric reports its structural rank deficiency
  // and CheckPositiveDefinite (hence Shoot) fails with that reason.
  const StatusOr<MetricPtr> m =
      MakeRobotMetric(PaperPlanar3R(), MetricSpec{MetricKind::kArcLength});
  ASSERT_THAT(m, IsOk());
  ASSERT_TRUE((*m)->StructuralRankDeficiency().has_value());
  EXPECT_EQ(*(*m)->StructuralRankDeficiency(),
            "arc-length metric of a planar 3-joint arm has rank 2 < 3; use the kinetic, "
            "combined or pose metric");
  GeometryWorkspace ws;
  const Status s = CheckPositiveDefinite(**m, VectorXd::Constant(3, 0.4), "q0", &ws);
  EXPECT_THAT(s, IsErrorWithField(StatusCode::kFailedPrecondition, "q0"));
  EXPECT_THAT(s.message(), ::testing::HasSubstr("rank 2 < 3"));
  EXPECT_THAT(s.message(), ::testing::HasSubstr("(0.4, 0.4, 0.4)"));
  // Its g is still evaluable (PSD, rank 2) for baselines and plotting.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(EvalG(**m, VectorXd::Constant(3, 0.4)));
  EXPECT_NEAR(eig.eigenvalues()[0], 0.0, 1e-14);
  EXPECT_GT(eig.eigenvalues()[1], 1e-3);

  // The 2R arm has no structural deficiency; the combined metric with d = 0 on 3R does.
  EXPECT_FALSE((*MakeRobotMetric(PaperPlanar2R(), MetricSpec{MetricKind::kArcLength}))
                   ->StructuralRankDeficiency());
  EXPECT_TRUE((*MakeRobotMetric(PaperPlanar3R(), MetricSpec{MetricKind::kCombined, 1, 0}))
                  ->StructuralRankDeficiency());
  EXPECT_FALSE((*MakeRobotMetric(PaperPlanar3R(), MetricSpec{MetricKind::kCombined, 0, 1}))
                   ->StructuralRankDeficiency());
}

TEST(RobotMetric, DescribeNamesKindAndRobot) {
  EXPECT_EQ((*MakeRobotMetric(PaperPlanar2R(), MetricSpec{MetricKind::kKinetic}))->Describe(),
            "kinetic-energy metric of planar2r");
  EXPECT_EQ((*MakeRobotMetric(PaperPlanar2R(), MetricSpec{MetricKind::kArcLength}))->Describe(),
            "arc-length metric of planar2r");
  EXPECT_THAT(
      (*MakeRobotMetric(PaperPlanar3R(), MetricSpec{MetricKind::kCombined, 2, 1}))->Describe(),
      ::testing::HasSubstr("planar3r"));
  EXPECT_EQ(PaperPlanar3R()->dof(), 3);
  EXPECT_EQ(PaperPlanar3R()->name(), "planar3r");
}

}  // namespace
}  // namespace geodesic
