// The built-in robots: the paper's planar arms and the real arms embedded from core/robots/.

#include <string>

#include "geodesic/planar_arm.h"
#include "geodesic/robots.h"
#include "geodesic/spatial_arm.h"

namespace geodesic {

namespace {

// One line per real arm (core/robots/SOURCES.md has the full provenance and licences).
const char* SpatialDescription(const std::string& name) {
  if (name == "ur5e") {
    return "Universal Robots UR5e, 6 revolute joints, end effector tool0 (Universal_Robots_ROS2_"
           "Description 2.4.5; UR's published masses and centres of mass, cylinder-approximated "
           "inertia tensors)";
  }
  if (name == "ur5") {
    return "Universal Robots UR5 (CB series), 6 revolute joints, end effector tool0 "
           "(example-robot-data; the old ROS-Industrial cylinder inertias, whose wrist inertias "
           "are implausibly large: a stress case, prefer ur5e)";
  }
  if (name == "panda") {
    return "Franka Emika Panda with the Franka Hand, 7 revolute joints, end effector "
           "panda_hand_tcp; fingers fixed closed and counted in M (example-robot-data)";
  }
  if (name == "iiwa14") {
    return "KUKA LBR iiwa 14 R820, 7 revolute joints, end effector iiwa_link_ee (Drake's "
           "drake_models; Drake's masses and inertias, reflected rotor inertia not included: "
           "give it as metric.armature)";
  }
  return "real arm";
}

}  // namespace

const std::vector<BuiltinRobot>& BuiltinRobots() {
  static const auto* const kRobots = [] {
    auto* robots = new std::vector<BuiltinRobot>{
        {PaperPlanar2R(),
         "planar 2R arm of the paper: unit link lengths, unit point masses at the link tips, "
         "relative joint angles, unbounded revolute joints"},
        {PaperPlanar3R(),
         "planar 3R arm of the paper: unit link lengths, unit point masses at the link tips, "
         "relative joint angles, unbounded revolute joints"},
    };
    for (const std::string& name : BuiltinSpatialArmNames()) {
      // The embedded URDFs are tested (tests/core/test_urdf.cc): a failure is a bug, and the
      // arm is then missing from the list rather than taking the process down.
      StatusOr<std::shared_ptr<const SpatialArm>> arm = BuiltinSpatialArm(name);
      if (arm.ok()) robots->push_back({*arm, SpatialDescription(name)});
    }
    return robots;
  }();
  return *kRobots;
}

StatusOr<RobotPtr> FindBuiltinRobot(const std::string& name) {
  std::string known;
  for (const BuiltinRobot& entry : BuiltinRobots()) {
    if (entry.robot->name() == name) return entry.robot;
    known += (known.empty() ? "" : ", ") + entry.robot->name();
  }
  return InvalidArgumentError("builtin_name",
                              "unknown robot \"" + name + "\"; built-in robots: " + known);
}

}  // namespace geodesic
