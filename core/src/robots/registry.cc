// The built-in robots.

#include <string>

#include "geodesic/planar_arm.h"
#include "geodesic/robots.h"

namespace geodesic {

const std::vector<BuiltinRobot>& BuiltinRobots() {
  static const auto* const kRobots = new std::vector<BuiltinRobot>{
      {PaperPlanar2R(),
       "planar 2R arm of the paper: unit link lengths, unit point masses at the link tips, "
       "relative joint angles, unbounded revolute joints"},
      {PaperPlanar3R(),
       "planar 3R arm of the paper: unit link lengths, unit point masses at the link tips, "
       "relative joint angles, unbounded revolute joints"},
  };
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
