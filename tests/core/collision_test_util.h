#pragma once
// Helpers of the collision tests.

#include <random>

#include <Eigen/Core>

#include "geodesic/robot.h"

namespace geodesic::testing {

/// A configuration uniform within the robot's joint limits (which must be finite).
inline Eigen::VectorXd RandomInLimits(std::mt19937_64& rng, const Robot& robot) {
  Eigen::VectorXd q(robot.dof());
  for (int j = 0; j < robot.dof(); ++j) {
    q[j] = std::uniform_real_distribution<double>(robot.joints()[j].lower,
                                                  robot.joints()[j].upper)(rng);
  }
  return q;
}

}  // namespace geodesic::testing
