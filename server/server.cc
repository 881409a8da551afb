#include "server.h"

#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>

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

namespace {
// How long a solve stopped at the grace has to write its shutdown status before gRPC cancels
// the call: one Ipopt iteration of a large request (N = 20 000 on 3 joints) can take longer than
// 250 ms. The process still exits within grace + 1 s (main.cc).
constexpr auto kCancelAfterStop = std::chrono::milliseconds(500);
}  // namespace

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
  if (max_urdf_bytes < 1) return InvalidArgumentError("max_urdf_bytes", "must be >= 1");
  // urdfdom recurses once per tree level (~75 bytes of stack each) and parses 1e5 links in
  // seconds: 1e4 is the most a handler thread should take.
  if (max_urdf_links < 1 || max_urdf_links > 10'000) {
    return InvalidArgumentError("max_urdf_links", "must be in [1, 10000]");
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
  if (max_solves_per_peer < 0) return InvalidArgumentError("max_solves_per_peer", "must be >= 0");
  if (max_stream_output_bytes < 64 * 1024) {
    return InvalidArgumentError("max_stream_output_bytes", "must be >= 65536");
  }
  if (max_pending_output_bytes < max_stream_output_bytes) {
    return InvalidArgumentError(
        "max_pending_output_bytes",
        fmt::format("must be >= max_stream_output_bytes ({})", max_stream_output_bytes));
  }
  if (!(write_timeout_seconds >= 0.01 && write_timeout_seconds <= 86400)) {
    return InvalidArgumentError("write_timeout_seconds", "must be in [0.01, 86400]");
  }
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
  if (max_memory_bytes < (16L << 20)) {
    return InvalidArgumentError("max_memory_bytes", "must be >= 16 MiB (16777216)");
  }
  if (keepalive_time_ms < 1000 || keepalive_time_ms > INT32_MAX) {
    return InvalidArgumentError("keepalive_time_ms", "must be in [1000, 2147483647]");
  }
  if (keepalive_timeout_ms < 100 || keepalive_timeout_ms > INT32_MAX) {
    return InvalidArgumentError("keepalive_timeout_ms", "must be in [100, 2147483647]");
  }
  if (keepalive_min_client_interval_ms < 0 || keepalive_min_client_interval_ms > INT32_MAX) {
    return InvalidArgumentError("keepalive_min_client_interval_ms", "must be in [0, 2147483647]");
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

  StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials =
      MakeServerCredentials(options.tls);
  if (!credentials.ok()) return credentials.status();
  std::shared_ptr<TokenAuthenticator> authenticator;
  if (!options.auth_token_file.empty()) {
    StatusOr<std::shared_ptr<TokenAuthenticator>> a =
        TokenAuthenticator::FromFile(options.auth_token_file);
    if (!a.ok()) return a.status();
    authenticator = std::move(*a);
  }

  std::unique_ptr<GeodesicServer> server(new GeodesicServer(options.limits));
  server->service_.set_authenticator(authenticator);
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen_address, *credentials, &server->port_);
  if (authenticator != nullptr) {
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> creators;
    creators.push_back(MakeAuthInterceptorFactory(authenticator));
    builder.experimental().SetInterceptorCreators(std::move(creators));
  }
  builder.RegisterService(&server->service_);
  // Without this, gRPC sets SO_REUSEPORT and a second server would silently share the port.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  grpc::ResourceQuota quota("geodesic_server");
  quota.SetMaxThreads(options.threads);
  quota.Resize(static_cast<size_t>(options.max_memory_bytes));
  builder.SetResourceQuota(quota);
  // Keepalive: ping every connection after keepalive_time of silence, calls or not, without
  // limit on pings while data waits (a dead peer's stream has data waiting and sends none), and
  // drop it when a ping goes unanswered. Enforcement: clients may not ping more often than the
  // minimum interval.
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS,
                             static_cast<int>(options.keepalive_time_ms));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS,
                             static_cast<int>(options.keepalive_timeout_ms));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS,
                             static_cast<int>(options.keepalive_min_client_interval_ms));
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PING_STRIKES, 2);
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
  // At the grace gRPC cancels every call, but a solve sees that only at its next poll of
  // IsCancelled, and Shutdown waits for every handler: stop the solves through their tokens at
  // the same moment (and refuse new ones).
  const auto deadline = std::chrono::steady_clock::now() + grace;
  std::mutex mutex;
  std::condition_variable done_cv;
  bool done = false;
  std::thread stopper([&] {
    std::unique_lock<std::mutex> lock(mutex);
    if (!done_cv.wait_until(lock, deadline, [&] { return done; })) service_.StopAllSolves();
  });
  // gRPC's own cancellation of every call comes a moment later, so that the solves' clients get
  // the shutdown status rather than gRPC's generic "Cancelling all calls".
  server_->Shutdown(std::chrono::system_clock::now() + grace + kCancelAfterStop);
  server_->Wait();
  {
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
  }
  done_cv.notify_all();
  stopper.join();
}

}  // namespace geodesic::server
