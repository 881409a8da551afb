#pragma once
// Transport security and authentication of the server.
//  - TLS: --tls-cert/--tls-key (PEM) serve TLS only; with --tls-client-ca the server also
//    requires and verifies a client certificate signed by that CA (mutual TLS).
//  - Bearer token: with --auth-token-file every RPC except grpc.health.v1.Health needs the
//    metadata "authorization: Bearer <token>", else UNAUTHENTICATED. The token is the file's
//    content without surrounding whitespace; the file is re-read when its modification time
//    changes (checked at most once per second), so a rotated Kubernetes secret takes effect
//    without a restart; a file that becomes unreadable or empty keeps the last good token (and
//    is logged). Tokens are compared in constant time.
// The check runs twice: in an interceptor for every service (reflection included; the call is
// ended with UNAUTHENTICATED before its handler reads the request) and again in the geodesic
// handlers before any work, so that no solve ever runs for an unauthenticated call.

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include <grpcpp/grpcpp.h>
#include <grpcpp/support/server_interceptor.h>

#include "geodesic/status.h"

namespace geodesic::server {

/// PEM files of the server's TLS configuration; all empty: plaintext.
struct TlsFiles {
  std::string cert;       ///< certificate chain
  std::string key;        ///< private key
  std::string client_ca;  ///< CA of client certificates (mutual TLS); empty: none asked
};

/// Server credentials for `tls` (plaintext when cert and key are empty). Errors name
/// "tls_cert", "tls_key" or "tls_client_ca" in flag terms.
StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(const TlsFiles& tls);

/// Equal in time independent of where the strings differ (the length is not secret).
bool ConstantTimeEquals(std::string_view a, std::string_view b);

/// The bearer token of the server, read from a file. Thread-safe.
class TokenAuthenticator {
 public:
  /// Reads the file; errors name "auth_token_file".
  static StatusOr<std::shared_ptr<TokenAuthenticator>> FromFile(const std::string& path);

  /// Whether `authorization` ("Bearer <token>") carries the current token.
  bool Allows(std::string_view authorization);
  /// The same for a call's metadata.
  bool Allows(const std::multimap<grpc::string_ref, grpc::string_ref>& metadata);

 private:
  explicit TokenAuthenticator(std::string path) : path_(std::move(path)) {}
  Status Load();
  std::string CurrentToken();

  const std::string path_;
  std::mutex mutex_;
  std::string token_;
  std::chrono::steady_clock::time_point next_check_{};
  long long mtime_ns_ = 0;
};

/// Health is open; every other method needs the token.
bool IsExemptFromAuth(std::string_view method);

/// The interceptor factory that ends unauthenticated calls with UNAUTHENTICATED.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeAuthInterceptorFactory(
    std::shared_ptr<TokenAuthenticator> authenticator);

/// The UNAUTHENTICATED status the server answers with.
grpc::Status Unauthenticated();

}  // namespace geodesic::server
