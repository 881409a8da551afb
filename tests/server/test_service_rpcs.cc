// Every RPC answered by the in-process server and checked against core's own answer for the
// same inputs, plus the properties the stream must have (batching, summary last, FK).

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "convert.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/shooting.h"
#include "geodesic/spatial_arm.h"
#include "geodesic/two_point.h"
#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

VectorXd Vec(const google::protobuf::RepeatedField<double>& v) { return VectorFromProto(v); }

class PaperShootTest : public ::testing::TestWithParam<char> {};

// The paper's three cases streamed by the server equal core's Shoot on the same inputs, the
// batches tile the trajectory, the end effector is the arm's FK and the metric speed is constant.
TEST_P(PaperShootTest, StreamMatchesCoreShoot) {
  TestServer ts;
  v1::ShootRequest request = PaperShoot(GetParam());
  request.set_batch_size(7);
  const auto result = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  ASSERT_FALSE(result.messages.empty());
  ASSERT_TRUE(result.messages.back().has_summary());
  for (size_t i = 0; i + 1 < result.messages.size(); ++i) {
    ASSERT_TRUE(result.messages[i].has_samples()) << "only the last message is the summary";
    EXPECT_LE(result.messages[i].samples().samples_size(), 7);
  }
  const std::vector<v1::Sample> samples = CollectSamples(result.messages);
  ASSERT_EQ(samples.size(), 101u);
  EXPECT_EQ(result.messages.size(), 15u + 1u);  // ceil(101 / 7) batches + summary

  // Core, called directly.
  const RobotPtr robot = GetParam() == 'c' ? RobotPtr(PaperPlanar3R()) : RobotPtr(PaperPlanar2R());
  MetricSpec spec;
  spec.kind = GetParam() == 'a'   ? MetricKind::kArcLength
              : GetParam() == 'b' ? MetricKind::kKinetic
                                  : MetricKind::kCombined;
  const MetricPtr metric = *MakeRobotMetric(robot, spec);
  const auto core =
      Shoot(*metric, {Vec(request.q0()), Vec(request.qd0()), 1.0, Sampling::Count(101)});
  ASSERT_TRUE(core.ok());
  ASSERT_EQ(core->samples.size(), samples.size());

  const v1::ShootSummary& summary = result.messages.back().summary();
  EXPECT_EQ(summary.outcome(), v1::SHOOT_OUTCOME_COMPLETED);
  EXPECT_EQ(summary.sample_count(), 101);
  EXPECT_EQ(summary.steps(), core->steps);
  EXPECT_DOUBLE_EQ(summary.t_reached(), 1.0);
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& c = core->samples[i];
    EXPECT_DOUBLE_EQ(samples[i].t(), c.t);
    ASSERT_EQ(samples[i].q_size(), robot->dof());
    ASSERT_EQ(samples[i].qd_size(), robot->dof());
    for (int j = 0; j < robot->dof(); ++j) {
      EXPECT_DOUBLE_EQ(samples[i].q(j), c.q[j]);
      EXPECT_DOUBLE_EQ(samples[i].qd(j), c.qd[j]);
    }
    const Eigen::Vector3d ee = robot->EndEffectorPosition(c.q);
    EXPECT_NEAR(samples[i].ee().x(), ee.x(), 1e-14);
    EXPECT_NEAR(samples[i].ee().y(), ee.y(), 1e-14);
    EXPECT_EQ(samples[i].ee().z(), 0.0);
    // Along a geodesic q̇ᵀgq̇ is constant (integrator tolerance 1e-10).
    EXPECT_NEAR(samples[i].speed_sq(), samples[0].speed_sq(), 1e-7 * samples[0].speed_sq());
  }
}

INSTANTIATE_TEST_SUITE_P(PaperCases, PaperShootTest, ::testing::Values('a', 'b', 'c'));

TEST(ShootRpc, StepSamplingEndsAtFinalTime) {
  TestServer ts;
  v1::ShootRequest request = PaperShoot('b');
  request.set_t_final(0.95);
  request.mutable_sampling()->set_step(0.1);
  const auto result = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const auto samples = CollectSamples(result.messages);
  ASSERT_EQ(samples.size(), 11u);  // 0, 0.1, ..., 0.9, 0.95
  EXPECT_DOUBLE_EQ(samples.back().t(), 0.95);
}

// The paper's Fig. 3b for a shot: the joint-interpolation baseline to where the geodesic went,
// with its end-effector path, only when asked for.
TEST(ShootRpc, BaselineOnRequest) {
  TestServer ts;
  v1::ShootRequest request = PaperShoot('a');
  const auto plain = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(plain.status.ok()) << plain.status.error_message();
  EXPECT_FALSE(plain.messages.back().summary().has_baseline());
  request.set_include_baseline(true);
  const auto result = CallShoot(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const v1::Baseline& baseline = result.messages.back().summary().baseline();
  const auto samples = CollectSamples(result.messages);
  ASSERT_EQ(baseline.path_size(), 101);
  ASSERT_EQ(baseline.ee_path_size(), 101);
  for (int j = 0; j < 2; ++j) {
    EXPECT_DOUBLE_EQ(baseline.path(0).q(j), request.q0(j));
    EXPECT_DOUBLE_EQ(baseline.path(100).q(j), samples.back().q(j));
  }
  const Eigen::Vector3d mid = PaperPlanar2R()->EndEffectorPosition(Vec(baseline.path(50).q()));
  EXPECT_NEAR(baseline.ee_path(50).x(), mid.x(), 1e-15);
  EXPECT_NEAR(baseline.ee_path(50).y(), mid.y(), 1e-15);
  // Under the arc-length metric the geodesic (a straight end-effector line) is the shorter one.
  const double geodesic_length = std::sqrt(samples.back().speed_sq()) * samples.back().t();
  EXPECT_GT(baseline.length(), geodesic_length);
}

// A two-point request streams progress (when asked), samples and a summary that agrees with
// core's SolveTwoPoint; the samples run from q0 to the reached target over the duration.
// The method option picks the back end; both reach the same geodesic, and the summary says which
// ran and how long each took.
TEST(TwoPointRpc, MethodSelectsTheBackEnd) {
  TestServer ts;
  v1::SolveTwoPointRequest request = SmallTwoPoint();
  const auto automatic = CallTwoPoint(ts.stub.get(), request);
  request.mutable_options()->set_method(v1::SOLVER_METHOD_IPOPT);
  const auto ipopt = CallTwoPoint(ts.stub.get(), request);
  ASSERT_TRUE(automatic.status.ok()) << automatic.status.error_message();
  ASSERT_TRUE(ipopt.status.ok()) << ipopt.status.error_message();
  const v1::TwoPointSummary& a = automatic.messages.back().summary();
  const v1::TwoPointSummary& b = ipopt.messages.back().summary();
  EXPECT_EQ(a.solver(), "newton");
  EXPECT_EQ(a.solver_status(), "Newton_Converged");
  EXPECT_GT(a.timings().newton_seconds(), 0.0);
  EXPECT_EQ(a.timings().ipopt_seconds(), 0.0);
  EXPECT_EQ(b.solver(), "ipopt");
  EXPECT_EQ(b.solver_status(), "Solve_Succeeded");
  EXPECT_GT(b.timings().ipopt_seconds(), 0.0);
  EXPECT_EQ(b.timings().newton_seconds(), 0.0);
  ASSERT_TRUE(a.polish_succeeded() && b.polish_succeeded());
  EXPECT_NEAR(a.length(), b.length(), 1e-10 * b.length());
  for (int i = 0; i < a.v0_size(); ++i) EXPECT_NEAR(a.v0(i), b.v0(i), 1e-9) << i;
}

TEST(TwoPointRpc, StreamMatchesCoreSolve) {
  TestServer ts;
  v1::SolveTwoPointRequest request = SmallTwoPoint();
  request.set_report_progress(true);
  request.mutable_time_scaling()->set_duration(2.0);
  request.set_batch_size(10);
  const auto result = CallTwoPoint(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  ASSERT_TRUE(result.messages.back().has_summary());
  // Order: progress*, samples*, summary.
  size_t i = 0;
  int progress = 0;
  while (i < result.messages.size() && result.messages[i].has_progress()) ++i, ++progress;
  EXPECT_GE(progress, 1);
  while (i < result.messages.size() && result.messages[i].has_samples()) ++i;
  EXPECT_EQ(i + 1, result.messages.size());

  const v1::TwoPointSummary& summary = result.messages.back().summary();
  EXPECT_EQ(summary.outcome(), v1::TWO_POINT_OUTCOME_CONVERGED) << summary.message();
  EXPECT_EQ(summary.nodes(), 32);

  TwoPointProblem problem;
  problem.q0 = Vec(request.q0());
  problem.q1 = Vec(request.q1());
  problem.nodes = 32;
  problem.limits = PaperPlanar2R()->limits();
  problem.time_scaling = TimeScaling::Duration(2.0);
  MetricSpec spec;
  spec.kind = MetricKind::kKinetic;
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar2R(), spec);
  const auto core = SolveTwoPoint(*metric, problem);
  ASSERT_TRUE(core.ok());
  EXPECT_NEAR(summary.length(), core->length, 1e-12 * core->length);
  EXPECT_NEAR(summary.energy(), core->energy, 1e-12 * core->energy);
  EXPECT_EQ(summary.iterations(), core->iterations);
  EXPECT_EQ(summary.polished(), core->polished);
  EXPECT_NEAR(summary.baseline().length(), core->baseline.length, 1e-12);
  EXPECT_LE(summary.length(), summary.baseline().length());  // a geodesic is never longer
  // Enough samples to draw the baseline's curved end-effector path, equally spaced on the
  // joint-space segment q0 -> q1_target.
  const int baseline_samples = summary.baseline().path_size();
  ASSERT_GE(baseline_samples, 50);
  ASSERT_EQ(summary.baseline().ee_path_size(), baseline_samples);
  for (int k = 0; k < baseline_samples; ++k) {
    const double s = static_cast<double>(k) / (baseline_samples - 1);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(summary.baseline().path(k).q(j),
                  request.q0(j) + s * (summary.q1_target(j) - request.q0(j)), 1e-12);
    }
  }
  for (int k = 0; k < summary.baseline().path_size(); ++k) {
    const Eigen::Vector3d ee =
        PaperPlanar2R()->EndEffectorPosition(Vec(summary.baseline().path(k).q()));
    EXPECT_NEAR(summary.baseline().ee_path(k).x(), ee.x(), 1e-15);
    EXPECT_NEAR(summary.baseline().ee_path(k).y(), ee.y(), 1e-15);
  }
  // The baseline runs from q0 to the reached target in joint space.
  EXPECT_NEAR(summary.baseline().path(0).q(0), request.q0(0), 1e-15);
  EXPECT_NEAR(summary.baseline().path(summary.baseline().path_size() - 1).q(1),
              summary.q1_target(1), 1e-12);
  ASSERT_EQ(summary.v0_size(), 2);
  ASSERT_EQ(summary.q1_target_size(), 2);

  const auto samples = CollectSamples(result.messages);
  ASSERT_EQ(samples.size(), 51u);
  EXPECT_EQ(summary.sample_count(), 51);
  EXPECT_DOUBLE_EQ(summary.duration(), 2.0);
  EXPECT_DOUBLE_EQ(samples.front().t(), 0.0);
  EXPECT_DOUBLE_EQ(samples.back().t(), 2.0);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(samples.front().q(j), request.q0(j), 1e-12);
    EXPECT_NEAR(samples.back().q(j), summary.q1_target(j), 1e-8);
  }
  // Constant-speed parameterization over T: q̇ᵀgq̇ = (L / T)².
  const double expected_speed_sq = std::pow(summary.length() / 2.0, 2);
  for (const auto& s : samples)
    EXPECT_NEAR(s.speed_sq(), expected_speed_sq, 1e-6 * expected_speed_sq);
}

TEST(TwoPointRpc, MetricSpeedScalingSetsDuration) {
  TestServer ts;
  v1::SolveTwoPointRequest request = SmallTwoPoint(v1::METRIC_KIND_ARC_LENGTH);
  request.mutable_time_scaling()->set_metric_speed(0.5);
  const auto result = CallTwoPoint(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const v1::TwoPointSummary& summary = result.messages.back().summary();
  EXPECT_NEAR(summary.duration(), summary.length() / 0.5, 1e-12 * summary.duration());
  // No progress unless asked.
  for (const auto& m : result.messages) EXPECT_FALSE(m.has_progress());
}

TEST(TwoPointRpc, IterationCapIsAnOutcomeNotAnError) {
  TestServer ts;
  v1::SolveTwoPointRequest request = SmallTwoPoint();
  request.mutable_options()->set_max_iterations(1);
  request.mutable_options()->set_polish(false);
  const auto result = CallTwoPoint(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const v1::TwoPointSummary& summary = result.messages.back().summary();
  EXPECT_EQ(summary.outcome(), v1::TWO_POINT_OUTCOME_ITERATION_LIMIT) << summary.message();
  EXPECT_FALSE(summary.message().empty());
}

TEST(EvaluateMetricRpc, MatchesCoreAndInverts) {
  TestServer ts;
  v1::EvaluateMetricRequest request;
  request.mutable_robot()->set_builtin_name("planar3r");
  request.mutable_metric()->set_kind(v1::METRIC_KIND_KINETIC);
  for (double q : {0.3, -0.7, 1.1}) request.add_q(q);
  request.set_include_derivatives(true);
  grpc::ClientContext context;
  v1::EvaluateMetricResponse response;
  ASSERT_TRUE(ts.stub->EvaluateMetric(&context, request, &response).ok());

  MetricSpec spec;
  spec.kind = MetricKind::kKinetic;
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar3R(), spec);
  const VectorXd q = Vec(request.q());
  MetricEval eval;
  eval.Resize(3, 1);
  metric->Evaluate(q, 1, &eval);
  const auto gamma = ChristoffelSymbols(*metric, q);
  ASSERT_TRUE(gamma.ok());

  ASSERT_TRUE(response.positive_definite());
  ASSERT_EQ(response.g().rows(), 3);
  ASSERT_EQ(response.g().cols(), 3);
  ASSERT_EQ(response.g_inv().data_size(), 9);
  ASSERT_EQ(response.christoffel_size(), 3);
  ASSERT_EQ(response.dg_size(), 3);
  Eigen::Matrix3d g, g_inv;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      g(i, j) = response.g().data(3 * i + j);
      g_inv(i, j) = response.g_inv().data(3 * i + j);
      EXPECT_EQ(g(i, j), eval.g(i, j));
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(response.christoffel(i).data(3 * j + k), (*gamma)[i](j, k));
        EXPECT_EQ(response.dg(k).data(3 * i + j), eval.dg[k](i, j));
      }
    }
  }
  EXPECT_LT((g * g_inv - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_GT(response.rcond(), 0.0);
  const Eigen::Vector3d ee = PaperPlanar3R()->EndEffectorPosition(q);
  EXPECT_NEAR(response.end_effector().x(), ee.x(), 1e-15);
  EXPECT_FALSE(response.description().empty());
}

// The arc-length metric of a planar 3R arm has rank 2: reported, not an error.
TEST(EvaluateMetricRpc, SingularMetricIsReportedNotAnError) {
  TestServer ts;
  v1::EvaluateMetricRequest request;
  request.mutable_robot()->set_builtin_name("planar3r");
  request.mutable_metric()->set_kind(v1::METRIC_KIND_ARC_LENGTH);
  for (double q : {0.3, -0.7, 1.1}) request.add_q(q);
  grpc::ClientContext context;
  v1::EvaluateMetricResponse response;
  ASSERT_TRUE(ts.stub->EvaluateMetric(&context, request, &response).ok());
  EXPECT_FALSE(response.positive_definite());
  EXPECT_FALSE(response.message().empty());
  EXPECT_EQ(response.christoffel_size(), 0);
  EXPECT_EQ(response.g().data_size(), 9);
}

TEST(ListRobotsRpc, ListsThePaperArmsAndTheRealArms) {
  TestServer ts;
  grpc::ClientContext context;
  v1::ListRobotsResponse response;
  ASSERT_TRUE(ts.stub->ListRobots(&context, v1::ListRobotsRequest(), &response).ok());
  ASSERT_EQ(response.robots_size(), 6);
  const std::vector<std::pair<std::string, int>> expected = {
      {"planar2r", 2}, {"planar3r", 3}, {"ur5e", 6}, {"ur5", 6}, {"panda", 7}, {"iiwa14", 7}};
  for (int i = 0; i < 6; ++i) {
    const v1::RobotInfo& robot = response.robots(i);
    EXPECT_EQ(robot.name(), expected[static_cast<size_t>(i)].first);
    EXPECT_EQ(robot.dof(), expected[static_cast<size_t>(i)].second);
    EXPECT_FALSE(robot.description().empty());
    ASSERT_EQ(robot.chain().joints_size(), robot.dof());
    EXPECT_EQ(robot.chain().robot(), robot.name());
  }
  for (int i = 0; i < 2; ++i) {
    const v1::RobotInfo& robot = response.robots(i);
    ASSERT_EQ(robot.planar().link_lengths_size(), robot.dof());
    ASSERT_EQ(robot.planar().tip_masses_size(), robot.dof());
    for (double l : robot.planar().link_lengths()) EXPECT_EQ(l, 1.0);
    for (double m : robot.planar().tip_masses()) EXPECT_EQ(m, 1.0);
    EXPECT_FALSE(robot.planar().has_limits());
    for (const v1::Joint& j : robot.chain().joints()) {
      EXPECT_EQ(j.type(), v1::JOINT_TYPE_CONTINUOUS);
      EXPECT_TRUE(std::isinf(j.lower()) && std::isinf(j.upper()));
    }
  }
  // The Panda as its URDF gives it: joint names, limits, velocity limits, end effector.
  const v1::RobotInfo& panda = response.robots(4);
  EXPECT_EQ(panda.chain().end_effector_link(), "panda_hand_tcp");
  EXPECT_EQ(panda.chain().base_link(), "panda_link0");
  EXPECT_EQ(panda.chain().joints(0).name(), "panda_joint1");
  EXPECT_EQ(panda.chain().joints(0).type(), v1::JOINT_TYPE_REVOLUTE);
  EXPECT_DOUBLE_EQ(panda.chain().joints(0).lower(), -2.8973);
  EXPECT_DOUBLE_EQ(panda.chain().joints(0).upper(), 2.8973);
  EXPECT_DOUBLE_EQ(panda.chain().joints(0).max_velocity(), 2.175);
  // Acceleration and jerk limits: libfranka's for the Panda (kMaxJointAcceleration,
  // kMaxJointJerk), the URDF's drake:acceleration for the iiwa14, none for the UR arms.
  const std::vector<double> panda_accel = {15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};
  const std::vector<double> panda_jerk = {7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0};
  const std::vector<double> iiwa_accel = {8.57, 8.57, 8.74, 11.36, 12.23, 15.72, 15.72};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(panda.chain().joints(i).max_acceleration(), panda_accel[static_cast<size_t>(i)]);
    EXPECT_EQ(panda.chain().joints(i).max_jerk(), panda_jerk[static_cast<size_t>(i)]);
    EXPECT_EQ(response.robots(5).chain().joints(i).max_acceleration(),
              iiwa_accel[static_cast<size_t>(i)]);
    EXPECT_TRUE(std::isinf(response.robots(5).chain().joints(i).max_jerk()));
  }
  for (const v1::Joint& j : response.robots(2).chain().joints()) {
    EXPECT_TRUE(std::isinf(j.max_acceleration()) && std::isinf(j.max_jerk()));
  }
  EXPECT_EQ(response.robots(2).chain().end_effector_link(), "tool0");
  EXPECT_EQ(response.robots(5).chain().end_effector_link(), "iiwa_link_ee");
}

// A custom planar chain given by parameters behaves as the same arm built in core.
TEST(ShootRpc, PlanarChainEqualsBuiltinWithSameParameters) {
  TestServer ts;
  v1::ShootRequest builtin = PaperShoot('b');
  v1::ShootRequest custom = builtin;
  v1::PlanarChain* chain = custom.mutable_robot()->mutable_planar();
  for (int i = 0; i < 2; ++i) {
    chain->add_link_lengths(1.0);
    chain->add_tip_masses(1.0);
  }
  const auto a = CallShoot(ts.stub.get(), builtin);
  const auto b = CallShoot(ts.stub.get(), custom);
  ASSERT_TRUE(a.status.ok());
  ASSERT_TRUE(b.status.ok()) << b.status.error_message();
  const auto sa = CollectSamples(a.messages), sb = CollectSamples(b.messages);
  ASSERT_EQ(sa.size(), sb.size());
  for (size_t i = 0; i < sa.size(); ++i) EXPECT_EQ(sa[i].q(1), sb[i].q(1));
}

}  // namespace
}  // namespace geodesic::server::testing

namespace geodesic::server::testing {
namespace {

v1::ShootRequest PandaShoot() {
  v1::ShootRequest r;
  r.mutable_robot()->set_builtin_name("panda");
  r.mutable_metric()->set_kind(v1::METRIC_KIND_KINETIC);
  for (double q : {0.0, 0.2, 0.0, -1.5, 0.0, 1.8, 0.5}) r.add_q0(q);
  for (double v : {0.3, 0.0, 0.2, 0.0, 0.1, 0.0, 0.4}) r.add_qd0(v);
  r.set_t_final(0.5);
  r.mutable_sampling()->set_count(11);
  return r;
}

// A URDF sent as text is the same robot as the built-in made from the same file: the same
// samples, bit for bit, the same joints, and the answer lists the chain.
TEST(UrdfRpc, UrdfTextEqualsTheBuiltinArm) {
  TestServer ts;
  const v1::ShootRequest builtin = PandaShoot();
  v1::ShootRequest urdf = builtin;
  urdf.mutable_robot()->mutable_urdf()->set_urdf_xml(std::string(BuiltinSpatialArmUrdf("panda")));
  urdf.mutable_robot()->mutable_urdf()->set_end_effector_link("panda_hand_tcp");
  const auto a = CallShoot(ts.stub.get(), builtin);
  for (int repeat = 0; repeat < 2; ++repeat) {  // the second one comes from the cache
    const auto b = CallShoot(ts.stub.get(), urdf);
    ASSERT_TRUE(a.status.ok() && b.status.ok()) << b.status.error_message();
    const auto sa = CollectSamples(a.messages), sb = CollectSamples(b.messages);
    ASSERT_EQ(sa.size(), sb.size());
    for (size_t i = 0; i < sa.size(); ++i) {
      for (int j = 0; j < 7; ++j) EXPECT_EQ(sa[i].q(j), sb[i].q(j));
      EXPECT_EQ(sa[i].ee().z(), sb[i].ee().z());
    }
    const v1::ChainInfo& chain = b.messages.back().summary().chain();
    EXPECT_EQ(chain.dof(), 7);
    EXPECT_EQ(chain.joints(6).name(), "panda_joint7");
    EXPECT_EQ(chain.end_effector_link(), "panda_hand_tcp");
  }
}

// The caps protect the server: a 10 MB URDF and one of 10⁵ links are refused with the field
// named, and the server goes on serving.
TEST(UrdfRpc, ServerSurvivesHugeUrdfs) {
  ServerOptions options;
  options.listen_address = "127.0.0.1:0";
  options.max_request_bytes = 64L << 20;  // let the texts reach the URDF caps
  auto server = GeodesicServer::Start(options);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(64 << 20);
  auto channel = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string((*server)->port()),
                                           grpc::InsecureChannelCredentials(), args);
  auto stub = v1::GeodesicService::NewStub(channel);

  v1::ShootRequest big = PandaShoot();
  big.mutable_robot()->mutable_urdf()->set_urdf_xml(std::string(BuiltinSpatialArmUrdf("panda")) +
                                                    "<!--" + std::string(10u << 20, 'x') + "-->");
  big.mutable_robot()->mutable_urdf()->set_end_effector_link("panda_hand_tcp");
  const auto r1 = CallShoot(stub.get(), big);
  EXPECT_EQ(r1.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ASSERT_EQ(FieldViolations(r1.status).size(), 1u);
  EXPECT_EQ(FieldViolations(r1.status)[0].first, "robot.urdf.urdf_xml");

  std::string chain = "<robot name='long'><link name='l0'/>";
  for (int i = 1; i <= 100000; ++i) {
    const std::string k = std::to_string(i), parent = std::to_string(i - 1);
    chain += "<link name='l" + k + "'/><joint name='j" + k + "' type='fixed'><parent link='l" +
             parent + "'/><child link='l" + k + "'/></joint>";
  }
  v1::ShootRequest many = PandaShoot();
  many.mutable_robot()->mutable_urdf()->set_urdf_xml(chain + "</robot>");
  many.mutable_robot()->mutable_urdf()->set_end_effector_link("l100000");
  const auto r2 = CallShoot(stub.get(), many);
  EXPECT_EQ(r2.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(r2.status.error_message().find("cap"), std::string::npos) << r2.status.error_message();

  const auto ok = CallShoot(stub.get(), PandaShoot());
  EXPECT_TRUE(ok.status.ok()) << ok.status.error_message();
}

}  // namespace
}  // namespace geodesic::server::testing
