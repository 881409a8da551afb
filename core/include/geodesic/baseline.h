#pragma once
// The paper's baseline: joint-space linear interpolation q(s) = q0 + s (q1 - q0), s in [0, 1].
// Its length and energy under a metric are what a geodesic is compared against (paper Fig. 3b).

#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"
#include "geodesic/status.h"

namespace geodesic {

struct BaselineResult {
  double length = 0.0;  ///< ∫₀¹ √(q'ᵀ g q') ds
  double energy = 0.0;  ///< ½ ∫₀¹ q'ᵀ g q' ds (>= length²/2, equality iff constant speed)
  std::vector<VectorXd> path;            ///< samples of q at s_i = i/(samples-1)
  std::vector<Eigen::Vector3d> ee_path;  ///< end-effector positions (when the metric has a robot)
  double quadrature_error = 0.0;  ///< |length(segments) − length(segments/2)|, an upper estimate
};

/// Evaluates the joint-interpolation baseline with composite Gauss–Legendre quadrature
/// (`segments` panels of 5 points; exact to ~1e-12 for smooth metrics). `samples` >= 2 points
/// of the path are returned, with their end-effector positions when metric.robot() is set. g
/// only needs to be positive semidefinite.
/// Errors: kInvalidArgument for bad q0/q1 ("q0[1]: is NaN"), samples outside
/// [2, Sampling::kMaxSamples] or segments outside [1, 1e6]; kFailedPrecondition ("q1") when the
/// metric is non-finite along the path or the quadrature does not converge (relative error
/// > 1e-6, e.g. a singular point on the path).
StatusOr<BaselineResult> JointInterpolationBaseline(const Metric& metric, const VectorRef& q0,
                                                    const VectorRef& q1, int samples = 101,
                                                    int segments = 64);

}  // namespace geodesic
