// Initial-value geodesics: the paper's three cases, singularity handling, sampling, reporting
// and input validation.

#include "geodesic/shooting.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/solver_args.h"
#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"

namespace geodesic {
namespace {

using testing::Shoot;
using testing::ShootArgs;

using ::testing::HasSubstr;
using testing::IsErrorWithField;
using testing::IsOk;

constexpr double kPi = std::numbers::pi;
const VectorXd kQ0ab = (VectorXd(2) << kPi / 6, 2 * kPi / 3).finished();
const VectorXd kQd0ab = (VectorXd(2) << 1.0, 1.0).finished();

MetricPtr ArcLength2R() { return *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kArcLength}); }
MetricPtr Kinetic2R() { return *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic}); }
MetricPtr Combined3R() {
  return *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1.0, 1.0});
}

ShootArgs Options(double t_final, int samples = 121, double rtol = 1e-10, double atol = 1e-12) {
  ShootArgs o;
  o.t_final = t_final;
  o.sampling = Sampling::Count(samples);
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

// Case (a) end-effector start and velocity from eq. 7 by hand (independent of PlanarArm):
// r = (c1 + c12, s1 + s12), ṙ = (−s1 θ̇1 − s12 (θ̇1 + θ̇2), c1 θ̇1 + c12 (θ̇1 + θ̇2)).
Eigen::Vector2d CaseAStart() {
  const double p1 = kQ0ab[0], p12 = kQ0ab[0] + kQ0ab[1];
  return {std::cos(p1) + std::cos(p12), std::sin(p1) + std::sin(p12)};
}
Eigen::Vector2d CaseAVelocity() {
  const double p1 = kQ0ab[0], p12 = kQ0ab[0] + kQ0ab[1];
  return {-std::sin(p1) - 2 * std::sin(p12), std::cos(p1) + 2 * std::cos(p12)};
}

TEST(ShootingSettings, DefaultsAreValid) { EXPECT_THAT(ShootingSettings{}.Validate(), IsOk()); }

TEST(Shoot, CaseAArcLengthGivesStraightLineAtConstantSpeed) {
  const Eigen::Vector2d r0 = CaseAStart(), v = CaseAVelocity();
  ASSERT_NEAR(v.norm(), std::sqrt(3.0), 1e-15);  // the issue's √3
  const StatusOr<ShootingResult> r = Shoot(*ArcLength2R(), kQ0ab, kQd0ab, Options(1.2));
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, ShootingOutcome::kCompleted) << r->message;
  ASSERT_EQ(r->samples.size(), 121u);
  // Shoot fills the end effector from the metric's robot.
  const std::vector<Sample>& samples = r->samples;
  const Eigen::Vector2d dir = v.normalized();
  double max_off_line = 0.0, max_speed_err = 0.0, max_pos_err = 0.0;
  for (const Sample& s : samples) {
    const Eigen::Vector2d p = s.ee.head<2>() - r0;
    max_off_line = std::max(max_off_line, std::abs(dir.x() * p.y() - dir.y() * p.x()));
    max_pos_err = std::max(max_pos_err, (s.ee.head<2>() - (r0 + v * s.t)).norm());
    // End-effector speed = √(q̇ᵀGq̇) for the arc-length metric.
    max_speed_err = std::max(max_speed_err, std::abs(std::sqrt(s.speed_sq) - std::sqrt(3.0)));
  }
  EXPECT_LT(max_off_line, 1e-9);
  EXPECT_LT(max_speed_err, 1e-9);
  EXPECT_LT(max_pos_err, 1e-9);  // ... and it moves along the line at √3 from r0
}

TEST(Shoot, CaseAStopsCleanlyAtTheWorkspaceBoundary) {
  // |r0 + v t| = 2 ⇔ |v|² t² + 2 (r0·v) t + |r0|² − 4 = 0; the positive root is where the line
  // leaves the reachable disc and the arc-length metric becomes singular (θ2 → 0).
  const Eigen::Vector2d r0 = CaseAStart(), v = CaseAVelocity();
  const double a = v.squaredNorm(), b = 2 * r0.dot(v), c = r0.squaredNorm() - 4.0;
  const double t_star = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
  ASSERT_NEAR(t_star, 1.33, 0.01);

  const StatusOr<ShootingResult> r = Shoot(*ArcLength2R(), kQ0ab, kQd0ab, Options(3.0, 301));
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, ShootingOutcome::kSingularity);
  EXPECT_LE(r->t_reached, t_star);
  EXPECT_GT(r->t_reached, t_star - 1e-6) << "t* = " << t_star;
  EXPECT_THAT(r->message, HasSubstr("singular"));
  EXPECT_THAT(r->message, HasSubstr("q = ("));
  // Samples stop at the last good time, and every one of them is trustworthy.
  ASSERT_FALSE(r->samples.empty());
  EXPECT_LE(r->samples.back().t, r->t_reached);
  EXPECT_GT(r->samples.back().t, t_star - 0.01);
  for (const Sample& s : r->samples) {
    ASSERT_TRUE(s.q.allFinite() && s.qd.allFinite());
    EXPECT_NEAR(std::sqrt(s.speed_sq), std::sqrt(3.0), 1e-6) << "t = " << s.t;
  }
  EXPECT_LT(r->steps, 5000);
}

TEST(Shoot, CaseBKineticConservesMetricSpeed) {
  const StatusOr<ShootingResult> r = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, Options(3.0, 301));
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, ShootingOutcome::kCompleted) << r->message;
  EXPECT_DOUBLE_EQ(r->t_reached, 3.0);
  // q̇ᵀMq̇ at the start: M11 + 2 M12 + M22 with c2 = cos(2π/3) = −1/2: 2 + 2(0.5) + 1... by hand:
  // M = [[3 + 2c2, 1 + c2], [1 + c2, 1]] = [[2, 0.5], [0.5, 1]] → 2 + 1 + 1 = 4.
  const double e0 = r->samples.front().speed_sq;
  EXPECT_NEAR(e0, 4.0, 1e-14);
  double drift = 0.0;
  for (const Sample& s : r->samples) drift = std::max(drift, std::abs(s.speed_sq - e0) / e0);
  EXPECT_LE(drift, 1e-10);
  EXPECT_DOUBLE_EQ(r->samples.back().t, 3.0);
}

TEST(Shoot, CaseCCombinedConservesMetricSpeed) {
  const StatusOr<ShootingResult> r =
      Shoot(*Combined3R(), VectorXd::Zero(3), VectorXd::Ones(3), Options(3.0, 301));
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, ShootingOutcome::kCompleted) << r->message;
  const double e0 = r->samples.front().speed_sq;
  EXPECT_NEAR(e0, 82.0, 1e-12);  // sum of the entries of eq. 14 at q = 0
  double drift = 0.0;
  for (const Sample& s : r->samples) drift = std::max(drift, std::abs(s.speed_sq - e0) / e0);
  EXPECT_LE(drift, 1e-10);
}

TEST(Shoot, TighterToleranceConvergesToTheSameGeodesic) {
  // Self-convergence: the rtol 1e-10 endpoint agrees with a 1e-13 reference to ~1e-8.
  const StatusOr<ShootingResult> a = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, Options(3.0, 2));
  const StatusOr<ShootingResult> b =
      Shoot(*Kinetic2R(), kQ0ab, kQd0ab, Options(3.0, 2, 1e-13, 1e-15));
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  EXPECT_LT((a->samples.back().q - b->samples.back().q).norm(), 1e-8);
  EXPECT_GT(b->steps, a->steps);
}

TEST(Shoot, SampleCountDoesNotChangeSteps) {
  const StatusOr<ShootingResult> few = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, Options(3.0, 2));
  const StatusOr<ShootingResult> many = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, Options(3.0, 5001));
  ASSERT_THAT(few, IsOk());
  ASSERT_THAT(many, IsOk());
  EXPECT_EQ(few->steps, many->steps);
  EXPECT_EQ(many->samples.size(), 5001u);
  EXPECT_LT((few->samples.back().q - many->samples.back().q).norm(), 1e-14);
  // Samples between steps are as accurate as the steps: speed stays conserved.
  const double e0 = many->samples.front().speed_sq;
  for (const Sample& s : many->samples) EXPECT_NEAR(s.speed_sq, e0, 1e-10 * e0);
}

TEST(Shoot, FixedStepSampling) {
  ShootArgs o = Options(1.0);
  o.sampling = Sampling::Step(0.3);
  const StatusOr<ShootingResult> r = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, o);
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->samples.size(), 5u);  // 0, 0.3, 0.6, 0.9, 1.0
  EXPECT_DOUBLE_EQ(r->samples[3].t, 0.9);
  EXPECT_DOUBLE_EQ(r->samples[4].t, 1.0);
  EXPECT_EQ(r->samples[0].q, kQ0ab);
  EXPECT_EQ(r->samples[0].qd, kQd0ab);
}

TEST(Shoot, ReportsWorkDone) {
  ShootArgs o = Options(3.0, 11);
  o.exact_samples = false;
  const StatusOr<ShootingResult> r = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, o);
  ASSERT_THAT(r, IsOk());
  EXPECT_GT(r->steps, 10);
  // One evaluation per stage (6 per attempt, +2 to start) plus one per sample and a final
  // condition check. (The definiteness check at q0 belongs to the validation, before Run.)
  EXPECT_EQ(r->metric_evaluations, 2 + 6 * (r->steps + r->rejected_steps) + 11 + 1);
  EXPECT_GT(r->seconds, 0.0);
  EXPECT_TRUE(r->message.empty());
  // Exact samples re-step to the 9 interior sample times (5 stages each); t_final is a step end.
  o.exact_samples = true;
  const StatusOr<ShootingResult> exact = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, o);
  EXPECT_EQ(exact->steps, r->steps);
  EXPECT_EQ(exact->metric_evaluations, r->metric_evaluations + 5 * 9);
}

TEST(Shoot, ExactSamplesAreAsAccurateAsSteps) {
  // Dense output alone carries a local error O(h⁵), about 10× the step error here; re-stepping
  // to the sample brings it down to the level of the steps (drift ~2e-11 at the step ends).
  ShootArgs o = Options(3.0, 301);
  const auto drift = [&](bool exact) {
    o.exact_samples = exact;
    const StatusOr<ShootingResult> r = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, o);
    const double e0 = r->samples.front().speed_sq;
    double d = 0.0;
    for (const Sample& s : r->samples) d = std::max(d, std::abs(s.speed_sq - e0) / e0);
    return d;
  };
  const double dense = drift(false), exact = drift(true);
  EXPECT_LT(exact, 1e-10);
  EXPECT_LT(dense, 1e-8);
  EXPECT_LT(exact, 0.2 * dense);
}

TEST(Shoot, StopSignal) {
  StopSignal stop;
  stop.RequestCancel();
  ShootArgs o = Options(3.0);
  o.stop = &stop;
  StatusOr<ShootingResult> r = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, o);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, ShootingOutcome::kCancelled);
  EXPECT_EQ(r->t_reached, 0.0);
  EXPECT_EQ(r->samples.size(), 1u);

  o.max_steps = 5;
  o.stop = nullptr;
  r = Shoot(*Kinetic2R(), kQ0ab, kQd0ab, o);
  EXPECT_EQ(r->outcome, ShootingOutcome::kStepLimit);
  EXPECT_THAT(r->message, HasSubstr("max_steps"));
  EXPECT_STREQ(ShootingOutcomeName(r->outcome), "STEP_LIMIT");
}

TEST(Shoot, RejectsBadInputWithFieldNames) {
  const MetricPtr m = Kinetic2R();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto shoot = [&](const VectorXd& q0, const VectorXd& qd0, const ShootArgs& o) {
    return Shoot(*m, q0, qd0, o);
  };
  const ShootArgs ok = Options(1.0);
  EXPECT_THAT(shoot(VectorXd::Zero(3), kQd0ab, ok),
              IsErrorWithField(StatusCode::kInvalidArgument, "q0"));
  EXPECT_THAT(shoot(kQ0ab, VectorXd::Zero(1), ok),
              IsErrorWithField(StatusCode::kInvalidArgument, "qd0"));
  EXPECT_THAT(shoot((VectorXd(2) << 0, nan).finished(), kQd0ab, ok),
              IsErrorWithField(StatusCode::kInvalidArgument, "q0[1]"));
  EXPECT_THAT(shoot(kQ0ab, (VectorXd(2) << inf, 0).finished(), ok),
              IsErrorWithField(StatusCode::kInvalidArgument, "qd0[0]"));

  ShootArgs o = ok;
  for (double t : {0.0, -1.0, nan, inf}) {
    o = ok;
    o.t_final = t;
    EXPECT_THAT(shoot(kQ0ab, kQd0ab, o), IsErrorWithField(StatusCode::kInvalidArgument, "t_final"))
        << t;
  }
  for (double rtol : {0.0, -1e-8, 1.0, nan, 1e-20}) {
    o = ok;
    o.rtol = rtol;
    EXPECT_THAT(shoot(kQ0ab, kQd0ab, o), IsErrorWithField(StatusCode::kInvalidArgument, "rtol"))
        << rtol;
  }
  for (double atol : {0.0, -1.0, nan, inf}) {
    o = ok;
    o.atol = atol;
    EXPECT_THAT(shoot(kQ0ab, kQd0ab, o), IsErrorWithField(StatusCode::kInvalidArgument, "atol"))
        << atol;
  }
  o = ok;
  o.max_steps = 0;
  EXPECT_THAT(shoot(kQ0ab, kQd0ab, o), IsErrorWithField(StatusCode::kInvalidArgument, "max_steps"));
  o = ok;
  o.min_rcond = -1;
  EXPECT_THAT(shoot(kQ0ab, kQd0ab, o), IsErrorWithField(StatusCode::kInvalidArgument, "min_rcond"));
  o = ok;
  o.sampling = Sampling::Count(1);
  EXPECT_THAT(shoot(kQ0ab, kQd0ab, o),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.count"));
  o.sampling = Sampling::Count(static_cast<int>(Sampling::kMaxSamples + 1));
  EXPECT_THAT(shoot(kQ0ab, kQd0ab, o),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.count"));
  o.sampling = Sampling::Step(0.0);
  EXPECT_THAT(shoot(kQ0ab, kQd0ab, o), IsErrorWithField(StatusCode::kInvalidArgument, "sampling"));
  o.sampling = Sampling::Step(-0.1);
  EXPECT_THAT(shoot(kQ0ab, kQd0ab, o),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.step"));
  o.sampling = Sampling::Step(1e-9);
  EXPECT_THAT(shoot(kQ0ab, kQd0ab, o),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.step"));
}

TEST(Shoot, RejectsSingularStartWithReason) {
  // 2R arc-length at the stretched configuration θ2 = 0.
  const StatusOr<ShootingResult> r =
      Shoot(*ArcLength2R(), (VectorXd(2) << 0.3, 0.0).finished(), kQd0ab, Options(1.0));
  EXPECT_THAT(r, IsErrorWithField(StatusCode::kFailedPrecondition, "q0"));
  EXPECT_THAT(r.status().message(), HasSubstr("is singular at q = (0.3, 0)"));

  // 3R arc-length is rank deficient everywhere.
  const MetricPtr arc3 = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kArcLength});
  const StatusOr<ShootingResult> r3 =
      Shoot(*arc3, VectorXd::Zero(3), VectorXd::Ones(3), Options(1.0));
  EXPECT_THAT(r3, IsErrorWithField(StatusCode::kFailedPrecondition, "q0"));
  EXPECT_THAT(r3.status().message(),
              HasSubstr("arc-length metric of a planar 3-joint arm has rank 2 < 3; use the "
                        "kinetic, combined or pose metric"));
}

TEST(Shoot, ZeroVelocityStaysPut) {
  const StatusOr<ShootingResult> r =
      Shoot(*Combined3R(), VectorXd::Constant(3, 0.2), VectorXd::Zero(3), Options(2.0, 5));
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, ShootingOutcome::kCompleted);
  for (const Sample& s : r->samples) {
    EXPECT_EQ(s.q, VectorXd::Constant(3, 0.2));
    EXPECT_EQ(s.speed_sq, 0.0);
  }
}

}  // namespace
}  // namespace geodesic
