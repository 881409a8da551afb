#include "channel.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <fstream>
#include <sstream>
#include <vector>

namespace geodesic::cli {
namespace {

bool ReadTextFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream text;
  text << in.rdbuf();
  *out = text.str();
  return true;
}

struct HostPort {
  std::string host, port;
};

std::optional<HostPort> SplitHostPort(const std::string& entry) {
  if (!entry.empty() && entry.front() == '[') {  // [v6]:port
    const size_t close = entry.find(']');
    if (close == std::string::npos || close + 1 >= entry.size() || entry[close + 1] != ':') {
      return std::nullopt;
    }
    return HostPort{entry.substr(1, close - 1), entry.substr(close + 2)};
  }
  const size_t colon = entry.rfind(':');
  if (colon == std::string::npos || colon == 0 || entry.find(':') != colon) return std::nullopt;
  return HostPort{entry.substr(0, colon), entry.substr(colon + 1)};
}

bool IsPort(const std::string& port) {
  if (port.empty() || port.size() > 5) return false;
  for (char c : port) {
    if (c < '0' || c > '9') return false;
  }
  const int p = std::stoi(port);
  return p > 0 && p < 65536;
}

// Resolves a host to one numeric address; *family receives AF_INET or AF_INET6.
std::optional<std::string> Numeric(const std::string& host, int* family) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* result = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &result) != 0 || result == nullptr) {
    return std::nullopt;
  }
  // Prefer IPv4 when a name has both, so that "localhost" in a list matches "127.0.0.1".
  const addrinfo* pick = result;
  for (const addrinfo* a = result; a != nullptr; a = a->ai_next) {
    if (a->ai_family == AF_INET) {
      pick = a;
      break;
    }
  }
  char buf[INET6_ADDRSTRLEN] = {};
  const void* addr = nullptr;
  if (pick->ai_family == AF_INET) {
    addr = &reinterpret_cast<const sockaddr_in*>(pick->ai_addr)->sin_addr;
  } else {
    addr = &reinterpret_cast<const sockaddr_in6*>(pick->ai_addr)->sin6_addr;
  }
  *family = pick->ai_family;
  const bool ok = inet_ntop(pick->ai_family, addr, buf, sizeof(buf)) != nullptr;
  freeaddrinfo(result);
  if (!ok) return std::nullopt;
  return std::string(buf);
}

}  // namespace

std::optional<std::string> ResolveTarget(const std::string& server, std::string* error) {
  if (server.empty()) {
    *error = "--server: is empty (expected host:port, a comma-separated list, or dns:///host:port)";
    return std::nullopt;
  }
  if (server.find(':') != std::string::npos &&
      (server.find("://") != std::string::npos || server.rfind("ipv4:", 0) == 0 ||
       server.rfind("ipv6:", 0) == 0 || server.rfind("unix:", 0) == 0 ||
       server.rfind("dns:", 0) == 0)) {
    return server;
  }
  std::vector<std::string> entries;
  for (size_t start = 0;;) {
    const size_t comma = server.find(',', start);
    entries.push_back(server.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::vector<HostPort> parsed;
  for (size_t i = 0; i < entries.size(); ++i) {
    const std::optional<HostPort> hp = SplitHostPort(entries[i]);
    if (!hp || hp->host.empty() || !IsPort(hp->port)) {
      *error = "--server: entry " + std::to_string(i) + " ('" + entries[i] +
               "') is not host:port with a port in 1..65535";
      return std::nullopt;
    }
    parsed.push_back(*hp);
  }
  if (parsed.size() == 1) return server;

  int common_family = 0;
  std::string addresses;
  for (size_t i = 0; i < parsed.size(); ++i) {
    int family = 0;
    const std::optional<std::string> ip = Numeric(parsed[i].host, &family);
    if (!ip) {
      *error = "--server: entry " + std::to_string(i) + " ('" + entries[i] +
               "'): cannot resolve host '" + parsed[i].host + "'";
      return std::nullopt;
    }
    if (common_family != 0 && family != common_family) {
      *error = "--server: entries mix IPv4 and IPv6 addresses; use one family per list";
      return std::nullopt;
    }
    common_family = family;
    if (!addresses.empty()) addresses += ',';
    addresses +=
        family == AF_INET6 ? "[" + *ip + "]:" + parsed[i].port : *ip + ":" + parsed[i].port;
  }
  return (common_family == AF_INET6 ? "ipv6:" : "ipv4:") + addresses;
}

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target,
                                           const ChannelSecurity& security, std::string* error) {
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  grpc::ChannelArguments args;
  if (!security.ca_file.empty()) {
    grpc::SslCredentialsOptions tls;
    if (!ReadTextFile(security.ca_file, &tls.pem_root_certs)) {
      *error = "--tls-ca: cannot read " + security.ca_file;
      return nullptr;
    }
    if (security.cert_file.empty() != security.key_file.empty()) {
      *error = "--tls-cert and --tls-key go together";
      return nullptr;
    }
    if (!security.cert_file.empty() && (!ReadTextFile(security.cert_file, &tls.pem_cert_chain) ||
                                        !ReadTextFile(security.key_file, &tls.pem_private_key))) {
      *error =
          "--tls-cert/--tls-key: cannot read " + security.cert_file + " or " + security.key_file;
      return nullptr;
    }
    credentials = grpc::SslCredentials(tls);
    if (!security.server_name.empty()) {
      args.SetSslTargetNameOverride(security.server_name);
    }
  } else if (!security.cert_file.empty() || !security.key_file.empty() ||
             !security.server_name.empty()) {
    *error = "--tls-cert, --tls-key and --tls-server-name need --tls-ca";
    return nullptr;
  }
  args.SetLoadBalancingPolicyName("round_robin");
  // Every RPC of the service is read-only, so retrying is safe. CANCELLED is retried as well:
  // a server that is draining (SIGTERM) cancels calls that reached it but were not yet handed to
  // a handler (gRPC's Server::Shutdown), and another replica can answer them. gRPC retries
  // only before any response message arrived, and never a cancel made by this client.
  args.SetServiceConfigJSON(R"({
    "loadBalancingConfig": [{"round_robin": {}}],
    "methodConfig": [{
      "name": [{"service": "geodesic.v1.GeodesicService"}, {"service": "grpc.health.v1.Health"}],
      "retryPolicy": {
        "maxAttempts": 3,
        "initialBackoff": "0.05s",
        "maxBackoff": "0.5s",
        "backoffMultiplier": 2,
        "retryableStatusCodes": ["UNAVAILABLE", "CANCELLED"]
      }
    }]
  })");
  // Large two-point trajectories arrive in many batches; no single message is near 4 MB, but
  // a generous receive cap keeps a big EvaluateMetric of a many-joint robot from failing.
  args.SetMaxReceiveMessageSize(64 * 1024 * 1024);
  return grpc::CreateCustomChannel(target, credentials, args);
}

bool WaitForServer(grpc::Channel& channel, std::chrono::system_clock::time_point deadline) {
  return channel.WaitForConnected(deadline);
}

const char* ConnectivityStateName(grpc_connectivity_state state) {
  switch (state) {
    case GRPC_CHANNEL_IDLE:
      return "IDLE";
    case GRPC_CHANNEL_CONNECTING:
      return "CONNECTING";
    case GRPC_CHANNEL_READY:
      return "READY";
    case GRPC_CHANNEL_TRANSIENT_FAILURE:
      return "TRANSIENT_FAILURE";
    case GRPC_CHANNEL_SHUTDOWN:
      return "SHUTDOWN";
  }
  return "UNKNOWN";
}

}  // namespace geodesic::cli
