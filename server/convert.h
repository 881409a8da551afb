#pragma once
// The one place where proto types meet core types: request -> core inputs (with the checks that
// only make sense at the API boundary: presence, enums, server caps), core results -> responses,
// and core Status -> grpc::Status with a google.rpc.BadRequest naming the field in proto terms.
// No numerics here.

#include <string>
#include <vector>

#include <grpcpp/support/status.h>

#include "geodesic/robot.h"
#include "geodesic/shooting.h"
#include "geodesic/status.h"
#include "geodesic/two_point.h"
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

/// Robot + metric from a request. Errors name "robot...", "metric...".
StatusOr<Model> ModelFromProto(const v1::Robot& robot, const v1::Metric& metric,
                               const ServiceLimits& limits);

/// The built-in robots, in ListRobots order.
std::vector<std::shared_ptr<const PlanarArm>> BuiltinRobots();

VectorXd VectorFromProto(const google::protobuf::RepeatedField<double>& values);

/// Sampling from a request (unset: 101 samples), checked against the sample cap for span t_final.
StatusOr<Sampling> SamplingFromProto(const v1::Sampling& sampling, double t_final,
                                     const ServiceLimits& limits, const std::string& field);

/// Samples per streamed message: 0 -> default; otherwise 1..max_batch_size.
StatusOr<int> BatchSizeFromProto(int requested, const ServiceLimits& limits);

/// Options of a Shoot request (stop signal left unset).
StatusOr<ShootingOptions> ShootingOptionsFromProto(const v1::ShootRequest& request,
                                                   const ServiceLimits& limits);

/// Options of a SolveTwoPoint request (stop signal left unset). Limits default to the robot's.
StatusOr<TwoPointOptions> TwoPointOptionsFromProto(const v1::SolveTwoPointRequest& request,
                                                   const Robot& robot, const ServiceLimits& limits);

/// Time scaling of a SolveTwoPoint request (unset: 1 s).
TimeScaling TimeScalingFromProto(const v1::TimeScaling& scaling);

/// Rewrites a field path reported by core for a request of `rpc` into the proto path,
/// e.g. for SolveTwoPoint "options.nodes" -> "nodes".
std::string ProtoFieldPath(std::string_view rpc, const std::string& core_field);

void SampleToProto(const Sample& sample, v1::Sample* out);
void MatrixToProto(const MatrixXd& m, v1::Matrix* out);
void PointToProto(const Eigen::Vector3d& p, v1::Point3* out);
void PlanarArmToProto(const PlanarArm& arm, v1::PlanarChain* out);

v1::ShootOutcome ShootOutcomeToProto(ShootingOutcome outcome);
v1::TwoPointOutcome TwoPointOutcomeToProto(TwoPointOutcome outcome);
/// Summary fields from core's result (timings of the server part are filled by the caller).
void ShootSummaryToProto(const ShootingResult& result, v1::ShootSummary* out);
void TwoPointSummaryToProto(const TwoPointResult& result, v1::TwoPointSummary* out);

/// Core code -> gRPC code, one to one.
grpc::StatusCode GrpcCode(StatusCode code);

/// Core error -> gRPC status. A named field becomes a google.rpc.BadRequest field violation in
/// the status details (serialized google.rpc.Status), after ProtoFieldPath(rpc, field).
grpc::Status ToGrpcStatus(std::string_view rpc, const Status& status);

}  // namespace geodesic::server
