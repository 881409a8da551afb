#pragma once
// The gRPC server around GeodesicServiceImpl: listening port, thread cap, message size cap,
// connection age, the standard health service and server reflection. Used by main.cc, by the
// in-process tests and by the benchmark.

#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "auth.h"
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
  /// Memory gRPC may use for connections and messages in transit (grpc::ResourceQuota::Resize);
  /// past it gRPC drops idle connections first, then cancels the streams holding the buffers
  /// (RESOURCE_EXHAUSTED "Buffers full").
  long max_memory_bytes = 256L << 20;
  /// The server pings each connection after this much silence and drops it when the ping is
  /// not answered within keepalive_timeout_ms: dead peers are gone within the sum.
  long keepalive_time_ms = 30'000;
  long keepalive_timeout_ms = 10'000;
  /// Clients may ping at most this often (keepalive enforcement); more often: GOAWAY after
  /// two strikes (ENHANCE_YOUR_CALM, "too_many_pings").
  long keepalive_min_client_interval_ms = 10'000;
  /// TLS (auth.h); all empty: plaintext.
  TlsFiles tls;
  /// With a file, every RPC but health needs "authorization: Bearer <its content>".
  std::string auth_token_file;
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
  /// then stops every solve still running through its stop token and cancels every call (a
  /// solve ends within one integrator step or solver iteration, a blocked Write at once) and
  /// returns when the last handler has. Idempotent.
  void Shutdown(std::chrono::milliseconds grace);

 private:
  explicit GeodesicServer(const ServiceLimits& limits) : service_(limits) {}

  GeodesicServiceImpl service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  bool shut_down_ = false;
};

}  // namespace geodesic::server
