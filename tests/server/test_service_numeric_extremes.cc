// Extreme but finite inputs get a truthful outcome (issue 11, defects 3, 4, 5 and 7), and no
// answer carries a NaN or an infinity that the proto does not document (answer_audit.h checks
// every double of every message).

#include <cmath>
#include <cstdint>
#include <numbers>

#include <gtest/gtest.h>

#include "answer_audit.h"
#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

using std::numbers::pi;

template <typename Response>
void ExpectHonest(const StreamResult<Response>& result) {
  for (const Response& m : result.messages) {
    const auto bad = FindUndocumentedNonFinite(m);
    EXPECT_FALSE(bad.has_value()) << *bad;
  }
}

// Defect 3: q1 = (1e11, 1) answered CONVERGED with wrap = −2147483648 (int32 overflow), a length
// of 8.65e10 and a NaN endpoint residual. The goal is now reduced modulo 2π before any integer
// arithmetic: the answer is the geodesic to the nearest image (about 1 rad away), wrap is the
// exact int64 count, and it matches a solve aimed at that image directly.
TEST(NumericExtremes, HugePeriodicGoalIsReducedModuloTwoPi) {
  TestServer ts;
  v1::SolveTwoPointRequest request = SmallTwoPoint();
  request.set_q1(0, 1e11);
  request.set_q1(1, 1.0);
  const auto huge = CallTwoPoint(ts.stub.get(), request);
  ASSERT_EQ(huge.status.error_code(), grpc::StatusCode::OK) << huge.status.error_message();
  ExpectHonest(huge);
  const v1::TwoPointSummary& s = huge.messages.back().summary();
  EXPECT_EQ(s.outcome(), v1::TWO_POINT_OUTCOME_CONVERGED) << s.message();
  ASSERT_EQ(s.wrap_size(), 2);
  const std::int64_t expected_k = std::llround((s.q1_target(0) - 1e11) / (2 * pi));
  EXPECT_EQ(s.wrap(0), expected_k);
  EXPECT_LT(s.wrap(0), std::int64_t{INT32_MIN});  // does not fit the old int32
  EXPECT_EQ(s.wrap(1), 0);
  EXPECT_LE(std::abs(s.q1_target(0) - request.q0(0)), pi);
  // 1e11 is known to its ulp (1.5e-5 rad): the image agrees with q1 modulo 2π to that.
  EXPECT_NEAR(std::remainder(s.q1_target(0) - 1e11, 2 * pi), 0.0, 2e-5);
  EXPECT_TRUE(s.polished());
  EXPECT_LT(s.endpoint_residual(), 1e-9);
  EXPECT_LT(s.length(), 3.0);

  v1::SolveTwoPointRequest direct = SmallTwoPoint();
  direct.set_q1(0, s.q1_target(0));
  direct.set_q1(1, 1.0);
  const auto reference = CallTwoPoint(ts.stub.get(), direct);
  ASSERT_EQ(reference.status.error_code(), grpc::StatusCode::OK);
  EXPECT_NEAR(s.length(), reference.messages.back().summary().length(), 1e-9);
}

// Defect 4: a 2R kinetic Shoot with t_final >= 1e12 answered NUMERICAL_FAILURE "step size
// underflow" after a few steps (the step floor was relative to the span, 1e-14 · 1e12 = 0.01).
// The dynamics need ~0.02 s steps whatever the span: the truthful outcome is STEP_LIMIT.
TEST(NumericExtremes, LongSpanStopsAtTheStepLimitNotUnderflow) {
  TestServer ts;
  for (double t_final : {1e10, 1e12, 1e14, 1e300}) {
    v1::ShootRequest request = PaperShoot('b');
    request.set_t_final(t_final);
    request.set_max_steps(20'000);
    const auto result = CallShoot(ts.stub.get(), request);
    ASSERT_EQ(result.status.error_code(), grpc::StatusCode::OK) << result.status.error_message();
    ExpectHonest(result);
    const v1::ShootSummary& s = result.messages.back().summary();
    EXPECT_EQ(s.outcome(), v1::SHOOT_OUTCOME_STEP_LIMIT) << t_final << ": " << s.message();
    EXPECT_EQ(s.steps(), 20'000) << t_final;
    EXPECT_GT(s.t_reached(), 100.0) << t_final;
  }
}

// Defect 4: with the arc-length metric and t_final = 1e10 the answer was "underflow at
// t = 1.327" instead of the singularity at 1.3295 that a short span finds (the folded arm).
TEST(NumericExtremes, LongSpanFindsTheSameSingularityAsAShortOne) {
  TestServer ts;
  double t_singular[2] = {0, 0};
  int i = 0;
  for (double t_final : {2.0, 1e10}) {
    v1::ShootRequest request = PaperShoot('a');
    request.set_t_final(t_final);
    const auto result = CallShoot(ts.stub.get(), request);
    ASSERT_EQ(result.status.error_code(), grpc::StatusCode::OK);
    ExpectHonest(result);
    const v1::ShootSummary& s = result.messages.back().summary();
    EXPECT_EQ(s.outcome(), v1::SHOOT_OUTCOME_SINGULARITY) << t_final << ": " << s.message();
    t_singular[i++] = s.t_reached();
  }
  EXPECT_NEAR(t_singular[0], 1.3295, 1e-3);
  EXPECT_NEAR(t_singular[1], t_singular[0], 1e-6);
}

// Defect 5: a huge but representable start velocity is integrated truthfully (its steps are
// ~1/|qd0|: STEP_LIMIT), and its samples' speed_sq is finite; one whose speed² overflows is
// INVALID_ARGUMENT on qd0 (test_service_errors.cc).
TEST(NumericExtremes, HugeFiniteVelocityIsNotASingularity) {
  TestServer ts;
  v1::ShootRequest request = PaperShoot('b');
  request.set_qd0(0, 1e100);
  request.set_qd0(1, 1e100);
  request.set_max_steps(10'000);
  const auto result = CallShoot(ts.stub.get(), request);
  ASSERT_EQ(result.status.error_code(), grpc::StatusCode::OK) << result.status.error_message();
  ExpectHonest(result);
  const v1::ShootSummary& s = result.messages.back().summary();
  EXPECT_EQ(s.outcome(), v1::SHOOT_OUTCOME_STEP_LIMIT) << s.message();
  const auto samples = CollectSamples(result.messages);
  ASSERT_GE(samples.size(), 1u);
  EXPECT_TRUE(std::isfinite(samples[0].speed_sq()));
  EXPECT_GT(samples[0].speed_sq(), 1e199);
}

// Defect 7: endpoint_residual is NaN exactly when the polish did not run, as the proto now
// documents (max_iterations 1: the discrete solve stops at its cap, nothing is polished); every
// other double of the answer is finite.
TEST(NumericExtremes, EndpointResidualIsNaNOnlyWithoutPolish) {
  TestServer ts;
  v1::SolveTwoPointRequest capped = SmallTwoPoint();
  capped.mutable_options()->set_max_iterations(1);
  const auto unpolished = CallTwoPoint(ts.stub.get(), capped);
  ASSERT_EQ(unpolished.status.error_code(), grpc::StatusCode::OK);
  ExpectHonest(unpolished);
  const v1::TwoPointSummary& u = unpolished.messages.back().summary();
  EXPECT_EQ(u.outcome(), v1::TWO_POINT_OUTCOME_ITERATION_LIMIT);
  EXPECT_FALSE(u.polished());
  EXPECT_TRUE(std::isnan(u.endpoint_residual()));

  const auto polished = CallTwoPoint(ts.stub.get(), SmallTwoPoint());
  ASSERT_EQ(polished.status.error_code(), grpc::StatusCode::OK);
  ExpectHonest(polished);
  const v1::TwoPointSummary& p = polished.messages.back().summary();
  EXPECT_TRUE(p.polished());
  EXPECT_TRUE(std::isfinite(p.endpoint_residual()));
}

// The audit itself: it must catch what it is there to catch.
TEST(NumericExtremes, AuditFindsAnUndocumentedNaN) {
  v1::SolveTwoPointResponse response;
  response.mutable_summary()->set_polished(true);
  response.mutable_summary()->set_endpoint_residual(std::nan(""));
  EXPECT_EQ(FindUndocumentedNonFinite(response).value_or(""), "summary.endpoint_residual = nan");
  response.mutable_summary()->set_polished(false);
  EXPECT_FALSE(FindUndocumentedNonFinite(response).has_value());
  v1::ShootResponse shoot;
  shoot.mutable_samples()->add_samples()->set_speed_sq(INFINITY);
  EXPECT_EQ(FindUndocumentedNonFinite(shoot).value_or(""), "samples.samples[0].speed_sq = inf");
}

}  // namespace
}  // namespace geodesic::server::testing
