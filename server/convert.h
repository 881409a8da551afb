#pragma once
// The one place where proto types meet core types: requests -> core problems and settings (with
// the checks that only make sense at the API boundary: presence, enums, this server's caps), core
// results -> responses, and core Status -> grpc::Status with a google.rpc.BadRequest. Core names
// its fields as the proto does, so no field is renamed here. No numerics here.

#include <string>
#include <vector>

#include <grpcpp/support/status.h>

#include "geodesic/robot.h"
#include "geodesic/shooting.h"
#include "geodesic/status.h"
#include "geodesic/two_point.h"
#include "geodesic/urdf_cache.h"
#include "geodesic/v1/geodesic.pb.h"
#include "service_limits.h"

namespace geodesic::server {

namespace v1 = ::geodesic::v1;

/// A resolved robot and metric of one request.
struct Model {
  RobotPtr robot;
  MetricPtr metric;
  std::string robot_label;  ///< builtin name or "planar(n)", for logs
};

/// Robot + metric from a request; URDF robots through `urdf_cache`. Errors name "robot...",
/// "metric...".
StatusOr<Model> ModelFromProto(const v1::Robot& robot, const v1::Metric& metric,
                               const ServiceLimits& limits, UrdfCache* urdf_cache);

VectorXd VectorFromProto(const google::protobuf::RepeatedField<double>& values);

/// Samples per streamed message: 0 -> default; otherwise 1..max_batch_size.
StatusOr<int> BatchSizeFromProto(int requested, const ServiceLimits& limits);

/// A Shoot request in core's terms.
struct ShootInput {
  ShootingProblem problem;
  ShootingSettings settings;
};
StatusOr<ShootInput> ShootFromProto(const v1::ShootRequest& request, const ServiceLimits& limits);

/// A SolveTwoPoint request in core's terms. Limits default to the robot's.
struct TwoPointInput {
  TwoPointProblem problem;
  TwoPointSettings settings;
};
StatusOr<TwoPointInput> TwoPointFromProto(const v1::SolveTwoPointRequest& request,
                                          const Robot& robot, const ServiceLimits& limits);

void SampleToProto(const Sample& sample, v1::Sample* out);
void MatrixToProto(const MatrixXd& m, v1::Matrix* out);
void PointToProto(const Eigen::Vector3d& p, v1::Point3* out);
void RobotInfoToProto(const Robot& robot, const std::string& description, v1::RobotInfo* out);
/// The robot's joints (names, types, limits) and, for URDF arms, its links and locked joints.
void ChainInfoToProto(const Robot& robot, v1::ChainInfo* out);

/// Summary fields from core's result (timings of the server part are filled by the caller).
void ShootSummaryToProto(const ShootingResult& result, v1::ShootSummary* out);
void TwoPointSummaryToProto(const TwoPointResult& result, v1::TwoPointSummary* out);

/// Core code -> gRPC code, one to one.
grpc::StatusCode GrpcCode(StatusCode code);

/// Core error -> gRPC status. A named field becomes a google.rpc.BadRequest field violation in
/// the status details (serialized google.rpc.Status).
grpc::Status ToGrpcStatus(const Status& status);

}  // namespace geodesic::server
