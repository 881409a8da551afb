// geodesic_server: serves geodesic.v1.GeodesicService. Every flag has an environment variable
// (flags win). SIGTERM/SIGINT: health goes NOT_SERVING, in-flight calls get the grace period,
// then the process exits 0.

#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "logging.h"
#include "server.h"

namespace {

using geodesic::server::LogEvent;
using geodesic::server::LogFormat;

int Run(int argc, char** argv) {
  geodesic::server::ServerOptions options;
  geodesic::server::ServiceLimits& limits = options.limits;
  double grace_seconds = 10.0;
  std::string log_level = "info";
  std::string log_format = "text";

  CLI::App app{
      "geodesic_server: gRPC service geodesic.v1.GeodesicService (geodesics of robot metrics).\n"
      "Every option can also be set by the environment variable shown (the flag wins).\n"
      "Also serves grpc.health.v1.Health and server reflection. SIGTERM/SIGINT: reports\n"
      "NOT_SERVING, lets in-flight calls finish within the grace period, exits 0.",
      "geodesic_server"};
  app.option_defaults()->always_capture_default();
  app.get_formatter()->column_width(44);
  app.add_option("--listen", options.listen_address,
                 "Address to listen on, host:port (0.0.0.0:50051 for all interfaces; port 0 "
                 "picks a free port, logged at start-up)")
      ->envname("GEODESIC_LISTEN");
  app.add_option("--threads", options.threads, "Maximum gRPC handler threads")
      ->envname("GEODESIC_THREADS")
      ->check(CLI::Range(2, 4096));
  app.add_option("--max-concurrent-solves", limits.max_concurrent_solves,
                 "Shoot + SolveTwoPoint calls in flight at once; beyond: RESOURCE_EXHAUSTED")
      ->envname("GEODESIC_MAX_CONCURRENT_SOLVES")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-nodes", limits.max_nodes, "Cap on N (segments) of a two-point request")
      ->envname("GEODESIC_MAX_NODES");
  app.add_option("--max-samples", limits.max_samples, "Cap on samples of one trajectory")
      ->envname("GEODESIC_MAX_SAMPLES");
  app.add_option("--max-dof", limits.max_dof, "Cap on joints of a planar or URDF chain")
      ->envname("GEODESIC_MAX_DOF");
  app.add_option("--max-urdf-bytes", limits.max_urdf_bytes,
                 "Cap on the URDF text of a request, bytes (also mind --max-request-bytes)")
      ->envname("GEODESIC_MAX_URDF_BYTES");
  app.add_option("--max-urdf-links", limits.max_urdf_links,
                 "Cap on the links of a request's URDF (checked before parsing)")
      ->envname("GEODESIC_MAX_URDF_LINKS");
  app.add_option("--max-vias", limits.max_vias, "Cap on via points of a two-point request")
      ->envname("GEODESIC_MAX_VIAS");
  app.add_option("--batch-size", limits.default_batch_size,
                 "Samples per streamed message when the request leaves batch_size at 0")
      ->envname("GEODESIC_BATCH_SIZE");
  app.add_option("--max-batch-items", limits.max_batch_items,
                 "Cap on items (pairs) of one SolveTwoPointBatch request or chunk")
      ->envname("GEODESIC_MAX_BATCH_ITEMS");
  app.add_option("--max-batch-configurations", limits.max_batch_configurations,
                 "Cap on configurations of one SolveTwoPointBatch request")
      ->envname("GEODESIC_MAX_BATCH_CONFIGURATIONS");
  app.add_option("--max-solve-seconds", limits.max_solve_seconds,
                 "Server-side time limit of one solve, seconds (client deadlines may be shorter)")
      ->envname("GEODESIC_MAX_SOLVE_SECONDS");
  app.add_option("--max-solves-per-peer", limits.max_solves_per_peer,
                 "Solve streams one client address (without port) may have open, computing or "
                 "writing; 0: half of --max-concurrent-solves, rounded up; beyond: "
                 "RESOURCE_EXHAUSTED")
      ->envname("GEODESIC_MAX_SOLVES_PER_PEER")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-pending-output-bytes", limits.max_pending_output_bytes,
                 "Bytes of computed answers waiting on their readers, server-wide (each solve "
                 "reserves its answer's upper size before it starts); beyond: RESOURCE_EXHAUSTED")
      ->envname("GEODESIC_MAX_PENDING_OUTPUT_BYTES");
  app.add_option("--max-stream-output-bytes", limits.max_stream_output_bytes,
                 "Largest answer of one stream, estimated encoded bytes; beyond: "
                 "INVALID_ARGUMENT (sampling)")
      ->envname("GEODESIC_MAX_STREAM_OUTPUT_BYTES");
  app.add_option("--write-timeout-seconds", limits.write_timeout_seconds,
                 "A streamed message the client does not take within this ends the stream with "
                 "DEADLINE_EXCEEDED (write deadline), seconds")
      ->envname("GEODESIC_WRITE_TIMEOUT_SECONDS");
  app.add_option("--max-memory-bytes", options.max_memory_bytes,
                 "Memory gRPC may use for connections and messages in transit (ResourceQuota); "
                 "past it idle connections are dropped, then the streams holding the buffers "
                 "are cancelled with RESOURCE_EXHAUSTED")
      ->envname("GEODESIC_MAX_MEMORY_BYTES");
  app.add_option("--keepalive-time-ms", options.keepalive_time_ms,
                 "Ping a connection after this much silence, ms; with --keepalive-timeout-ms, "
                 "a dead peer is dropped within their sum")
      ->envname("GEODESIC_KEEPALIVE_TIME_MS");
  app.add_option("--keepalive-timeout-ms", options.keepalive_timeout_ms,
                 "Drop a connection whose keepalive ping is not answered within this, ms")
      ->envname("GEODESIC_KEEPALIVE_TIMEOUT_MS");
  app.add_option("--keepalive-min-client-interval-ms", options.keepalive_min_client_interval_ms,
                 "Clients may send keepalive pings at most this often, ms; more often: GOAWAY "
                 "(too_many_pings) after two strikes")
      ->envname("GEODESIC_KEEPALIVE_MIN_CLIENT_INTERVAL_MS");
  app.add_option("--tls-cert", options.tls.cert,
                 "PEM certificate chain: serve TLS only (with --tls-key); empty: plaintext")
      ->envname("GEODESIC_TLS_CERT");
  app.add_option("--tls-key", options.tls.key, "PEM private key of --tls-cert")
      ->envname("GEODESIC_TLS_KEY");
  app.add_option("--tls-client-ca", options.tls.client_ca,
                 "PEM CA: require client certificates signed by it (mutual TLS)")
      ->envname("GEODESIC_TLS_CLIENT_CA");
  app.add_option("--auth-token-file", options.auth_token_file,
                 "File holding a bearer token: every RPC but health then needs "
                 "\"authorization: Bearer <token>\", else UNAUTHENTICATED; re-read when the file "
                 "changes (checked at most once a second)")
      ->envname("GEODESIC_AUTH_TOKEN_FILE");
  app.add_option("--max-request-bytes", options.max_request_bytes,
                 "Largest accepted request message, bytes")
      ->envname("GEODESIC_MAX_REQUEST_BYTES");
  app.add_option("--max-connection-age-ms", options.max_connection_age_ms,
                 "Close client connections after this age, ms (0: never), so that long-lived "
                 "clients re-resolve and rebalance across replicas")
      ->envname("GEODESIC_MAX_CONNECTION_AGE_MS");
  app.add_option("--max-connection-age-grace-ms", options.max_connection_age_grace_ms,
                 "Time granted to in-flight calls on an aged connection, ms (0: unlimited)")
      ->envname("GEODESIC_MAX_CONNECTION_AGE_GRACE_MS");
  app.add_option("--shutdown-grace-seconds", grace_seconds,
                 "On SIGTERM/SIGINT, time in-flight calls get before they are cancelled and their "
                 "solves stopped, seconds; the process exits within this + 1 s")
      ->envname("GEODESIC_SHUTDOWN_GRACE_SECONDS")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->envname("GEODESIC_LOG_LEVEL")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--log-format", log_format,
                 "text (event k=v ...) or json (one object per line); one \"request\" event per "
                 "RPC with rpc, peer, robot, dof, nodes, outcome, code, duration_ms")
      ->envname("GEODESIC_LOG_FORMAT")
      ->check(CLI::IsMember({"text", "json"}));
  CLI11_PARSE(app, argc, argv);

  geodesic::server::ConfigureLogging(spdlog::level::from_str(log_level),
                                     log_format == "json" ? LogFormat::kJson : LogFormat::kText);

  // Block the shutdown signals in every thread (gRPC's threads inherit this mask) and take them
  // synchronously in this thread with sigwait.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = geodesic::server::GeodesicServer::Start(options);
  if (!server.ok()) {
    LogEvent(spdlog::level::critical, "start_failed", {{"error", server.status().ToString()}});
    std::fprintf(stderr, "geodesic_server: %s\n", server.status().ToString().c_str());
    return 1;
  }
  LogEvent(spdlog::level::info, "listening",
           {{"address", options.listen_address},
            {"port", std::int64_t{(*server)->port()}},
            {"threads", std::int64_t{options.threads}},
            {"max_concurrent_solves", std::int64_t{limits.max_concurrent_solves}},
            {"tls", std::string(options.tls.cert.empty()        ? "off"
                                : options.tls.client_ca.empty() ? "on"
                                                                : "mutual")},
            {"auth", std::string(options.auth_token_file.empty() ? "off" : "bearer token")},
            {"max_connection_age_ms", std::int64_t{options.max_connection_age_ms}}});

  int signal_number = 0;
  sigwait(&signals, &signal_number);
  const auto drain_start = std::chrono::steady_clock::now();
  LogEvent(spdlog::level::info, "shutdown_started",
           {{"signal", std::string(signal_number == SIGTERM ? "SIGTERM" : "SIGINT")},
            {"in_flight", std::int64_t{(*server)->service().solves_in_flight()}},
            {"grace_s", grace_seconds}});
  // The drain runs on its own thread so that the process exits within grace + 1 s whatever a
  // handler is doing: a solve stops within one step or iteration of its stop token, and what
  // has not ended 0.9 s after the grace is abandoned.
  const auto grace = std::chrono::milliseconds(static_cast<long>(grace_seconds * 1e3));
  std::mutex drain_mutex;
  std::condition_variable drain_cv;
  bool drained = false;
  std::thread drain([&] {
    (*server)->Shutdown(grace);
    std::lock_guard<std::mutex> lock(drain_mutex);
    drained = true;
    drain_cv.notify_all();
  });
  {
    std::unique_lock<std::mutex> lock(drain_mutex);
    if (!drain_cv.wait_until(lock, drain_start + grace + std::chrono::milliseconds(900),
                             [&] { return drained; })) {
      LogEvent(
          spdlog::level::warn, "shutdown_forced",
          {{"in_flight", std::int64_t{(*server)->service().streams_open()}},
           {"drain_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - drain_start)
                           .count()}});
      spdlog::default_logger()->flush();
      std::_Exit(0);
    }
  }
  drain.join();
  LogEvent(spdlog::level::info, "shutdown_complete",
           {{"drain_s",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - drain_start).count()},
            {"requests_served", std::int64_t{(*server)->service().requests_served()}}});
  // Last resort for what comes after the drain (destructors, gRPC's and Ipopt's global
  // clean-up, seen to take over a second with clients still connected): the process is gone by
  // the hard deadline whatever it is doing.
  std::thread([hard_deadline = drain_start + grace + std::chrono::milliseconds(950),
               json = log_format == "json"] {
    std::this_thread::sleep_until(hard_deadline);
    std::fputs(json ? "{\"level\":\"warning\",\"event\":\"exit_forced\"}\n"
                    : "exit_forced: clean-up after the drain overran the grace\n",
               stderr);
    std::_Exit(0);
  }).detach();
  server->reset();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
