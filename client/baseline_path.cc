#include "baseline_path.h"

#include "rpc_error.h"

namespace geodesic::cli {

bool BaselineEndEffectorPath(geodesic::v1::GeodesicService::Stub& stub,
                             const ConnectionOptions& connection, const geodesic::v1::Robot& robot,
                             const geodesic::v1::Metric& metric, const std::vector<double>& q0,
                             const std::vector<double>& q1, int samples,
                             std::vector<std::array<double, 3>>* ee, std::string* error) {
  ee->clear();
  geodesic::v1::EvaluateMetricRequest request;
  *request.mutable_robot() = robot;
  *request.mutable_metric() = metric;
  for (int i = 0; i < samples; ++i) {
    const double s = static_cast<double>(i) / (samples - 1);
    request.clear_q();
    for (size_t j = 0; j < q0.size() && j < q1.size(); ++j) {
      request.add_q(q0[j] + s * (q1[j] - q0[j]));
    }
    grpc::ClientContext context;
    PrepareContext(connection, &context);
    geodesic::v1::EvaluateMetricResponse response;
    const grpc::Status status = stub.EvaluateMetric(&context, request, &response);
    if (!status.ok()) {
      *error = std::string("EvaluateMetric: ") + GrpcCodeName(status.error_code()) + ": " +
               status.error_message();
      ee->clear();
      return false;
    }
    ee->push_back(
        {response.end_effector().x(), response.end_effector().y(), response.end_effector().z()});
  }
  return true;
}

}  // namespace geodesic::cli
