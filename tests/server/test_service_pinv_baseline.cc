// The pseudo-inverse baseline (paper Fig. 9b) through the RPCs: returned when asked for and equal
// to core's, absent otherwise; a singular start, a robot that cannot have it and an unknown kind
// give clear outcomes.

#include <cmath>

#include <gtest/gtest.h>

#include "answer_audit.h"
#include "convert.h"
#include "geodesic/baseline.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

// Case (c)'s metric and rates from a bent start, where the line is free of singularities.
v1::ShootRequest BentCaseC() {
  v1::ShootRequest request = PaperShoot('c');
  request.set_q0(1, 0.6);
  request.set_q0(2, 0.6);
  request.set_t_final(0.25);
  return request;
}

TEST(PinvBaselineRpc, ShootReturnsCoresBaselineOnlyWhenAsked) {
  TestServer ts;
  v1::ShootRequest request = BentCaseC();
  request.set_include_baseline(true);
  const auto plain = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(plain.status.ok()) << plain.status.error_message();
  EXPECT_TRUE(plain.messages.back().summary().has_baseline());
  EXPECT_FALSE(plain.messages.back().summary().has_pinv_baseline());

  request.set_include_baseline(false);
  request.set_baseline_kind(v1::BASELINE_KIND_ALL);
  const auto result = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const v1::ShootSummary& summary = result.messages.back().summary();
  ASSERT_TRUE(summary.has_baseline());
  ASSERT_TRUE(summary.has_pinv_baseline());
  const v1::PinvBaseline& pinv = summary.pinv_baseline();
  EXPECT_EQ(pinv.outcome(), v1::PINV_BASELINE_OUTCOME_COMPLETED) << pinv.message();
  ASSERT_EQ(pinv.path_size(), 101);
  ASSERT_EQ(pinv.ee_path_size(), 101);
  EXPECT_LT(pinv.max_line_error(), 1e-9);
  EXPECT_DOUBLE_EQ(pinv.s_reached(), 1.0);

  // Core, called directly, towards the geodesic's last sample.
  const auto samples = CollectSamples(result.messages);
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar3R(), MetricSpec::Combined(1.0, 1.0));
  const VectorXd q1 = VectorFromProto(samples.back().q());
  const auto core = PinvBaseline(*metric, VectorFromProto(request.q0()), q1);
  ASSERT_TRUE(core.ok());
  EXPECT_DOUBLE_EQ(pinv.length(), core->length);
  EXPECT_DOUBLE_EQ(pinv.energy(), core->energy);
  EXPECT_DOUBLE_EQ(pinv.end_distance(), core->end_distance);
  EXPECT_NEAR(pinv.end_distance(), (VectorFromProto(pinv.path(100).q()) - q1).norm(), 1e-15);
  EXPECT_EQ(pinv.steps(), core->steps);
}

TEST(PinvBaselineRpc, TwoPointReturnsItBesideTheJointBaseline) {
  TestServer ts;
  v1::SolveTwoPointRequest request = SmallTwoPoint();
  const auto plain = CallTwoPoint(ts.stub.get(), request);
  ASSERT_TRUE(plain.status.ok()) << plain.status.error_message();
  EXPECT_FALSE(plain.messages.back().summary().has_pinv_baseline());

  request.set_baseline_kind(v1::BASELINE_KIND_PINV);
  const auto result = CallTwoPoint(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const v1::TwoPointSummary& summary = result.messages.back().summary();
  EXPECT_EQ(summary.baseline().path_size(), 101);  // the joint baseline stays
  const v1::PinvBaseline& pinv = summary.pinv_baseline();
  ASSERT_EQ(pinv.outcome(), v1::PINV_BASELINE_OUTCOME_COMPLETED) << pinv.message();
  // The 2R arm is not redundant: inverse kinematics along the line, which ends at q1.
  EXPECT_LT(pinv.end_distance(), 1e-8);
  EXPECT_GE(pinv.length(), summary.length() * (1 - 1e-9));  // same ends: the geodesic is shortest
}

TEST(PinvBaselineRpc, SingularStartIsAnOutcomeNotAnError) {
  // The paper's case (c) starts outstretched (q0 = 0): no finite rate moves the end effector
  // inwards. The call succeeds; the baseline says why it has no path, and end_distance is NaN
  // as documented.
  TestServer ts;
  v1::ShootRequest request = PaperShoot('c');
  request.set_t_final(0.25);
  request.set_baseline_kind(v1::BASELINE_KIND_ALL);
  const auto result = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const v1::ShootSummary& summary = result.messages.back().summary();
  EXPECT_EQ(summary.baseline().path_size(), 101);
  const v1::PinvBaseline& pinv = summary.pinv_baseline();
  EXPECT_EQ(pinv.outcome(), v1::PINV_BASELINE_OUTCOME_SINGULAR);
  EXPECT_NE(pinv.message().find("singular"), std::string::npos) << pinv.message();
  EXPECT_TRUE(std::isnan(pinv.end_distance()));
  EXPECT_EQ(pinv.s_reached(), 0.0);
  // That NaN is documented; any other would be flagged.
  EXPECT_EQ(FindUndocumentedNonFinite(summary), std::nullopt);
  v1::ShootSummary tampered = summary;
  tampered.mutable_pinv_baseline()->set_length(std::nan(""));
  EXPECT_NE(FindUndocumentedNonFinite(tampered), std::nullopt);
  tampered = summary;
  tampered.mutable_pinv_baseline()->set_outcome(v1::PINV_BASELINE_OUTCOME_COMPLETED);
  EXPECT_NE(FindUndocumentedNonFinite(tampered), std::nullopt);
}

TEST(PinvBaselineRpc, RefusesRobotsWithTooFewJointsAndUnknownKinds) {
  TestServer ts;
  v1::SolveTwoPointRequest one;
  one.mutable_robot()->mutable_planar()->add_link_lengths(1.0);
  one.mutable_robot()->mutable_planar()->add_tip_masses(1.0);
  one.mutable_metric()->set_kind(v1::METRIC_KIND_KINETIC);
  one.add_q0(0.0);
  one.add_q1(1.0);
  const auto fine = CallTwoPoint(ts.stub.get(), one);
  EXPECT_TRUE(fine.status.ok()) << fine.status.error_message();
  one.set_baseline_kind(v1::BASELINE_KIND_ALL);
  const auto refused = CallTwoPoint(ts.stub.get(), one);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ASSERT_EQ(FieldViolations(refused.status).size(), 1u);
  EXPECT_EQ(FieldViolations(refused.status)[0].first, "baseline_kind");
  EXPECT_NE(refused.status.error_message().find("1 joints for 2"), std::string::npos)
      << refused.status.error_message();

  v1::ShootRequest unknown = BentCaseC();
  unknown.set_baseline_kind(static_cast<v1::BaselineKind>(42));
  const auto bad = CallShoot(ts.stub.get(), unknown);
  EXPECT_EQ(bad.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ASSERT_EQ(FieldViolations(bad.status).size(), 1u);
  EXPECT_EQ(FieldViolations(bad.status)[0].first, "baseline_kind");
}

}  // namespace
}  // namespace geodesic::server::testing
