// Every validation error: its status code and the field the BadRequest names, in proto terms.
// None of them may be INTERNAL, and none may reach a solver.

#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "geodesic/spatial_arm.h"
#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct ErrorCase {
  std::string name;
  char rpc;  // 's' Shoot, 't' SolveTwoPoint, 'e' EvaluateMetric
  std::function<void(v1::ShootRequest*)> shoot;
  std::function<void(v1::SolveTwoPointRequest*)> two_point;
  std::function<void(v1::EvaluateMetricRequest*)> evaluate;
  grpc::StatusCode code;
  std::string field;        // expected field violation; empty: none expected
  std::string description;  // substring of the violation's description; may be empty
};

// gtest prints a parameter with this (instead of its bytes).
void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.name; }

ErrorCase Shoot(std::string name, std::function<void(v1::ShootRequest*)> edit,
                grpc::StatusCode code, std::string field, std::string description = "") {
  return {std::move(name),       's', std::move(edit), {}, {}, code, std::move(field),
          std::move(description)};
}
ErrorCase TwoPoint(std::string name, std::function<void(v1::SolveTwoPointRequest*)> edit,
                   grpc::StatusCode code, std::string field, std::string description = "") {
  return {std::move(name),       't', {}, std::move(edit), {}, code, std::move(field),
          std::move(description)};
}
ErrorCase Evaluate(std::string name, std::function<void(v1::EvaluateMetricRequest*)> edit,
                   grpc::StatusCode code, std::string field, std::string description = "") {
  return {std::move(name),       'e', {}, {}, std::move(edit), code, std::move(field),
          std::move(description)};
}

using grpc::StatusCode;
constexpr StatusCode kInvalid = StatusCode::INVALID_ARGUMENT;

std::string PandaUrdf() { return std::string(BuiltinSpatialArmUrdf("panda")); }

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void SetUrdf(v1::ShootRequest* r, const std::string& xml, const std::string& ee) {
  r->clear_q0();
  r->clear_qd0();
  for (int i = 0; i < 7; ++i) {
    r->add_q0(0.1);
    r->add_qd0(0.1);
  }
  r->mutable_robot()->mutable_urdf()->set_urdf_xml(xml);
  r->mutable_robot()->mutable_urdf()->set_end_effector_link(ee);
}

ServiceLimits TestLimits() {
  ServiceLimits limits;
  limits.max_nodes = 500;
  limits.max_samples = 1000;
  limits.max_vias = 3;
  limits.max_dof = 8;
  return limits;
}

std::vector<ErrorCase> Cases() {
  using std::numbers::pi;
  return {
      Shoot(
          "NoRobot", [](auto* r) { r->clear_robot(); }, kInvalid, "robot", "is required"),
      Shoot(
          "UnknownBuiltin", [](auto* r) { r->mutable_robot()->set_builtin_name("ur10"); }, kInvalid,
          "robot.builtin_name", "planar2r, planar3r, ur5e, ur5, panda, iiwa14"),
      Shoot(
          "UrdfUnparsable", [](auto* r) { SetUrdf(r, "<robot name='x'><link", "a"); }, kInvalid,
          "robot.urdf.urdf_xml"),
      Shoot(
          "UrdfNoEndEffector", [](auto* r) { SetUrdf(r, PandaUrdf(), ""); }, kInvalid,
          "robot.urdf.end_effector_link", "required"),
      Shoot(
          "UrdfUnknownEndEffector", [](auto* r) { SetUrdf(r, PandaUrdf(), "no_such_link"); },
          kInvalid, "robot.urdf.end_effector_link", "no_such_link"),
      Shoot(
          "UrdfUnknownBase",
          [](auto* r) {
            SetUrdf(r, PandaUrdf(), "panda_hand_tcp");
            r->mutable_robot()->mutable_urdf()->set_base_link("nowhere");
          },
          kInvalid, "robot.urdf.base_link", "nowhere"),
      Shoot(
          "UrdfFloatingJointOnChain",
          [](auto* r) {
            SetUrdf(r,
                    Replace(PandaUrdf(), R"(name="panda_joint4" type="revolute")",
                            R"(name="panda_joint4" type="floating")"),
                    "panda_hand_tcp");
          },
          kInvalid, "robot.urdf.urdf_xml", "panda_joint4"),
      Shoot(
          "UrdfNegativeMass",
          [](auto* r) {
            SetUrdf(
                r,
                Replace(PandaUrdf(), R"(<mass value="4.970684"/>)", R"(<mass value="-4.970684"/>)"),
                "panda_hand_tcp");
          },
          kInvalid, "robot.urdf.urdf_xml", "mass"),
      Shoot(
          "UrdfOverByteCap",
          [](auto* r) {
            SetUrdf(r, PandaUrdf() + "<!--" + std::string(3u << 20, 'x') + "-->", "panda_hand_tcp");
          },
          kInvalid, "robot.urdf.urdf_xml", "cap"),
      Shoot(
          "UrdfOverLinkCap",
          [](auto* r) {
            std::string text = "<robot name='long'><link name='l0'/>";
            for (int i = 1; i <= 20000; ++i) {
              text += "<link name='l" + std::to_string(i) + "'/><joint name='j" +
                      std::to_string(i) + "' type='continuous'><parent link='l" +
                      std::to_string(i - 1) + "'/><child link='l" + std::to_string(i) +
                      "'/></joint>";
            }
            SetUrdf(r, text + "</robot>", "l20000");
          },
          kInvalid, "robot.urdf.urdf_xml", "cap"),
      Shoot(
          "MetricUnspecified", [](auto* r) { r->clear_metric(); }, kInvalid, "metric.kind",
          "is required"),
      Shoot(
          "MetricUnknownEnum",
          [](auto* r) { r->mutable_metric()->set_kind(static_cast<v1::MetricKind>(42)); }, kInvalid,
          "metric.kind"),
      Shoot(
          "NegativeWeight",
          [](auto* r) {
            r->mutable_metric()->set_kind(v1::METRIC_KIND_COMBINED);
            r->mutable_metric()->set_c(-1);
          },
          kInvalid, "metric.c"),
      Shoot(
          "ZeroWeights",
          [](auto* r) {
            r->mutable_metric()->set_kind(v1::METRIC_KIND_COMBINED);
            r->mutable_metric()->set_c(0);
            r->mutable_metric()->set_d(0);
          },
          kInvalid, "metric"),
      Shoot(
          "PoseRhoZero",
          [](auto* r) {
            r->mutable_metric()->set_kind(v1::METRIC_KIND_POSE);
            r->mutable_metric()->set_rho(0);
          },
          kInvalid, "metric.rho"),
      Shoot(
          "ArmatureWrongSize", [](auto* r) { r->mutable_metric()->add_armature(0.1); }, kInvalid,
          "metric.armature", "expected 2"),
      Shoot(
          "ArmatureNegative",
          [](auto* r) {
            r->mutable_metric()->add_armature(0.1);
            r->mutable_metric()->add_armature(-0.1);
          },
          kInvalid, "metric.armature[1]"),
      Shoot(
          "Q0NaN", [](auto* r) { r->set_q0(1, kNaN); }, kInvalid, "q0[1]", "is NaN"),
      Shoot(
          "Q0WrongSize", [](auto* r) { r->add_q0(0.0); }, kInvalid, "q0", "expected 2"),
      Shoot(
          "Qd0Inf", [](auto* r) { r->set_qd0(0, kInf); }, kInvalid, "qd0[0]"),
      Shoot(
          "Qd0Missing", [](auto* r) { r->clear_qd0(); }, kInvalid, "qd0"),
      // Defect 5 (issue 11): qd0 = 1e155 answered SINGULARITY ("rcond 0.4375 < 1e-10") with
      // speed_sq = inf in its one sample.
      Shoot(
          "Qd0OverflowsTheSpeed",
          [](auto* r) {
            r->set_qd0(0, 1e155);
            r->set_qd0(1, 1e155);
          },
          kInvalid, "qd0", "must be finite in double precision"),
      Shoot(
          "Q0BeyondTheCoordinateRange", [](auto* r) { r->set_q0(0, -1e300); }, kInvalid, "q0[0]",
          "within ±1e15"),
      Shoot(
          "NegativeSpan", [](auto* r) { r->set_t_final(-1); }, kInvalid, "t_final"),
      Shoot(
          "NaNSpan", [](auto* r) { r->set_t_final(kNaN); }, kInvalid, "t_final"),
      Shoot(
          "ZeroRtol", [](auto* r) { r->set_rtol(0); }, kInvalid, "rtol"),
      Shoot(
          "ZeroAtol", [](auto* r) { r->set_atol(0); }, kInvalid, "atol"),
      Shoot(
          "ZeroMaxSteps", [](auto* r) { r->set_max_steps(0); }, kInvalid, "max_steps"),
      Shoot(
          "OneSample", [](auto* r) { r->mutable_sampling()->set_count(1); }, kInvalid,
          "sampling.count"),
      Shoot(
          "NegativeCount", [](auto* r) { r->mutable_sampling()->set_count(-5); }, kInvalid,
          "sampling.count"),
      Shoot(
          "ZeroStep", [](auto* r) { r->mutable_sampling()->set_step(0); }, kInvalid,
          "sampling.step"),
      Shoot(
          "SamplesOverCap", [](auto* r) { r->mutable_sampling()->set_count(1001); }, kInvalid,
          "sampling.count", "cap"),
      Shoot(
          "TinyStepOverCap", [](auto* r) { r->mutable_sampling()->set_step(1e-9); }, kInvalid,
          "sampling.step", "cap"),
      Shoot(
          "NegativeBatch", [](auto* r) { r->set_batch_size(-1); }, kInvalid, "batch_size"),
      Shoot(
          "HugeBatch", [](auto* r) { r->set_batch_size(1 << 20); }, kInvalid, "batch_size"),
      Shoot(
          "PlanarNegativeLength",
          [](auto* r) {
            auto* chain = r->mutable_robot()->mutable_planar();
            chain->add_link_lengths(1.0);
            chain->add_link_lengths(-2.0);
            chain->add_tip_masses(1.0);
            chain->add_tip_masses(1.0);
          },
          kInvalid, "robot.planar.link_lengths[1]"),
      Shoot(
          "PlanarMassCount",
          [](auto* r) {
            auto* chain = r->mutable_robot()->mutable_planar();
            chain->add_link_lengths(1.0);
            chain->add_link_lengths(1.0);
            chain->add_tip_masses(1.0);
          },
          kInvalid, "robot.planar.tip_masses", "expected 2"),
      Shoot(
          "PlanarNoLinks", [](auto* r) { r->mutable_robot()->mutable_planar(); }, kInvalid,
          "robot.planar.link_lengths"),
      Shoot(
          "PlanarTooManyLinks",
          [](auto* r) {
            auto* chain = r->mutable_robot()->mutable_planar();
            for (int i = 0; i < 9; ++i) {
              chain->add_link_lengths(1.0);
              chain->add_tip_masses(1.0);
            }
          },
          kInvalid, "robot.planar.link_lengths", "cap"),
      Shoot(
          "PlanarLimitsWrongSize",
          [](auto* r) {
            auto* chain = r->mutable_robot()->mutable_planar();
            for (int i = 0; i < 2; ++i) {
              chain->add_link_lengths(1.0);
              chain->add_tip_masses(1.0);
            }
            chain->mutable_limits()->add_lower(-1);
            chain->mutable_limits()->add_upper(1);
          },
          kInvalid, "robot.planar.limits.lower"),
      // det G = l1² l2² sin² q2: the stretched 2R arm is singular for the arc-length metric.
      Shoot(
          "SingularAtStart",
          [](auto* r) {
            r->mutable_metric()->set_kind(v1::METRIC_KIND_ARC_LENGTH);
            r->set_q0(1, 0.0);
          },
          StatusCode::FAILED_PRECONDITION, "q0"),
      Shoot(
          "RankDeficientMetric",
          [](auto* r) {
            r->mutable_robot()->set_builtin_name("planar3r");
            r->mutable_metric()->set_kind(v1::METRIC_KIND_ARC_LENGTH);
            r->add_q0(0.1);
            r->add_qd0(1.0);
          },
          StatusCode::FAILED_PRECONDITION, "q0", "rank"),

      TwoPoint(
          "NoRobot", [](auto* r) { r->clear_robot(); }, kInvalid, "robot"),
      TwoPoint(
          "OneNode", [](auto* r) { r->set_nodes(1); }, kInvalid, "nodes", ">= 2"),
      TwoPoint(
          "NegativeNodes", [](auto* r) { r->set_nodes(-3); }, kInvalid, "nodes"),
      TwoPoint(
          "NodesOverCap", [](auto* r) { r->set_nodes(501); }, kInvalid, "nodes", "cap"),
      TwoPoint(
          "Q1NaN", [](auto* r) { r->set_q1(0, kNaN); }, kInvalid, "q1[0]", "is NaN"),
      TwoPoint(
          "Q1WrongSize", [](auto* r) { r->add_q1(1.0); }, kInvalid, "q1", "expected 2"),
      // Defect 3: q1 = (1e300, 1) answered NUMERICAL_FAILURE with Inf and NaN in every sample
      // and wrap = INT32_MIN.
      TwoPoint(
          "Q1BeyondTheCoordinateRange", [](auto* r) { r->set_q1(0, 1e300); }, kInvalid, "q1[0]",
          "must be within ±1e15"),
      // Defect 4: duration 1e300 got FAILED_PRECONDITION naming "result.v0" (not a request field)
      // after the whole solve; duration 1e-300 would give infinite velocities.
      TwoPoint(
          "DurationTooLong", [](auto* r) { r->mutable_time_scaling()->set_duration(1e300); },
          kInvalid, "time_scaling.duration", "[1e-09, 1e+09]"),
      TwoPoint(
          "DurationTooShort", [](auto* r) { r->mutable_time_scaling()->set_duration(1e-300); },
          kInvalid, "time_scaling.duration", "[1e-09, 1e+09]"),
      TwoPoint(
          "MetricSpeedTooHigh", [](auto* r) { r->mutable_time_scaling()->set_metric_speed(1e300); },
          kInvalid, "time_scaling.metric_speed", "[1e-09, 1e+09]"),
      TwoPoint(
          "ViaBeyondTheCoordinateRange",
          [](auto* r) {
            auto* via = r->add_vias();
            via->set_node(10);
            via->add_q(0.5);
            via->add_q(1e16);
          },
          kInvalid, "vias[0].q[1]", "within ±1e15"),
      TwoPoint(
          "Q0OutsideLimits",
          [](auto* r) {
            r->mutable_limits()->add_lower(-0.1);
            r->mutable_limits()->add_lower(-pi);
            r->mutable_limits()->add_upper(0.1);
            r->mutable_limits()->add_upper(pi);
          },
          StatusCode::OUT_OF_RANGE, "q0[0]"),
      TwoPoint(
          "LimitsLowerAboveUpper",
          [](auto* r) {
            r->mutable_limits()->add_lower(1.0);
            r->mutable_limits()->add_lower(-pi);
            r->mutable_limits()->add_upper(-1.0);
            r->mutable_limits()->add_upper(pi);
          },
          kInvalid, "limits.lower[0]"),
      TwoPoint(
          "ViaNodeOutOfRange",
          [](auto* r) {
            auto* via = r->add_vias();
            via->set_node(32);
            via->add_q(0.5);
            via->add_q(0.5);
          },
          kInvalid, "vias[0].node"),
      TwoPoint(
          "ViaNaN",
          [](auto* r) {
            auto* via = r->add_vias();
            via->set_node(10);
            via->add_q(0.5);
            via->add_q(kNaN);
          },
          kInvalid, "vias[0].q[1]", "is NaN"),
      TwoPoint(
          "TooManyVias",
          [](auto* r) {
            for (int i = 1; i <= 4; ++i) {
              auto* via = r->add_vias();
              via->set_node(i);
              via->add_q(0.5);
              via->add_q(0.5);
            }
          },
          kInvalid, "vias", "cap"),
      TwoPoint(
          "GuessWrongCount", [](auto* r) { r->add_initial_guess()->add_q(0.0); }, kInvalid,
          "initial_guess", "expected nodes + 1"),
      TwoPoint(
          "GuessEntryNaN",
          [](auto* r) {
            r->set_nodes(4);
            for (int k = 0; k <= 4; ++k) {
              auto* c = r->add_initial_guess();
              c->add_q(r->q0(0));
              c->add_q(k == 2 ? kNaN : r->q0(1));
            }
          },
          kInvalid, "initial_guess[2].q[1]", "is NaN"),
      TwoPoint(
          "ZeroTolerance", [](auto* r) { r->mutable_options()->set_tolerance(0); }, kInvalid,
          "options.tolerance"),
      TwoPoint(
          "UnknownMethod",
          [](auto* r) { r->mutable_options()->set_method(static_cast<v1::SolverMethod>(42)); },
          kInvalid, "options.method"),
      TwoPoint(
          "ZeroIterations", [](auto* r) { r->mutable_options()->set_max_iterations(0); }, kInvalid,
          "options.max_iterations"),
      TwoPoint(
          "NegativeDuration", [](auto* r) { r->mutable_time_scaling()->set_duration(-1); },
          kInvalid, "time_scaling.duration"),
      TwoPoint(
          "NaNMetricSpeed", [](auto* r) { r->mutable_time_scaling()->set_metric_speed(kNaN); },
          kInvalid, "time_scaling.metric_speed"),
      TwoPoint(
          "SamplesOverCap", [](auto* r) { r->mutable_sampling()->set_count(5000); }, kInvalid,
          "sampling.count", "cap"),
      TwoPoint(
          "SingularAtStart",
          [](auto* r) {
            r->mutable_metric()->set_kind(v1::METRIC_KIND_ARC_LENGTH);
            r->set_q0(1, 0.0);
          },
          StatusCode::FAILED_PRECONDITION, "q0"),

      Evaluate(
          "QWrongSize", [](auto* r) { r->add_q(0.0); }, kInvalid, "q", "expected 2"),
      Evaluate(
          "QInf", [](auto* r) { r->set_q(0, -kInf); }, kInvalid, "q[0]"),
      Evaluate(
          "NoMetric", [](auto* r) { r->clear_metric(); }, kInvalid, "metric.kind"),
  };
}

class ValidationTest : public ::testing::TestWithParam<ErrorCase> {
 protected:
  static void SetUpTestSuite() { server_ = new TestServer(TestLimits()); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  static TestServer* server_;
};
TestServer* ValidationTest::server_ = nullptr;

TEST_P(ValidationTest, NamesTheField) {
  const ErrorCase& c = GetParam();
  grpc::Status status;
  size_t messages = 0;
  if (c.rpc == 's') {
    v1::ShootRequest request = PaperShoot('b');
    c.shoot(&request);
    auto result = CallShoot(server_->stub.get(), request);
    status = result.status;
    messages = result.messages.size();
  } else if (c.rpc == 't') {
    v1::SolveTwoPointRequest request = SmallTwoPoint();
    c.two_point(&request);
    auto result = CallTwoPoint(server_->stub.get(), request);
    status = result.status;
    messages = result.messages.size();
  } else {
    v1::EvaluateMetricRequest request;
    request.mutable_robot()->set_builtin_name("planar2r");
    request.mutable_metric()->set_kind(v1::METRIC_KIND_KINETIC);
    request.add_q(0.1);
    request.add_q(0.2);
    c.evaluate(&request);
    grpc::ClientContext context;
    v1::EvaluateMetricResponse response;
    status = server_->stub->EvaluateMetric(&context, request, &response);
  }
  EXPECT_EQ(status.error_code(), c.code) << status.error_message();
  EXPECT_NE(status.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_EQ(messages, 0u) << "an error must come before any streamed message";
  const auto violations = FieldViolations(status);
  if (c.field.empty()) {
    EXPECT_TRUE(violations.empty());
    EXPECT_FALSE(status.error_message().empty());
    return;
  }
  ASSERT_EQ(violations.size(), 1u) << status.error_message();
  EXPECT_EQ(violations[0].first, c.field) << violations[0].second;
  EXPECT_NE(violations[0].second.find(c.description), std::string::npos)
      << "description: " << violations[0].second;
  // The plain message names the field too, for clients that ignore details.
  EXPECT_EQ(status.error_message().rfind(c.field + ": ", 0), 0u) << status.error_message();
}

INSTANTIATE_TEST_SUITE_P(AllErrors, ValidationTest, ::testing::ValuesIn(Cases()),
                         [](const auto& p) {
                           const char* rpc = p.param.rpc == 's'   ? "Shoot"
                                             : p.param.rpc == 't' ? "TwoPoint"
                                                                  : "Evaluate";
                           return std::string(rpc) + "_" + p.param.name;
                         });

}  // namespace
}  // namespace geodesic::server::testing
