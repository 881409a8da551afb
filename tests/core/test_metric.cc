// The geometry written once on top of Metric: validation, definiteness checks, Christoffel
// symbols and the geodesic acceleration, checked on robot metrics and closed-form manifolds.

#include "geodesic/metric.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"

namespace geodesic {
namespace {

using testing::FiniteDifferenceChristoffel;
using testing::FixedMatrixMetric;
using ::testing::HasSubstr;
using testing::IsErrorWithField;
using testing::IsOk;
using testing::RandomVector;
using testing::RelativeMaxDiff;
using testing::SeededRng;

struct NamedMetric {
  const char* name;
  MetricPtr metric;
  double lo, hi;  // sampling box for q (inside the chart)
};

std::vector<NamedMetric> AllMetrics() {
  const auto arm4 = *PlanarArm::Create("arm4", {0.7, 1.2, 0.5, 0.9}, {1.5, 0.3, 0.8, 1.1});
  return {
      {"2R arc-length", *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kArcLength}), 0.3, 2.8},
      {"2R kinetic", *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic}), -3, 3},
      {"3R combined", *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1, 1}), -3, 3},
      {"4R combined", *MakeRobotMetric(arm4, {MetricKind::kCombined, 0.5, 2}), -3, 3},
      {"sphere", MakeSphereMetric(), 0.4, 2.7},
      {"poincare", MakePoincareMetric(), 0.3, 2.0},
  };
}

TEST(Christoffel, MatchesFiniteDifferencesAndIsSymmetric) {
  auto rng = SeededRng(20261213);
  for (const NamedMetric& m : AllMetrics()) {
    const int n = m.metric->dim();
    for (int trial = 0; trial < 8; ++trial) {
      const VectorXd q = RandomVector(rng, n, m.lo, m.hi);
      const StatusOr<std::vector<MatrixXd>> gamma = ChristoffelSymbols(*m.metric, q);
      ASSERT_THAT(gamma, IsOk()) << m.name;
      const std::vector<MatrixXd> fd = FiniteDifferenceChristoffel(*m.metric, q);
      ASSERT_EQ(gamma->size(), static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) {
        EXPECT_LT(RelativeMaxDiff((*gamma)[i], fd[i]), 1e-7)
            << m.name << " i = " << i << " q = " << q.transpose();
        EXPECT_LT(((*gamma)[i] - (*gamma)[i].transpose()).cwiseAbs().maxCoeff(), 1e-13)
            << m.name << ": Γ^" << i << " not symmetric in its lower indices";
      }
    }
  }
}

TEST(Christoffel, SphereClosedForm) {
  // Γ^θ_φφ = −sinθ cosθ, Γ^φ_θφ = Γ^φ_φθ = cotθ, all others 0.
  const VectorXd q = (VectorXd(2) << 0.7, 1.9).finished();
  const auto gamma = *ChristoffelSymbols(*MakeSphereMetric(), q);
  Eigen::Matrix2d g0, g1;
  g0 << 0, 0, 0, -std::sin(0.7) * std::cos(0.7);
  g1 << 0, 1 / std::tan(0.7), 1 / std::tan(0.7), 0;
  EXPECT_LT(RelativeMaxDiff(gamma[0], g0), 1e-15);
  EXPECT_LT(RelativeMaxDiff(gamma[1], g1), 1e-15);
}

TEST(GeodesicAcceleration, EqualsMinusGammaContractedTwice) {
  auto rng = SeededRng(31337);
  for (const NamedMetric& m : AllMetrics()) {
    const int n = m.metric->dim();
    GeometryWorkspace ws;
    for (int trial = 0; trial < 8; ++trial) {
      const VectorXd q = RandomVector(rng, n, m.lo, m.hi);
      const VectorXd qd = RandomVector(rng, n, -2, 2);
      const auto gamma = *ChristoffelSymbols(*m.metric, q);
      VectorXd expected(n);
      for (int i = 0; i < n; ++i) expected[i] = -qd.dot(gamma[i] * qd);
      VectorXd acc;
      double rcond = -1;
      ASSERT_TRUE(GeodesicAcceleration(*m.metric, q, qd, &ws, &acc, &rcond)) << m.name;
      EXPECT_GT(rcond, 0.0);
      EXPECT_LT((acc - expected).norm(), 1e-12 * std::max(1.0, expected.norm())) << m.name;
    }
    EXPECT_EQ(ws.metric_evaluations, 8);
  }
}

TEST(GeodesicAcceleration, FailsOnSingularMetric) {
  const FixedMatrixMetric singular((MatrixXd(2, 2) << 1, 1, 1, 1).finished());
  GeometryWorkspace ws;
  VectorXd acc;
  double rcond = 1;
  EXPECT_FALSE(
      GeodesicAcceleration(singular, VectorXd::Zero(2), VectorXd::Ones(2), &ws, &acc, &rcond));
  EXPECT_LT(rcond, 1e-15);
}

TEST(MetricSpeedSquared, IsQuadraticForm) {
  const MetricPtr m = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1, 1});
  GeometryWorkspace ws;
  // At q = 0, g is eq. 14 at 0 = [[23,14,6],[14,9,4],[6,4,2]]; q̇ = (1,1,1) gives the sum: 82.
  EXPECT_NEAR(MetricSpeedSquared(*m, VectorXd::Zero(3), VectorXd::Ones(3), &ws), 82.0, 1e-12);
  EXPECT_EQ(ws.metric_evaluations, 1);
}

TEST(CholeskyRcond, IsRatioOfExtremePivotsSquared) {
  Eigen::LLT<MatrixXd> llt((MatrixXd(2, 2) << 4, 0, 0, 1e-6).finished());
  EXPECT_NEAR(CholeskyRcond(llt), 1e-6 / 4, 1e-20);
  Eigen::LLT<MatrixXd> id(MatrixXd::Identity(3, 3));
  EXPECT_EQ(CholeskyRcond(id), 1.0);
}

TEST(Validate, ConfigurationNamesFieldAndIndex) {
  const MetricPtr m = MakeSphereMetric();
  EXPECT_THAT(ValidateConfiguration(*m, VectorXd::Zero(2), "q0"), IsOk());
  const Status size = ValidateConfiguration(*m, VectorXd::Zero(3), "q0");
  EXPECT_THAT(size, IsErrorWithField(StatusCode::kInvalidArgument, "q0"));
  EXPECT_EQ(size.message(), "expected 2 entries, got 3");
  const Status nan = ValidateConfiguration(
      *m, (VectorXd(2) << 0, std::numeric_limits<double>::quiet_NaN()).finished(), "q0");
  EXPECT_EQ(nan.ToString(), "INVALID_ARGUMENT: q0[1]: is NaN");
  const Status inf = ValidateFiniteVector(
      (VectorXd(2) << -std::numeric_limits<double>::infinity(), 0).finished(), 2, "qd0");
  EXPECT_EQ(inf.ToString(), "INVALID_ARGUMENT: qd0[0]: is -Inf");
}

TEST(CheckPositiveDefinite, NamesPointAndReason) {
  GeometryWorkspace ws;
  const MetricPtr arc2 = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kArcLength});
  EXPECT_THAT(CheckPositiveDefinite(*arc2, (VectorXd(2) << 0.1, 1.0).finished(), "q0", &ws),
              IsOk());
  // Stretched arm (θ2 = 0): det G = l1² l2² sin²θ2 = 0.
  const Status s = CheckPositiveDefinite(*arc2, (VectorXd(2) << 0.5, 0.0).finished(), "q0", &ws);
  EXPECT_THAT(s, IsErrorWithField(StatusCode::kFailedPrecondition, "q0"));
  EXPECT_THAT(s.message(), HasSubstr("(0.5, 0)"));
  EXPECT_THAT(s.message(), HasSubstr("arc-length metric of planar2r"));

  const FixedMatrixMetric indefinite((MatrixXd(2, 2) << 1, 0, 0, -1).finished());
  const Status i = CheckPositiveDefinite(indefinite, VectorXd::Zero(2), "q1", &ws);
  EXPECT_THAT(i, IsErrorWithField(StatusCode::kFailedPrecondition, "q1"));
  EXPECT_THAT(i.message(), HasSubstr("not positive definite at q = (0, 0)"));

  const FixedMatrixMetric asym((MatrixXd(2, 2) << 1, 0.5, 0, 1).finished());
  EXPECT_THAT(CheckPositiveDefinite(asym, VectorXd::Zero(2), "q0", &ws).message(),
              HasSubstr("not symmetric"));

  const FixedMatrixMetric ill((MatrixXd(2, 2) << 1, 0, 0, 1e-14).finished());
  const Status r = CheckPositiveDefinite(ill, VectorXd::Zero(2), "q0", &ws);
  EXPECT_THAT(r.message(), HasSubstr("rcond 1e-14 < 1e-12"));
  EXPECT_THAT(CheckPositiveDefinite(ill, VectorXd::Zero(2), "q0", &ws, 1e-15), IsOk());

  // Poincaré at y = 0 is infinite, not NaN-propagated.
  EXPECT_THAT(CheckPositiveDefinite(*MakePoincareMetric(), VectorXd::Zero(2), "q0", &ws).message(),
              HasSubstr("non-finite"));
  // Bad sizes come back as INVALID_ARGUMENT before any evaluation.
  EXPECT_THAT(CheckPositiveDefinite(indefinite, VectorXd::Zero(3), "q0", &ws),
              IsErrorWithField(StatusCode::kInvalidArgument, "q0"));
}

TEST(MetricEval, ResizeKeepsStorageAcrossOrders) {
  MetricEval e;
  e.Resize(3, 2);
  EXPECT_EQ(e.dg.size(), 3u);
  EXPECT_EQ(e.d2g.size(), 9u);
  const double* p = e.dg[1].data();
  e.Resize(3, 0);
  e.Resize(3, 1);
  EXPECT_EQ(e.dg[1].data(), p);
  e.Resize(2, 1);
  EXPECT_EQ(e.g.rows(), 2);
  EXPECT_EQ(e.dg.size(), 2u);
  EXPECT_EQ(e.dg[0].rows(), 2);
}

}  // namespace
}  // namespace geodesic
