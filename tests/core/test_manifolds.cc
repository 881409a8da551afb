// Geodesics of the verification manifolds against their closed forms: great circles on the
// unit sphere, semicircles and vertical lines in the Poincaré half-plane.

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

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

using testing::IsOk;
using testing::RandomVector;
using testing::SeededRng;

Eigen::Vector3d Embed(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

ShootArgs Tight(double t_final, int samples) {
  ShootArgs o;
  o.t_final = t_final;
  o.sampling = Sampling::Count(samples);
  o.rtol = 1e-12;
  o.atol = 1e-14;
  return o;
}

TEST(SphereDistance, ClosedForms) {
  const VectorXd north = (VectorXd(2) << 1e-9, 0).finished();
  const VectorXd eq0 = (VectorXd(2) << std::numbers::pi / 2, 0).finished();
  const VectorXd eq1 = (VectorXd(2) << std::numbers::pi / 2, 1.0).finished();
  EXPECT_NEAR(SphereDistance(eq0, eq1), 1.0, 1e-15);
  EXPECT_NEAR(SphereDistance(north, eq1), std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(
      SphereDistance(eq0, (VectorXd(2) << std::numbers::pi / 2, std::numbers::pi).finished()),
      std::numbers::pi, 1e-15);
  EXPECT_EQ(SphereDistance(eq1, eq1), 0.0);
}

TEST(PoincareDistance, ClosedForms) {
  // Vertical line: d = |ln(y1/y0)|.
  EXPECT_NEAR(
      PoincareDistance((VectorXd(2) << 0.3, 1.0).finished(), (VectorXd(2) << 0.3, 5.0).finished()),
      std::log(5.0), 1e-15);
  // Small separations keep their precision: d ≈ |Δ|/y.
  EXPECT_NEAR(
      PoincareDistance((VectorXd(2) << 0.0, 2.0).finished(), (VectorXd(2) << 1e-9, 2.0).finished()),
      0.5e-9, 1e-22);
}

TEST(SphereGeodesic, IsAGreatCircleAtConstantSpeed) {
  auto rng = SeededRng(2718);
  const MetricPtr sphere = MakeSphereMetric();
  for (int trial = 0; trial < 6; ++trial) {
    // Start near the equator with a mostly eastward velocity so that the great circle stays at
    // least ~0.6 rad away from the coordinate poles.
    const VectorXd q0 = (VectorXd(2) << std::numbers::pi / 2 + RandomVector(rng, 1, -0.3, 0.3)[0],
                         RandomVector(rng, 1, -3, 3)[0])
                            .finished();
    const VectorXd qd0 =
        (VectorXd(2) << RandomVector(rng, 1, -0.3, 0.3)[0], RandomVector(rng, 1, 0.5, 1.5)[0])
            .finished();
    // Closed form in R³: p(t) = cos(s t) p0 + sin(s t) u, u the unit initial direction.
    const double th = q0[0], ph = q0[1];
    const Eigen::Vector3d p0 = Embed(th, ph);
    const Eigen::Vector3d e_th(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph),
                               -std::sin(th));
    const Eigen::Vector3d e_ph(-std::sin(th) * std::sin(ph), std::sin(th) * std::cos(ph), 0);
    const Eigen::Vector3d v0 = qd0[0] * e_th + qd0[1] * e_ph;
    const double speed = v0.norm();
    const Eigen::Vector3d u = v0 / speed;

    const double t_final = 2.5;  // s·t stays below π so that the distance grows monotonically
    const StatusOr<ShootingResult> r = Shoot(*sphere, q0, qd0, Tight(t_final, 51));
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, ShootingOutcome::kCompleted) << r->message;
    for (const Sample& s : r->samples) {
      const Eigen::Vector3d exact = std::cos(speed * s.t) * p0 + std::sin(speed * s.t) * u;
      EXPECT_LT((Embed(s.q[0], s.q[1]) - exact).norm(), 1e-10) << "t = " << s.t;
      EXPECT_NEAR(std::sqrt(s.speed_sq), speed, 1e-11);
      if (speed * s.t < std::numbers::pi - 0.1) {
        EXPECT_NEAR(SphereDistance(q0, s.q), speed * s.t, 1e-10) << "t = " << s.t;
      }
    }
  }
}

TEST(SphereGeodesic, MeridianMovesOnlyInTheta) {
  const VectorXd q0 = (VectorXd(2) << 0.5, 1.0).finished();
  const VectorXd qd0 = (VectorXd(2) << 1.0, 0.0).finished();
  const StatusOr<ShootingResult> r = Shoot(*MakeSphereMetric(), q0, qd0, Tight(2.0, 11));
  ASSERT_THAT(r, IsOk());
  for (const Sample& s : r->samples) {
    EXPECT_NEAR(s.q[0], 0.5 + s.t, 1e-12);
    EXPECT_NEAR(s.q[1], 1.0, 1e-14);
  }
}

TEST(PoincareGeodesic, SemicircleCenteredOnTheBoundary) {
  auto rng = SeededRng(1618);
  const MetricPtr h2 = MakePoincareMetric();
  for (int trial = 0; trial < 6; ++trial) {
    const VectorXd q0 =
        (VectorXd(2) << RandomVector(rng, 1, -1, 1)[0], RandomVector(rng, 1, 0.5, 2)[0]).finished();
    VectorXd qd0 = RandomVector(rng, 2, -1, 1);
    if (std::abs(qd0[0]) < 0.2) qd0[0] = 0.5;  // keep away from the vertical-line case
    // Circle through q0 orthogonal to y = 0 with tangent qd0: center (c, 0) with
    // (x0 − c, y0)·qd0 = 0.
    const double c = q0[0] + q0[1] * qd0[1] / qd0[0];
    const double radius = std::hypot(q0[0] - c, q0[1]);
    const double speed = qd0.norm() / q0[1];
    const StatusOr<ShootingResult> r = Shoot(*h2, q0, qd0, Tight(3.0, 61));
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, ShootingOutcome::kCompleted) << r->message;
    for (const Sample& s : r->samples) {
      EXPECT_NEAR(std::hypot(s.q[0] - c, s.q[1]), radius, 1e-10 * radius) << "t = " << s.t;
      EXPECT_NEAR(PoincareDistance(q0, s.q), speed * s.t, 1e-10 * std::max(1.0, speed * s.t))
          << "t = " << s.t;
      EXPECT_NEAR(s.speed_sq, speed * speed, 1e-10 * speed * speed);
    }
  }
}

TEST(PoincareGeodesic, VerticalLineIsExponential) {
  const VectorXd q0 = (VectorXd(2) << 0.25, 1.5).finished();
  const VectorXd qd0 = (VectorXd(2) << 0.0, -0.9).finished();  // speed 0.6
  const StatusOr<ShootingResult> r = Shoot(*MakePoincareMetric(), q0, qd0, Tight(4.0, 41));
  ASSERT_THAT(r, IsOk());
  for (const Sample& s : r->samples) {
    EXPECT_EQ(s.q[0], 0.25);
    EXPECT_NEAR(s.q[1], 1.5 * std::exp(-0.6 * s.t), 1e-12);
  }
}

}  // namespace
}  // namespace geodesic
