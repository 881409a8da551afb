// BodyKinematics (robot.h).

#include "geodesic/robot.h"

namespace geodesic {

void BodyKinematics::Resize(int bodies, int dof) {
  if (static_cast<int>(rotation.size()) != bodies) rotation.resize(bodies);
  if (position.cols() != bodies) position.resize(3, bodies);
  if (axis.cols() != dof) axis.resize(3, dof);
}

}  // namespace geodesic
