#pragma once
// The geometric path of an answer, q(s) for s ∈ [0, 1] with q'(s), q''(s) and q'''(s), as time
// laws (time_law.h, time_optimal.h) need it: they work on this object, never on solver nodes.

#include <vector>

#include "geodesic/metric.h"
#include "geodesic/status.h"
#include "geodesic/stop.h"
#include "geodesic/time_optimal.h"

namespace geodesic {

/// The geodesic from q0 with q'(0) = v0, over s ∈ [0, 1]: integrated with Dormand–Prince at
/// rtol 1e-12 and represented between the accepted steps by the quintic Hermite interpolant of
/// (q, q', q'') at the step ends (q'' = −Γ(q)(q', q') exactly there). The interpolant is C², its
/// error O(h⁶) in q, O(h⁴) in q'' for steps of length h: at rtol 1e-12 both are below the
/// integration error of the answers it represents (a polished two-point geodesic's endpoint
/// residual is 1e-10). The metric is used during construction only.
/// Errors: kInvalidArgument for sizes or non-finite input ("q0", "v0"); kFailedPrecondition
/// ("v0") when the geodesic cannot be integrated over [0, 1] (a singularity of g on the way, a
/// step limit); kCancelled / kDeadlineExceeded when `stop` fires.
StatusOr<GeometricPathPtr> MakeGeodesicPath(const Metric& metric, const VectorRef& q0,
                                            const VectorRef& v0, const StopSignal* stop = nullptr);

/// The C² cubic spline through nodes q_k at s_k = k/N (N = nodes.size() − 1 >= 1), with the end
/// slopes of second-order one-sided differences: the path of a discrete (unpolished or
/// constrained) two-point answer. Errors: kInvalidArgument for fewer than 2 nodes, nodes of
/// different sizes or non-finite entries ("nodes[k]").
StatusOr<GeometricPathPtr> MakeNodePath(const std::vector<VectorXd>& nodes);

}  // namespace geodesic
