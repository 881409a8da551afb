#pragma once
// The one place where proto types meet core types: requests -> core problems and settings (with
// the checks that only make sense at the API boundary: presence, enums, this server's caps), core
// results -> responses, and core Status -> grpc::Status with a google.rpc.BadRequest. Core names
// its fields as the proto does, so no field is renamed here. No numerics here.

#include <string>
#include <utility>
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

/// A SolveTwoPointBatch request in core's terms. Request-level problems (settings, caps, knn,
/// the chunk) are errors of the whole request; a bad configuration or pair is an error of the
/// items that use it (ItemFor).
struct BatchInput {
  TwoPointProblem base;  ///< every item's problem but q0 and q1
  TwoPointSettings settings;
  std::vector<VectorXd> configurations;
  enum class Items { kPairs, kAllPairs, kNearest };
  Items items = Items::kAllPairs;
  std::vector<std::pair<int, int>> pairs;  ///< kPairs
  std::vector<std::vector<int>> nearest;   ///< kNearest: per configuration, knn indices
  std::vector<bool> valid;                 ///< kNearest: the configuration has dof finite entries
  int knn = 0;
  long total = 0;             ///< items in the whole list
  long first = 0, count = 0;  ///< the chunk of this request
  int batch_size = 64;        ///< items per streamed message

  /// Item `index` of the whole list: (i, j), or the error that fails it ("pairs[3].j: ...",
  /// "knn: ...").
  StatusOr<std::pair<int, int>> ItemAt(long index) const;
  /// The item's problem, validated by core, with errors named after the batch request's fields
  /// ("configurations[7].q[1]: is NaN").
  StatusOr<TwoPointSolver> SolverFor(const Metric& metric, int i, int j) const;
};
StatusOr<BatchInput> BatchFromProto(const v1::SolveTwoPointBatchRequest& request,
                                    const Robot& robot, const ServiceLimits& limits);
/// An item's fields from its result.
void BatchItemToProto(const TwoPointResult& result, v1::BatchItem* out);
/// An item's error.
void ItemErrorToProto(const Status& status, v1::ItemError* out);

void SampleToProto(const Sample& sample, v1::Sample* out);
void MatrixToProto(const MatrixXd& m, v1::Matrix* out);
void PointToProto(const Eigen::Vector3d& p, v1::Point3* out);
void RobotInfoToProto(const Robot& robot, const std::string& description, v1::RobotInfo* out);
/// The robot's joints (names, types, limits) and, for URDF arms, its links and locked joints.
void ChainInfoToProto(const Robot& robot, v1::ChainInfo* out);

/// Summary fields from core's result (timings of the server part are filled by the caller).
void ShootSummaryToProto(const ShootingResult& result, v1::ShootSummary* out);
void TwoPointSummaryToProto(const TwoPointResult& result, v1::TwoPointSummary* out);
void SearchReportToProto(const TwoPointSearchReport& report, v1::SearchReport* out);

/// Core code -> gRPC code, one to one.
grpc::StatusCode GrpcCode(StatusCode code);

/// Core error -> gRPC status. A named field becomes a google.rpc.BadRequest field violation in
/// the status details (serialized google.rpc.Status).
grpc::Status ToGrpcStatus(const Status& status);

}  // namespace geodesic::server
