#pragma once
// The gRPC channel of one CLI invocation: target parsing (one address, a comma-separated list,
// or any gRPC target URI such as dns:///name:port), client-side round-robin load balancing, and a
// bounded wait for the server to become reachable.

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include <grpcpp/grpcpp.h>

namespace geodesic::cli {

/// Turns the --server value into a gRPC target:
///  - "host:port" is used as is (gRPC's default dns resolver);
///  - "a:p1,b:p2,..." becomes "ipv4:a:p1,b:p2" (or "ipv6:[a]:p1,..."): one channel over all
///    addresses, balanced round-robin. Host names in a list are resolved once here (getaddrinfo);
///    all entries must resolve to the same address family;
///  - anything with a scheme ("dns:///name:port", "ipv4:...", "unix:...") is passed through.
/// Returns std::nullopt and sets *error for a malformed value ("--server: entry 1 ('x') has no
/// port").
std::optional<std::string> ResolveTarget(const std::string& server, std::string* error);

/// TLS of a channel: PEM files; ca_file empty means plaintext.
struct ChannelSecurity {
  std::string ca_file;    ///< CA of the server certificate
  std::string cert_file;  ///< client certificate (mutual TLS), with key_file
  std::string key_file;
  std::string server_name;  ///< overrides the name checked against the certificate
};

/// A channel to `target` with the round_robin load-balancing policy, and a retry policy that
/// retries UNAVAILABLE up to 3 attempts (every RPC of this service is read-only, so a retry on
/// another replica is safe; this is what lets a multi-server run survive one server going away).
/// nullptr with *error when a TLS file cannot be read or the flags do not go together.
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target,
                                           const ChannelSecurity& security, std::string* error);

/// Waits until the channel is connected or the deadline passes. Returns true when connected.
bool WaitForServer(grpc::Channel& channel, std::chrono::system_clock::time_point deadline);

/// Name of a connectivity state ("TRANSIENT_FAILURE").
const char* ConnectivityStateName(grpc_connectivity_state state);

}  // namespace geodesic::cli
