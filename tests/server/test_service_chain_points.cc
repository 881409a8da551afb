// Sampling.include_chain_points: every streamed sample carries the arm's stick figure, the same
// points EvaluateMetric returns at that q, only when asked for, and within the output budget.

#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "server_test_util.h"
#include "write_guard.h"

namespace geodesic::server::testing {
namespace {

// EvaluateMetric's chain_points at the configuration of `sample`.
std::vector<v1::Point3> EvaluatedChain(TestServer& ts, const v1::Robot& robot,
                                       const v1::Metric& metric, const v1::Sample& sample) {
  v1::EvaluateMetricRequest request;
  *request.mutable_robot() = robot;
  *request.mutable_metric() = metric;
  *request.mutable_q() = sample.q();
  grpc::ClientContext context;
  v1::EvaluateMetricResponse response;
  const grpc::Status status = ts.stub->EvaluateMetric(&context, request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return {response.chain_points().begin(), response.chain_points().end()};
}

// Each sample's chain equals EvaluateMetric's at its q (bit for bit: the same core function) and
// ends at the sample's end effector.
void ExpectChainsMatchEvaluateMetric(TestServer& ts, const v1::Robot& robot,
                                     const v1::Metric& metric,
                                     const std::vector<v1::Sample>& samples, int expected_points) {
  ASSERT_GE(samples.size(), 3u);
  for (size_t i : {size_t{0}, samples.size() / 2, samples.size() - 1}) {
    const v1::Sample& s = samples[i];
    ASSERT_EQ(s.chain_points_size(), expected_points) << "sample " << i;
    const std::vector<v1::Point3> evaluated = EvaluatedChain(ts, robot, metric, s);
    ASSERT_EQ(evaluated.size(), static_cast<size_t>(expected_points));
    for (int k = 0; k < expected_points; ++k) {
      EXPECT_EQ(s.chain_points(k).x(), evaluated[k].x()) << "sample " << i << " point " << k;
      EXPECT_EQ(s.chain_points(k).y(), evaluated[k].y()) << "sample " << i << " point " << k;
      EXPECT_EQ(s.chain_points(k).z(), evaluated[k].z()) << "sample " << i << " point " << k;
    }
    const v1::Point3& tip = s.chain_points(expected_points - 1);
    EXPECT_NEAR(tip.x(), s.ee().x(), 1e-12);
    EXPECT_NEAR(tip.y(), s.ee().y(), 1e-12);
    EXPECT_NEAR(tip.z(), s.ee().z(), 1e-12);
  }
}

TEST(ChainPointsRpc, ShootSamplesCarryTheStickFigureOnlyWhenAsked) {
  TestServer ts;
  v1::ShootRequest request = PaperShoot('c');  // planar 3R: base + 3 link tips
  const auto plain = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(plain.status.ok()) << plain.status.error_message();
  for (const v1::Sample& s : CollectSamples(plain.messages)) EXPECT_EQ(s.chain_points_size(), 0);

  request.mutable_sampling()->set_include_chain_points(true);
  const auto result = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const auto samples = CollectSamples(result.messages);
  ExpectChainsMatchEvaluateMetric(ts, request.robot(), request.metric(), samples, 4);
  // Unit links: every drawn link is 1 m long.
  const v1::Sample& mid = samples[samples.size() / 2];
  for (int k = 1; k < 4; ++k) {
    const double dx = mid.chain_points(k).x() - mid.chain_points(k - 1).x();
    const double dy = mid.chain_points(k).y() - mid.chain_points(k - 1).y();
    EXPECT_NEAR(std::hypot(dx, dy), 1.0, 1e-14);
  }
}

TEST(ChainPointsRpc, SpatialArmShootAndTimeScaledSolve) {
  TestServer ts;
  v1::ShootRequest shoot;
  shoot.mutable_robot()->set_builtin_name("ur5e");
  shoot.mutable_metric()->set_kind(v1::METRIC_KIND_KINETIC);
  for (double q : {0.0, -1.2, 1.5, -1.9, -1.57, 0.0}) shoot.add_q0(q);
  for (double v : {0.5, 0.3, -0.2, 0.1, 0.4, 0.2}) shoot.add_qd0(v);
  shoot.mutable_sampling()->set_count(11);
  shoot.mutable_sampling()->set_include_chain_points(true);
  const auto shot = CallShoot(ts.stub.get(), shoot);
  ASSERT_TRUE(shot.status.ok()) << shot.status.error_message();
  // Spatial arms: base, 6 joint origins, end effector.
  ExpectChainsMatchEvaluateMetric(ts, shoot.robot(), shoot.metric(), CollectSamples(shot.messages),
                                  8);

  // Two-point answers sample through the time law: the chain points come along.
  v1::SolveTwoPointRequest solve = SmallTwoPoint();
  solve.mutable_time_scaling()->set_duration(2.0);
  solve.mutable_sampling()->set_include_chain_points(true);
  const auto solved = CallTwoPoint(ts.stub.get(), solve);
  ASSERT_TRUE(solved.status.ok()) << solved.status.error_message();
  ExpectChainsMatchEvaluateMetric(ts, solve.robot(), solve.metric(),
                                  CollectSamples(solved.messages), 3);
}

// The per-stream cap counts the chain points: a cap between the estimates without and with them
// admits the plain request and refuses the one with chain points, naming sampling; and the
// estimate bounds what is actually sent.
TEST(ChainPointsRpc, OutputBudgetCountsThem) {
  v1::ShootRequest request = PaperShoot('b');
  constexpr int kSamples = 1001;
  request.mutable_sampling()->set_count(kSamples);
  const std::int64_t plain = EstimateAnswerBytes(kSamples, 2, false);
  const std::int64_t with_chain = EstimateAnswerBytes(kSamples, 2, true);
  ASSERT_GT(with_chain, plain + kSamples * 3 * 29);  // 3 Point3 per sample, <= 29 bytes each
  ServiceLimits limits;
  limits.max_stream_output_bytes = (plain + with_chain) / 2;
  TestServer ts(limits);

  const auto admitted = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(admitted.status.ok()) << admitted.status.error_message();
  request.mutable_sampling()->set_include_chain_points(true);
  const auto refused = CallShoot(ts.stub.get(), request);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  const auto violations = FieldViolations(refused.status);
  ASSERT_EQ(violations.size(), 1u) << refused.status.error_message();
  EXPECT_EQ(violations[0].first, "sampling");

  TestServer roomy;
  const auto stream_bytes = [&](const v1::ShootRequest& r) {
    const auto sent = CallShoot(roomy.stub.get(), r);
    EXPECT_TRUE(sent.status.ok()) << sent.status.error_message();
    std::int64_t bytes = 0;
    for (const v1::ShootResponse& m : sent.messages) {
      bytes += static_cast<std::int64_t>(m.ByteSizeLong());
    }
    return bytes;
  };
  const std::int64_t bytes_with = stream_bytes(request);
  request.mutable_sampling()->set_include_chain_points(false);
  const std::int64_t bytes_plain = stream_bytes(request);
  // The chain points are really sent (per sample the base, encoded empty as it is (0, 0, 0), and
  // two link tips with x and y, 20 bytes each; z = 0 is not encoded), and the estimate bounds
  // the stream.
  EXPECT_GT(bytes_with, bytes_plain + kSamples * 2 * 20);
  EXPECT_LE(bytes_with, with_chain);
  EXPECT_LE(bytes_plain, plain);
}

}  // namespace
}  // namespace geodesic::server::testing
