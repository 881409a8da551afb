// The joint-interpolation baseline against closed forms, and against the geodesic.

#include "geodesic/baseline.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/solver_args.h"
#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/shooting.h"

namespace geodesic {
namespace {

using testing::Shoot;
using testing::ShootArgs;

using testing::ConstantMetric;
using testing::IsErrorWithField;
using testing::IsOk;

TEST(Baseline, ConstantMetricIsExact) {
  // g = A constant: q(s) is a geodesic; length √(ΔᵀAΔ), energy ½ ΔᵀAΔ.
  const MatrixXd a = (MatrixXd(3, 3) << 2, 0.5, 0, 0.5, 1, 0.2, 0, 0.2, 3).finished();
  const ConstantMetric metric(a);
  const VectorXd q0 = (VectorXd(3) << 0.1, -0.4, 2.0).finished();
  const VectorXd q1 = (VectorXd(3) << 1.3, 0.6, -1.0).finished();
  const StatusOr<BaselineResult> r = JointInterpolationBaseline(metric, q0, q1, 5, 3);
  ASSERT_THAT(r, IsOk());
  const VectorXd d = q1 - q0;
  EXPECT_NEAR(r->length, std::sqrt(d.dot(a * d)), 1e-14);
  EXPECT_NEAR(r->energy, 0.5 * d.dot(a * d), 1e-14);
  ASSERT_EQ(r->path.size(), 5u);
  EXPECT_EQ(r->path.front(), q0);
  EXPECT_EQ(r->path.back(), q1);
  EXPECT_LT(r->quadrature_error, 1e-14);
  EXPECT_LT((r->path[2] - 0.5 * (q0 + q1)).norm(), 1e-15);
  EXPECT_TRUE(r->ee_path.empty());
}

TEST(Baseline, SphereMeridianAndParallel) {
  const MetricPtr sphere = MakeSphereMetric();
  // Meridian (φ fixed) is a great circle: length |Δθ|.
  const StatusOr<BaselineResult> m =
      JointInterpolationBaseline(*sphere, Eigen::Vector2d(0.3, 1.0), Eigen::Vector2d(2.5, 1.0));
  ASSERT_THAT(m, IsOk());
  EXPECT_NEAR(m->length, 2.2, 1e-13);
  EXPECT_NEAR(m->length, SphereDistance(Eigen::Vector2d(0.3, 1.0), Eigen::Vector2d(2.5, 1.0)),
              1e-13);
  EXPECT_NEAR(m->energy, 0.5 * 2.2 * 2.2, 1e-13);
  // A parallel (θ fixed) is not a geodesic: length sinθ·|Δφ| exceeds the great-circle distance.
  const StatusOr<BaselineResult> p =
      JointInterpolationBaseline(*sphere, Eigen::Vector2d(0.6, -1.0), Eigen::Vector2d(0.6, 2.0));
  ASSERT_THAT(p, IsOk());
  EXPECT_NEAR(p->length, std::sin(0.6) * 3.0, 1e-13);
  EXPECT_GT(p->length, SphereDistance(Eigen::Vector2d(0.6, -1.0), Eigen::Vector2d(0.6, 2.0)));
}

TEST(Baseline, PoincareVerticalLineHasNonPolynomialIntegrand) {
  // q(s) = (x, y0 + s Δy): speed |Δy|/y(s), length |ln(y1/y0)|, energy ½ Δy²/(y0 y1).
  const double y0 = 0.2, y1 = 3.0;
  const StatusOr<BaselineResult> r = JointInterpolationBaseline(
      *MakePoincareMetric(), Eigen::Vector2d(0.5, y0), Eigen::Vector2d(0.5, y1));
  ASSERT_THAT(r, IsOk());
  EXPECT_NEAR(r->length, std::log(y1 / y0), 1e-12);
  EXPECT_NEAR(r->energy, 0.5 * (y1 - y0) * (y1 - y0) / (y0 * y1), 1e-11);
  EXPECT_GE(r->energy, 0.5 * r->length * r->length);  // Cauchy–Schwarz
}

TEST(Baseline, GeodesicOfCaseAIsShorterAndStraight) {
  // Case (a) to t = 1.2: the geodesic's end effector travels √3·1.2 on a straight line. Joint
  // interpolation between the same endpoints must be longer (a curved end-effector path).
  const MetricPtr arc = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kArcLength});
  const VectorXd q0 = Eigen::Vector2d(std::numbers::pi / 6, 2 * std::numbers::pi / 3);
  ShootArgs o;
  o.t_final = 1.2;
  o.sampling = Sampling::Count(2);
  const StatusOr<ShootingResult> shot = Shoot(*arc, q0, Eigen::Vector2d(1, 1), o);
  ASSERT_THAT(shot, IsOk());
  const VectorXd q1 = shot->samples.back().q;
  const double geodesic_length = std::sqrt(3.0) * 1.2;

  const StatusOr<BaselineResult> base = JointInterpolationBaseline(*arc, q0, q1, 201);
  ASSERT_THAT(base, IsOk());
  EXPECT_GT(base->length, geodesic_length * 1.01);
  ASSERT_EQ(base->ee_path.size(), 201u);
  // The baseline's length under G is its end-effector path length: check by summing chords.
  double chords = 0.0;
  for (size_t i = 1; i < base->ee_path.size(); ++i) {
    chords += (base->ee_path[i] - base->ee_path[i - 1]).norm();
  }
  EXPECT_NEAR(base->length, chords, 1e-4 * chords);
  // Both end at the same end-effector point, which the straight line reaches in √3·1.2.
  EXPECT_NEAR((base->ee_path.front() - base->ee_path.back()).norm(), geodesic_length, 1e-9);
}

TEST(Baseline, WorksOnRankDeficientMetric) {
  // The 3R arc-length metric is only PSD, but the end-effector path length is well defined.
  const MetricPtr arc3 = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kArcLength});
  const StatusOr<BaselineResult> r =
      JointInterpolationBaseline(*arc3, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, 0, 0));
  ASSERT_THAT(r, IsOk());
  EXPECT_NEAR(r->length, 3.0 * 0.5, 1e-13);  // the stretched arm rotates rigidly: radius 3
}

TEST(Baseline, RejectsBadInput) {
  const MetricPtr m = MakeSphereMetric();
  const Eigen::Vector2d q(1, 1);
  EXPECT_THAT(JointInterpolationBaseline(*m, Eigen::Vector3d(1, 1, 1), q),
              IsErrorWithField(StatusCode::kInvalidArgument, "q0"));
  EXPECT_THAT(JointInterpolationBaseline(*m, q, Eigen::Vector2d(1, NAN)),
              IsErrorWithField(StatusCode::kInvalidArgument, "q1[1]"));
  EXPECT_THAT(JointInterpolationBaseline(*m, q, q, 1),
              IsErrorWithField(StatusCode::kInvalidArgument, "samples"));
  EXPECT_THAT(JointInterpolationBaseline(*m, q, q, 2'000'000),
              IsErrorWithField(StatusCode::kInvalidArgument, "samples"));
  EXPECT_THAT(JointInterpolationBaseline(*m, q, q, 11, 0),
              IsErrorWithField(StatusCode::kInvalidArgument, "segments"));
  // Through the Poincaré boundary y = 0 the metric is infinite: an error, not NaN.
  EXPECT_THAT(JointInterpolationBaseline(*MakePoincareMetric(), Eigen::Vector2d(0, 1),
                                         Eigen::Vector2d(0, -1)),
              IsErrorWithField(StatusCode::kFailedPrecondition, "q1"));
}

}  // namespace
}  // namespace geodesic
