#pragma once
// GeodesicService: the RPC handlers. Every RPC opens the same way (Handle: count, one log line,
// robot and metric); the solves go on the same way too (HandleSolve: convert the request
// (convert.h), let core validate it, take one of a fixed number of solve slots, stop on
// cancellation or deadline), then call core and stream the answer back. A solve that finds no
// free slot gets RESOURCE_EXHAUSTED at once.

#include <atomic>
#include <string_view>

#include <grpcpp/grpcpp.h>

#include "geodesic/v1/geodesic.grpc.pb.h"
#include "service_limits.h"
#include "slot_lender.h"

namespace geodesic::server {
namespace v1 = ::geodesic::v1;
}  // namespace geodesic::server

namespace geodesic::server {

class GeodesicServiceImpl final : public ::geodesic::v1::GeodesicService::Service {
 public:
  explicit GeodesicServiceImpl(ServiceLimits limits)
      : limits_(limits), lender_(&in_flight_, limits.max_concurrent_solves) {}

  grpc::Status Shoot(grpc::ServerContext* context, const v1::ShootRequest* request,
                     grpc::ServerWriter<v1::ShootResponse>* writer) override;
  grpc::Status SolveTwoPoint(grpc::ServerContext* context, const v1::SolveTwoPointRequest* request,
                             grpc::ServerWriter<v1::SolveTwoPointResponse>* writer) override;
  grpc::Status SolveTwoPointBatch(
      grpc::ServerContext* context, const v1::SolveTwoPointBatchRequest* request,
      grpc::ServerWriter<v1::SolveTwoPointBatchResponse>* writer) override;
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
  /// Batch items whose solve was started since start (a stopped batch starts no more).
  long batch_items_started() const { return batch_items_started_.load(); }
  /// Lends idle solve slots to the starts of a search and the items of a batch.
  const SlotLender& lender() const { return lender_; }

 private:
  class SolveSlot;
  struct Call;
  struct StopPolicy;

  /// The opening of every RPC: counts it, keeps its log line, resolves robot and metric, then
  /// runs body(Call&) -> grpc::Status and logs how it ended.
  template <typename Body>
  grpc::Status Handle(std::string_view rpc, grpc::ServerContext* context, const v1::Robot& robot,
                      const v1::Metric& metric, Body&& body);
  /// Handle() for a solve: prepare(Call&) converts and validates the request into a core solver
  /// (StatusOr), then a solve slot and the stop policy are taken and run(Call&, solver,
  /// StopPolicy&) solves and streams.
  template <typename Prepare, typename Run>
  grpc::Status HandleSolve(std::string_view rpc, grpc::ServerContext* context,
                           const v1::Robot& robot, const v1::Metric& metric, Prepare&& prepare,
                           Run&& run);

  ServiceLimits limits_;
  std::atomic<int> in_flight_{0};
  std::atomic<long> served_{0};
  std::atomic<long> batch_items_started_{0};
  SlotLender lender_;  // after in_flight_, which it reads
};

}  // namespace geodesic::server
