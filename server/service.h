#pragma once
// GeodesicService: the RPC handlers. Each validates and converts its request (convert.h), calls
// core, and streams the answer back. Shoot and SolveTwoPoint hold one of a fixed number of solve
// slots while they run; a call that finds none free gets RESOURCE_EXHAUSTED at once.

#include <atomic>

#include <grpcpp/grpcpp.h>

#include "geodesic/v1/geodesic.grpc.pb.h"
#include "service_limits.h"

namespace geodesic::server {
namespace v1 = ::geodesic::v1;
}  // namespace geodesic::server

namespace geodesic::server {

class GeodesicServiceImpl final : public ::geodesic::v1::GeodesicService::Service {
 public:
  explicit GeodesicServiceImpl(ServiceLimits limits) : limits_(limits) {}

  grpc::Status Shoot(grpc::ServerContext* context, const v1::ShootRequest* request,
                     grpc::ServerWriter<v1::ShootResponse>* writer) override;
  grpc::Status SolveTwoPoint(grpc::ServerContext* context, const v1::SolveTwoPointRequest* request,
                             grpc::ServerWriter<v1::SolveTwoPointResponse>* writer) override;
  grpc::Status EvaluateMetric(grpc::ServerContext* context,
                              const v1::EvaluateMetricRequest* request,
                              v1::EvaluateMetricResponse* response) override;
  grpc::Status ListRobots(grpc::ServerContext* context, const v1::ListRobotsRequest* request,
                          v1::ListRobotsResponse* response) override;

  const ServiceLimits& limits() const { return limits_; }
  /// Solves running now (Shoot + SolveTwoPoint).
  int solves_in_flight() const { return in_flight_.load(); }
  /// Requests answered since start, by any RPC.
  long requests_served() const { return served_.load(); }

 private:
  class SolveSlot;

  ServiceLimits limits_;
  std::atomic<int> in_flight_{0};
  std::atomic<long> served_{0};
};

}  // namespace geodesic::server
