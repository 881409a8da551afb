#include "server.h"

#include <limits>
#include <mutex>

#include <fmt/format.h>
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/resource_quota.h>
#include <spdlog/spdlog.h>

#include "geodesic/planar_arm.h"
#include "geodesic/trajectory.h"
#include "geodesic/two_point.h"
#include "logging.h"

namespace geodesic::server {

Status ServiceLimits::Validate() const {
  if (max_nodes < 2 || max_nodes > TwoPointProblem::kMaxNodes) {
    return InvalidArgumentError("max_nodes", fmt::format("must be in [2, {}], got {}",
                                                         TwoPointProblem::kMaxNodes, max_nodes));
  }
  if (max_samples < 2 || max_samples > Sampling::kMaxSamples) {
    return InvalidArgumentError("max_samples", fmt::format("must be in [2, {}], got {}",
                                                           Sampling::kMaxSamples, max_samples));
  }
  if (max_dof < 1 || max_dof > PlanarArm::kMaxJoints) {
    return InvalidArgumentError(
        "max_dof", fmt::format("must be in [1, {}], got {}", PlanarArm::kMaxJoints, max_dof));
  }
  if (max_vias < 0) return InvalidArgumentError("max_vias", "must be >= 0");
  if (max_batch_size < 1) return InvalidArgumentError("max_batch_size", "must be >= 1");
  if (default_batch_size < 1 || default_batch_size > max_batch_size) {
    return InvalidArgumentError("batch_size", fmt::format("must be in [1, {}], got {}",
                                                          max_batch_size, default_batch_size));
  }
  if (max_concurrent_solves < 1) {
    return InvalidArgumentError("max_concurrent_solves", "must be >= 1");
  }
  if (!(max_solve_seconds > 0)) return InvalidArgumentError("max_solve_seconds", "must be > 0");
  // A batch's items are indexed by int in the executor.
  constexpr long kMaxItems = std::numeric_limits<int>::max();
  if (max_batch_items < 1 || max_batch_items > kMaxItems) {
    return InvalidArgumentError(
        "max_batch_items", fmt::format("must be in [1, {}], got {}", kMaxItems, max_batch_items));
  }
  if (max_batch_configurations < 2) {
    return InvalidArgumentError("max_batch_configurations", "must be >= 2");
  }
  return OkStatus();
}

Status ServerOptions::Validate() const {
  if (listen_address.empty()) return InvalidArgumentError("listen", "is empty");
  if (threads < 2) return InvalidArgumentError("threads", "must be >= 2");
  if (max_request_bytes < 1024) return InvalidArgumentError("max_request_bytes", "must be >= 1024");
  if (max_connection_age_ms < 0)
    return InvalidArgumentError("max_connection_age_ms", "must be >= 0");
  if (max_connection_age_grace_ms < 0) {
    return InvalidArgumentError("max_connection_age_grace_ms", "must be >= 0");
  }
  return limits.Validate();
}

StatusOr<std::unique_ptr<GeodesicServer>> GeodesicServer::Start(const ServerOptions& options) {
  GEODESIC_RETURN_IF_ERROR(options.Validate());
  // Process-wide switches; must precede the first ServerBuilder.
  static std::once_flag once;
  std::call_once(once, [] {
    // spdlog's registry is a lazily built static inside libspdlog; build it here, before any
    // handler thread exists, rather than racing to it from the first two requests.
    spdlog::default_logger();
    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  });

  std::unique_ptr<GeodesicServer> server(new GeodesicServer(options.limits));
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen_address, grpc::InsecureServerCredentials(),
                           &server->port_);
  builder.RegisterService(&server->service_);
  // Without this, gRPC sets SO_REUSEPORT and a second server would silently share the port.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  grpc::ResourceQuota quota("geodesic_server");
  quota.SetMaxThreads(options.threads);
  builder.SetResourceQuota(quota);
  builder.SetMaxReceiveMessageSize(
      static_cast<int>(std::min<long>(options.max_request_bytes, INT32_MAX)));
  if (options.max_connection_age_ms > 0) {
    builder.AddChannelArgument(
        GRPC_ARG_MAX_CONNECTION_AGE_MS,
        static_cast<int>(std::min<long>(options.max_connection_age_ms, INT32_MAX)));
  }
  if (options.max_connection_age_grace_ms > 0) {
    builder.AddChannelArgument(
        GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS,
        static_cast<int>(std::min<long>(options.max_connection_age_grace_ms, INT32_MAX)));
  }
  server->server_ = builder.BuildAndStart();
  if (server->server_ == nullptr || server->port_ == 0) {
    return InvalidArgumentError("listen", fmt::format("cannot listen on \"{}\" (address in use or "
                                                      "invalid?)",
                                                      options.listen_address));
  }
  grpc::HealthCheckServiceInterface* health = server->server_->GetHealthCheckService();
  health->SetServingStatus(true);
  health->SetServingStatus(kServiceName, true);
  return server;
}

GeodesicServer::~GeodesicServer() { Shutdown(std::chrono::milliseconds(0)); }

std::shared_ptr<grpc::Channel> GeodesicServer::InProcessChannel() {
  return server_->InProcessChannel(grpc::ChannelArguments());
}

void GeodesicServer::Shutdown(std::chrono::milliseconds grace) {
  if (shut_down_ || server_ == nullptr) return;
  shut_down_ = true;
  server_->GetHealthCheckService()->SetServingStatus(false);
  server_->Shutdown(std::chrono::system_clock::now() + grace);
  server_->Wait();
}

}  // namespace geodesic::server
