// Acceleration and jerk limits of the built-in arms (JointInfo::max_acceleration / max_jerk):
// the Panda's are libfranka's published constants, the iiwa14's the drake:acceleration
// attributes of its embedded URDF (read here from the raw text, independently of the parser);
// the UR arms have none. They reach the registry (BuiltinRobots, FindBuiltinRobot) and the
// time-optimal limits taken from the robot (ResolveLimits). UrdfOptions::rate_limits errors name
// their field.

#include <cmath>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/test_util.h"
#include "geodesic/robot_metric.h"
#include "geodesic/robots.h"
#include "geodesic/spatial_arm.h"
#include "geodesic/time_law.h"

namespace geodesic {
namespace {

using testing::IsErrorWithField;
using testing::IsOk;

constexpr double kInf = std::numeric_limits<double>::infinity();

// libfranka, include/franka/rate_limiting.h (Panda releases): kMaxJointAcceleration (rad/s²) and
// kMaxJointJerk (rad/s³).
const std::vector<double> kPandaAcceleration = {15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};
const std::vector<double> kPandaJerk = {7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0};

// The drake:acceleration attribute of every <limit> in a URDF text, by the name of the <joint>
// element it is in, in the order of the text.
std::vector<std::pair<std::string, double>> DrakeAccelerations(const std::string& urdf) {
  std::vector<std::pair<std::string, double>> out;
  const std::regex joint(
      R"re(<joint\s+name="([^"]+)"\s+type="(revolute|prismatic|continuous)">)re");
  const std::regex accel(R"re(drake:acceleration="([^"]+)")re");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint);
       it != std::sregex_iterator(); ++it) {
    const size_t begin = static_cast<size_t>(it->position(0));
    const size_t end = urdf.find("</joint>", begin);
    const std::string body = urdf.substr(begin, end - begin);
    std::smatch m;
    if (std::regex_search(body, m, accel)) out.emplace_back((*it)[1], std::stod(m[1]));
  }
  return out;
}

const Robot& Registered(const std::string& name) {
  for (const BuiltinRobot& b : BuiltinRobots()) {
    if (b.robot->name() == name) return *b.robot;
  }
  ADD_FAILURE() << name << " is not in BuiltinRobots()";
  static const RobotPtr none;
  return *none;
}

TEST(BuiltinRateLimits, PandaCarriesLibfrankasFigures) {
  const StatusOr<RobotPtr> panda = FindBuiltinRobot("panda");
  ASSERT_THAT(panda, IsOk());
  const Robot& listed = Registered("panda");
  ASSERT_EQ((*panda)->dof(), 7);
  for (int i = 0; i < 7; ++i) {
    SCOPED_TRACE("joint " + std::to_string(i));
    EXPECT_EQ((*panda)->joints()[i].name, "panda_joint" + std::to_string(i + 1));
    EXPECT_EQ((*panda)->joints()[i].max_acceleration, kPandaAcceleration[i]);
    EXPECT_EQ((*panda)->joints()[i].max_jerk, kPandaJerk[i]);
    EXPECT_EQ(listed.joints()[i].max_acceleration, kPandaAcceleration[i]);
    EXPECT_EQ(listed.joints()[i].max_jerk, kPandaJerk[i]);
  }
}

TEST(BuiltinRateLimits, Iiwa14CarriesItsUrdfsDrakeAccelerations) {
  const std::string text(BuiltinSpatialArmUrdf("iiwa14"));
  const auto expected = DrakeAccelerations(text);
  ASSERT_EQ(expected.size(), 7u);
  const StatusOr<RobotPtr> iiwa = FindBuiltinRobot("iiwa14");
  ASSERT_THAT(iiwa, IsOk());
  const Robot& listed = Registered("iiwa14");
  ASSERT_EQ((*iiwa)->dof(), 7);
  for (int i = 0; i < 7; ++i) {
    SCOPED_TRACE(expected[i].first);
    EXPECT_EQ((*iiwa)->joints()[i].name, expected[i].first);
    EXPECT_EQ((*iiwa)->joints()[i].max_acceleration, expected[i].second);
    EXPECT_EQ((*iiwa)->joints()[i].max_jerk, kInf);
    EXPECT_EQ(listed.joints()[i].max_acceleration, expected[i].second);
  }
}

TEST(BuiltinRateLimits, UrArmsHaveNone) {
  for (const char* name : {"ur5e", "ur5"}) {
    SCOPED_TRACE(name);
    const StatusOr<RobotPtr> arm = FindBuiltinRobot(name);
    ASSERT_THAT(arm, IsOk());
    for (const JointInfo& j : (*arm)->joints()) {
      EXPECT_EQ(j.max_acceleration, kInf);
      EXPECT_EQ(j.max_jerk, kInf);
    }
  }
}

TEST(BuiltinRateLimits, TimeOptimalLimitsComeFromTheRobot) {
  const StatusOr<RobotPtr> panda = FindBuiltinRobot("panda");
  ASSERT_THAT(panda, IsOk());
  const MetricPtr metric = *MakeRobotMetric(*panda, MetricSpec::Kinetic());
  const StatusOr<KinematicLimits> limits = ResolveLimits(*metric, TimeOptimalSpec{});
  ASSERT_THAT(limits, IsOk());
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(limits->max_acceleration[i], kPandaAcceleration[i]);
    EXPECT_EQ(limits->max_velocity[i], (*panda)->joints()[i].max_velocity);
  }
  // The UR5e has no acceleration limits: the request must give them, and is told which field.
  const MetricPtr ur5e = *MakeRobotMetric(*FindBuiltinRobot("ur5e"), MetricSpec::Kinetic());
  EXPECT_THAT(ResolveLimits(*ur5e, TimeOptimalSpec{}),
              IsErrorWithField(StatusCode::kInvalidArgument, "time_scaling.max_acceleration"));
}

TEST(BuiltinRateLimits, UrdfRateLimitErrorsNameTheirField) {
  const std::string text(BuiltinSpatialArmUrdf("panda"));
  UrdfOptions options;
  options.end_effector_link = "panda_hand_tcp";
  options.rate_limits = {{"panda_joint1", 1.0, 2.0}, {"no_such_joint", 1.0, 2.0}};
  EXPECT_THAT(SpatialArm::FromUrdf(text, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "rate_limits[1].joint"));
  options.rate_limits = {{"panda_joint2", 0.0, 2.0}};
  EXPECT_THAT(SpatialArm::FromUrdf(text, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "rate_limits[0].max_acceleration"));
  options.rate_limits = {{"panda_joint2", 1.0, std::nan("")}};
  EXPECT_THAT(SpatialArm::FromUrdf(text, options),
              IsErrorWithField(StatusCode::kInvalidArgument, "rate_limits[0].max_jerk"));
  options.rate_limits = {{"panda_joint3", 3.0, kInf}};
  const auto arm = SpatialArm::FromUrdf(text, options);
  ASSERT_THAT(arm, IsOk());
  EXPECT_EQ((*arm)->joints()[2].max_acceleration, 3.0);
  EXPECT_EQ((*arm)->joints()[2].max_jerk, kInf);
  EXPECT_EQ((*arm)->joints()[0].max_acceleration, kInf);  // not given: unknown
}

}  // namespace
}  // namespace geodesic
