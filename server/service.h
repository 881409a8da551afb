#pragma once
// GeodesicService: the RPC handlers. Every RPC opens the same way (Handle: count, one log line,
// robot and metric); the solves go on the same way too (HandleSolve: convert the request
// (convert.h), let core validate it, take one of a fixed number of solve slots, stop on
// cancellation or deadline), then call core and stream the answer back. A solve that finds no
// free slot gets RESOURCE_EXHAUSTED at once.

#include <atomic>
#include <memory>
#include <mutex>
#include <set>
#include <string_view>

#include <grpcpp/grpcpp.h>

#include "auth.h"
#include "geodesic/stop.h"
#include "geodesic/urdf_cache.h"
#include "geodesic/v1/geodesic.grpc.pb.h"
#include "peer_limits.h"
#include "service_limits.h"
#include "slot_lender.h"
#include "write_guard.h"

namespace geodesic::server {
namespace v1 = ::geodesic::v1;
}  // namespace geodesic::server

namespace geodesic::server {

class GeodesicServiceImpl final : public ::geodesic::v1::GeodesicService::Service {
 public:
  explicit GeodesicServiceImpl(ServiceLimits limits);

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
  /// Answer bytes reserved by streams not yet written (computing or waiting on their reader).
  std::int64_t output_bytes_pending() const { return output_budget_.used(); }
  /// Solve streams that are open (computing or writing), any peer.
  int streams_open() const { return streams_open_.load(); }
  /// Streams ended by the write deadline since start.
  long write_deadlines_expired() const { return watchdog_->expired(); }

  /// Shutdown: stops every solve in flight through its stop token (each ends within one
  /// integrator step or solver iteration with UNAVAILABLE), and refuses new solves with
  /// UNAVAILABLE. Thread-safe; idempotent.
  void StopAllSolves();

  /// Calls need this bearer token (null: none needed). Set before the server starts.
  void set_authenticator(std::shared_ptr<TokenAuthenticator> auth) { auth_ = std::move(auth); }
  /// Batch items whose solve was started since start (a stopped batch starts no more).
  long batch_items_started() const { return batch_items_started_.load(); }
  /// Lends idle solve slots to the starts of a search and the items of a batch.
  const SlotLender& lender() const { return lender_; }

 private:
  class SolveSlot;
  struct Call;
  struct StopPolicy;
  struct Stream;

  /// The opening of every RPC: counts it, keeps its log line, resolves robot and metric, then
  /// runs body(Call&) -> grpc::Status and logs how it ended.
  template <typename Body>
  grpc::Status Handle(std::string_view rpc, grpc::ServerContext* context, const v1::Robot& robot,
                      const v1::Metric& metric, Body&& body);
  /// Handle() for a solve: prepare(Call&, int64_t* answer_bytes) converts and validates the
  /// request into a core solver (StatusOr) and bounds its answer's size; then the client's share
  /// (PeerLimits), the answer's bytes (OutputBudget), a solve slot and the stop policy are taken
  /// and run(Call&, solver, Stream&) solves, releases the slot and streams under the write
  /// deadline.
  template <typename Prepare, typename Run>
  grpc::Status HandleSolve(std::string_view rpc, grpc::ServerContext* context,
                           const v1::Robot& robot, const v1::Metric& metric, Prepare&& prepare,
                           Run&& run);

  ServiceLimits limits_;
  /// Parsed URDF robots of recent requests (a planner sends the same URDF every time).
  UrdfCache urdf_cache_{32, 64u << 20};
  std::atomic<int> in_flight_{0};
  std::atomic<long> served_{0};
  std::atomic<int> streams_open_{0};
  OutputBudget output_budget_;
  PeerLimits peer_limits_;
  std::unique_ptr<WriteWatchdog> watchdog_;
  // The stop tokens of the solves in flight, for StopAllSolves.
  std::mutex stops_mutex_;
  std::set<StopPolicy*> stops_;
  bool stopping_ = false;
  std::shared_ptr<TokenAuthenticator> auth_;
  std::atomic<long> batch_items_started_{0};
  SlotLender lender_;  // after in_flight_, which it reads
};

}  // namespace geodesic::server
