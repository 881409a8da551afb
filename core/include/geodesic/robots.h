#pragma once
// The built-in robots, by name.

#include <string>
#include <vector>

#include "geodesic/robot.h"
#include "geodesic/status.h"

namespace geodesic {

struct BuiltinRobot {
  RobotPtr robot;
  std::string description;  ///< one line: what the model is and where it comes from
};

/// Every built-in robot, in a stable order (the paper's planar arms first).
const std::vector<BuiltinRobot>& BuiltinRobots();

/// The built-in robot called `name`. kInvalidArgument naming "builtin_name" (relative to the
/// request's robot) with the known names when there is none.
StatusOr<RobotPtr> FindBuiltinRobot(const std::string& name);

}  // namespace geodesic
