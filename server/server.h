#pragma once
// The gRPC server around GeodesicServiceImpl: listening port, thread cap, message size cap,
// connection age, the standard health service and server reflection. Used by main.cc, by the
// in-process tests and by the benchmark.

#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "geodesic/status.h"
#include "service.h"
#include "service_limits.h"

namespace geodesic::server {

/// The health service name clients probe (besides "" for the whole server).
inline constexpr char kServiceName[] = "geodesic.v1.GeodesicService";

struct ServerOptions {
  /// host:port; port 0 picks a free port (see GeodesicServer::port()).
  std::string listen_address = "127.0.0.1:50051";
  int threads = 16;                      ///< cap on gRPC handler threads, >= 2
  long max_request_bytes = 4L << 20;     ///< larger requests fail with RESOURCE_EXHAUSTED
  long max_connection_age_ms = 0;        ///< 0: unlimited; else GOAWAY after this age
  long max_connection_age_grace_ms = 0;  ///< time granted to in-flight calls after GOAWAY
  ServiceLimits limits;

  /// Names the offending option in flag terms ("threads", "max_nodes"...).
  Status Validate() const;
};

class GeodesicServer {
 public:
  /// Validates the options, binds and starts serving; health reports SERVING.
  static StatusOr<std::unique_ptr<GeodesicServer>> Start(const ServerOptions& options);
  ~GeodesicServer();

  /// The bound port (useful with port 0).
  int port() const { return port_; }
  GeodesicServiceImpl& service() { return service_; }
  /// A channel to this server that bypasses the network.
  std::shared_ptr<grpc::Channel> InProcessChannel();

  /// Reports NOT_SERVING, stops accepting calls, lets in-flight calls finish for up to `grace`,
  /// then cancels the rest (their solves stop at the next step or iteration) and returns.
  /// Idempotent.
  void Shutdown(std::chrono::milliseconds grace);

 private:
  explicit GeodesicServer(const ServiceLimits& limits) : service_(limits) {}

  GeodesicServiceImpl service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  bool shut_down_ = false;
};

}  // namespace geodesic::server
