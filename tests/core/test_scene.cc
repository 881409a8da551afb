// Scenes: every bad input named by its proto field, allowed contacts, the start/goal status, and
// the example scene for the Panda (examples/scenes/panda_shelf.json).

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/format.h"
#include "core/collision_test_util.h"
#include "core/scene_json.h"
#include "core/test_util.h"
#include "geodesic/collision.h"
#include "geodesic/planar_arm.h"
#include "geodesic/spatial_arm.h"

namespace geodesic {
namespace {

using ::testing::HasSubstr;
using testing::IsErrorWithField;
using testing::IsOk;
using testing::RandomInLimits;
using testing::SeededRng;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Scene OneOfEach() {
  Scene s;
  s.obstacles.push_back({"ball", SphereShape{Eigen::Vector3d(1, 0, 0), 0.1}});
  s.obstacles.push_back({"box", BoxShape{Eigen::Vector3d(0, 1, 0), Eigen::Quaterniond::Identity(),
                                         Eigen::Vector3d(0.1, 0.2, 0.3)}});
  s.obstacles.push_back(
      {"pole", CapsuleShape{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 2), 0.05}});
  s.obstacles.push_back(
      {"floor", HalfSpaceShape{Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0, 2)}});
  return s;
}

void ExpectBad(const Scene& s, const std::string& field, const std::string& words,
               const SceneLimits& limits = {}) {
  const Status st = s.Validate(limits);
  EXPECT_THAT(st, IsErrorWithField(StatusCode::kInvalidArgument, field)) << st.ToString();
  EXPECT_THAT(st.message(), HasSubstr(words)) << st.ToString();
}

template <typename Shape, typename F>
Scene With(int index, F edit) {
  Scene s = OneOfEach();
  edit(std::get<Shape>(s.obstacles[index].shape));
  return s;
}

TEST(SceneValidation, AGoodSceneValidates) { EXPECT_THAT(OneOfEach().Validate(), IsOk()); }

TEST(SceneValidation, ObstacleNumbers) {
  ExpectBad(With<SphereShape>(0, [](SphereShape& x) { x.center.y() = kNaN; }),
            "scene.obstacles[0].sphere.center", "finite");
  ExpectBad(With<SphereShape>(0, [](SphereShape& x) { x.radius = 0.0; }),
            "scene.obstacles[0].sphere.radius", "> 0");
  ExpectBad(With<SphereShape>(0, [](SphereShape& x) { x.radius = kInf; }),
            "scene.obstacles[0].sphere.radius", "finite");
  ExpectBad(With<BoxShape>(1, [](BoxShape& x) { x.half_extents[1] = -0.1; }),
            "scene.obstacles[1].box.half_extents[1]", "> 0");
  ExpectBad(With<BoxShape>(1, [](BoxShape& x) { x.half_extents[2] = kNaN; }),
            "scene.obstacles[1].box.half_extents[2]", "finite");
  ExpectBad(With<BoxShape>(1, [](BoxShape& x) { x.center.x() = kInf; }),
            "scene.obstacles[1].box.center", "finite");
  ExpectBad(
      With<BoxShape>(1, [](BoxShape& x) { x.orientation = Eigen::Quaterniond(1, 0, 0, 2e-3); }),
      "scene.obstacles[1].box.orientation", "unit quaternion");
  ExpectBad(
      With<BoxShape>(1, [](BoxShape& x) { x.orientation = Eigen::Quaterniond(kNaN, 0, 0, 0); }),
      "scene.obstacles[1].box.orientation", "finite");
  ExpectBad(With<CapsuleShape>(2, [](CapsuleShape& x) { x.b.z() = kNaN; }),
            "scene.obstacles[2].capsule.b", "finite");
  ExpectBad(With<CapsuleShape>(2, [](CapsuleShape& x) { x.radius = -1; }),
            "scene.obstacles[2].capsule.radius", "> 0");
  ExpectBad(With<HalfSpaceShape>(3, [](HalfSpaceShape& x) { x.normal.setZero(); }),
            "scene.obstacles[3].half_space.normal", "zero");
  ExpectBad(With<HalfSpaceShape>(3, [](HalfSpaceShape& x) { x.point.x() = kNaN; }),
            "scene.obstacles[3].half_space.point", "finite");
  // Within the tolerance a quaternion is accepted and normalized by the checker.
  const Scene almost =
      With<BoxShape>(1, [](BoxShape& x) { x.orientation = Eigen::Quaterniond(1 + 5e-7, 0, 0, 0); });
  EXPECT_THAT(almost.Validate(), IsOk());
  const ObstacleGeometry g = ObstacleGeometry::From(almost.obstacles[1].shape);
  EXPECT_LT((g.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(SceneValidation, IdsCountsAndMargin) {
  Scene s = OneOfEach();
  s.obstacles[2].id = "ball";
  ExpectBad(s, "scene.obstacles[2].id", "earlier obstacle");
  s.obstacles[2].id = "";
  ExpectBad(s, "scene.obstacles[2].id", "empty");
  s.obstacles[2].id = std::string(129, 'x');
  ExpectBad(s, "scene.obstacles[2].id", "129 bytes");
  s.obstacles[2].id = std::string(128, 'x');
  EXPECT_THAT(s.Validate(), IsOk());
  SceneLimits three;
  three.max_obstacles = 3;
  ExpectBad(OneOfEach(), "scene.obstacles", "4 obstacles; at most 3", three);
  for (const double m : {-1e-3, kNaN, kInf}) {
    Scene bad = OneOfEach();
    bad.margin = m;
    ExpectBad(bad, "scene.margin", ">= 0");
  }
}

TEST(SceneValidation, RobotGeometryAndAllowedContacts) {
  Scene s = OneOfEach();
  s.robot_geometry.spheres = {{"a", Eigen::Vector3d::Zero(), 0.1},
                              {"", Eigen::Vector3d::Zero(), 0.1}};
  ExpectBad(s, "scene.robot_geometry.spheres[1].link", "name a link");
  s.robot_geometry.spheres[1] = {"b", Eigen::Vector3d(0, kNaN, 0), 0.1};
  ExpectBad(s, "scene.robot_geometry.spheres[1].center", "finite");
  s.robot_geometry.spheres[1] = {"b", Eigen::Vector3d::Zero(), 0.0};
  ExpectBad(s, "scene.robot_geometry.spheres[1].radius", "> 0");
  s.robot_geometry.spheres.pop_back();
  s.robot_geometry.planar_link_radii = {0.1};
  ExpectBad(s, "scene.robot_geometry", "not both");
  s.robot_geometry.spheres.clear();
  s.robot_geometry.planar_link_radii = {0.1, -0.1};
  ExpectBad(s, "scene.robot_geometry.planar_link_radii[1]", ">= 0");
  SceneLimits one;
  one.max_robot_spheres = 1;
  Scene two = OneOfEach();
  two.robot_geometry.spheres = {{"a", Eigen::Vector3d::Zero(), 0.1},
                                {"b", Eigen::Vector3d::Zero(), 0.1}};
  ExpectBad(two, "scene.robot_geometry.spheres", "2 spheres; at most 1", one);

  Scene a = OneOfEach();
  a.allowed = {{"panda_link1", "box", ""}, {"l", "nothing", ""}};
  ExpectBad(a, "scene.allowed[1].obstacle_id", "'nothing' is not the id");
  a.allowed[1] = {"l", "box", "m"};
  ExpectBad(a, "scene.allowed[1]", "exactly one");
  a.allowed[1] = {"l", "", ""};
  ExpectBad(a, "scene.allowed[1]", "exactly one");
  a.allowed[1] = {"", "box", ""};
  ExpectBad(a, "scene.allowed[1].link", "name a link");
  // Links are checked against the robot by the checker.
  a.allowed[1] = {"panda_link9", "box", ""};
  EXPECT_THAT(CollisionChecker::Create(*BuiltinSpatialArm("panda"), a),
              IsErrorWithField(StatusCode::kInvalidArgument, "scene.allowed[1].link"));
  a.allowed[1] = {"panda_link1", "", "panda_link9"};
  EXPECT_THAT(CollisionChecker::Create(*BuiltinSpatialArm("panda"), a),
              IsErrorWithField(StatusCode::kInvalidArgument, "scene.allowed[1].other_link"));
  // The checker runs Scene::Validate first.
  Scene nan = OneOfEach();
  nan.margin = kNaN;
  EXPECT_THAT(CollisionChecker::Create(*BuiltinSpatialArm("panda"), nan),
              IsErrorWithField(StatusCode::kInvalidArgument, "scene.margin"));
  EXPECT_THAT(CollisionChecker::Create(nullptr, Scene{}),
              IsErrorWithField(StatusCode::kInvalidArgument, "robot"));
}

// ---------------------------------------------------------------------------------------------
// Allowed (link, obstacle) contacts and the start/goal status.

TEST(SceneContacts, BaseOnTheTableIsAllowedAndTheStartStatusNamesThePair) {
  const auto panda = *BuiltinSpatialArm("panda");
  const Eigen::VectorXd ready = testing::Vec({0, -0.785, 0, -2.356, 0, 1.571, 0.785});
  Scene table;
  table.obstacles.push_back(
      {"table", HalfSpaceShape{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()}});
  CollisionWorkspace ws;
  // The base spheres reach 2 cm below z = 0: in collision with the table unless allowed.
  const auto strict = *CollisionChecker::Create(panda, table);
  const Status s = strict->CheckConfiguration(ready, "q0", &ws);
  EXPECT_THAT(s, IsErrorWithField(StatusCode::kFailedPrecondition, "q0"));
  EXPECT_THAT(s.message(), HasSubstr("on link 'panda_link0'"));
  EXPECT_THAT(s.message(), HasSubstr("obstacle 'table'"));
  EXPECT_THAT(s.message(), HasSubstr("overlap by 0.02 m (penetration depth"));
  std::cout << "[ message  ] " << s.ToString() << std::endl;
  table.allowed.push_back({"panda_link0", "table", ""});
  const auto allowed = *CollisionChecker::Create(panda, table);
  EXPECT_THAT(allowed->CheckConfiguration(ready, "q0", &ws), IsOk());
  // A box the hand reaches into: named with its sphere, link, id and depth; the field as given.
  Scene box = table;
  const Eigen::Vector3d tcp = panda->EndEffectorPosition(ready);
  box.obstacles.push_back(
      {"crate", BoxShape{tcp + Eigen::Vector3d(0, 0, -0.1), Eigen::Quaterniond::Identity(),
                         Eigen::Vector3d(0.1, 0.1, 0.1)}});
  const auto crate = *CollisionChecker::Create(panda, box);
  const Contact c = crate->Clearance(ready, &ws);
  ASSERT_TRUE(c.found());
  ASSERT_LT(c.distance, 0.0);
  const Status goal = crate->CheckConfiguration(ready, "items[2].q1", &ws);
  EXPECT_THAT(goal, IsErrorWithField(StatusCode::kFailedPrecondition, "items[2].q1"));
  EXPECT_EQ(goal.message(),
            "items[2].q1 is in collision: sphere " + std::to_string(c.sphere) + " on link '" +
                crate->spheres()[c.sphere].link + "' and obstacle 'crate' overlap by " +
                internal::FormatDouble(-c.distance) + " m (penetration depth; signed distance " +
                internal::FormatDouble(c.distance) + " m, margin 0 m)");
  // Clear of it but within the margin: named as a margin violation.
  // A wall 3 cm beyond the arm's farthest sphere in x.
  Scene near = table;
  near.margin = 0.05;
  const Eigen::Matrix3Xd centers = allowed->SphereCenters(ready, &ws);
  double reach = -1e9;
  for (int k = 0; k < centers.cols(); ++k) {
    reach = std::max(reach, centers(0, k) + allowed->spheres()[k].radius);
  }
  near.obstacles.push_back(
      {"post", HalfSpaceShape{Eigen::Vector3d(reach + 0.03, 0, 0), -Eigen::Vector3d::UnitX()}});
  const auto post = *CollisionChecker::Create(panda, near);
  const Contact pc = post->Clearance(ready, &ws);
  ASSERT_NEAR(pc.distance, 0.03, 1e-12);
  const Status m = post->CheckConfiguration(ready, "q0", &ws);
  EXPECT_THAT(m, IsErrorWithField(StatusCode::kFailedPrecondition, "q0"));
  EXPECT_THAT(m.message(), HasSubstr("violates the margin"));
  EXPECT_THAT(m.message(), HasSubstr("obstacle 'post'"));
  std::cout << "[ message  ] " << m.ToString() << std::endl;
}

// ---------------------------------------------------------------------------------------------
// The example scene.

TEST(ExampleScene, PandaShelfLoadsAndIsAGoodTest) {
  const Scene scene = testing::PandaShelfScene();
  ASSERT_THAT(scene.Validate(), IsOk());
  // Layout: the table (half-space z = 0, the base allowed on it), a shelf of 10 boxes in front
  // of the robot and a free-standing crate.
  ASSERT_EQ(scene.obstacles.size(), 12u);
  EXPECT_EQ(scene.obstacles[0].id, "table");
  EXPECT_TRUE(std::holds_alternative<HalfSpaceShape>(scene.obstacles[0].shape));
  int boxes = 0;
  for (const Obstacle& o : scene.obstacles) boxes += std::holds_alternative<BoxShape>(o.shape);
  EXPECT_EQ(boxes, 11);
  EXPECT_EQ(scene.margin, 0.01);
  const auto panda = *BuiltinSpatialArm("panda");
  const auto checker = *CollisionChecker::Create(panda, scene);
  // Plenty of configurations are free, and plenty of straight lines between free ones are not.
  std::mt19937_64 rng = SeededRng(301);
  CollisionWorkspace ws;
  std::vector<Eigen::VectorXd> free;
  const int samples = 600;
  for (int i = 0; i < samples; ++i) {
    const Eigen::VectorXd q = RandomInLimits(rng, *panda);
    if (checker->Clearance(q, &ws).distance >= scene.margin) free.push_back(q);
  }
  int blocked = 0, lines = 0;
  for (size_t i = 0; i + 1 < free.size() && lines < 150; i += 2, ++lines) {
    for (int k = 1; k < 100; ++k) {
      const Eigen::VectorXd q = free[i] + (free[i + 1] - free[i]) * (k / 100.0);
      if (checker->Clearance(q, &ws).distance < scene.margin) {
        ++blocked;
        break;
      }
    }
  }
  std::cout << "[ scene    ] " << free.size() << " of " << samples
            << " random configurations free; " << blocked << " of " << lines
            << " straight lines between free pairs blocked" << std::endl;
  EXPECT_GT(free.size(), samples / 5u);
  EXPECT_GT(blocked, lines / 5);
  EXPECT_LT(blocked, lines);
}

}  // namespace
}  // namespace geodesic
