#pragma once
// The joint-interpolation baseline's end-effector path (paper Fig. 3b) for a shooting query,
// whose summary carries no baseline: the configurations q0 + s (q1 - q0) are interpolated here
// and their end-effector positions asked from the server (EvaluateMetric), so the client needs no
// forward kinematics of its own and works for any robot the server knows.

#include <array>
#include <string>
#include <vector>

#include "cli_options.h"
#include "geodesic/v1/geodesic.grpc.pb.h"

namespace geodesic::cli {

/// Fills *ee with `samples` end-effector positions along the joint interpolation q0 -> q1.
/// Returns false with *error when a call fails.
bool BaselineEndEffectorPath(geodesic::v1::GeodesicService::Stub& stub,
                             const ConnectionOptions& connection, const geodesic::v1::Robot& robot,
                             const geodesic::v1::Metric& metric, const std::vector<double>& q0,
                             const std::vector<double>& q1, int samples,
                             std::vector<std::array<double, 3>>* ee, std::string* error);

}  // namespace geodesic::cli
