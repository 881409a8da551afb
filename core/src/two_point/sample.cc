// Time sampling of a two-point solution: its geometric path under the problem's time law.

#include "geodesic/two_point.h"

namespace geodesic {

StatusOr<GeometricPathPtr> TwoPointPath(const Metric& metric, const TwoPointResult& result,
                                        const VectorRef& q0, const StopSignal* stop) {
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q0, "q0"));
  if (result.nodes.size() < 2) {
    return InvalidArgumentError("result.nodes", "the result holds no solution nodes");
  }
  if (result.polish_succeeded) return MakeGeodesicPath(metric, q0, result.v0, stop);
  return MakeNodePath(result.nodes);
}

StatusOr<TimedPath> SampleTwoPoint(const Metric& metric, const TwoPointResult& result,
                                   const VectorRef& q0, const TimeScaling& scaling,
                                   const Sampling& sampling, const StopSignal* stop) {
  GEODESIC_RETURN_IF_ERROR(scaling.Validate());
  StatusOr<GeometricPathPtr> path = TwoPointPath(metric, result, q0, stop);
  if (!path.ok()) return path.status();
  return SampleTimeLaw(metric, *path, result.length, scaling, sampling, stop);
}

}  // namespace geodesic
