#include "auth.h"

#include <sys/stat.h>

#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <grpc/grpc.h>

#include "logging.h"

namespace geodesic::server {
namespace {

constexpr char kUnauthenticated[] =
    "missing or invalid credentials: this server needs the metadata \"authorization: Bearer "
    "<token>\"";

StatusOr<std::string> ReadFile(const std::string& path, const std::string& field) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return InvalidArgumentError(field, fmt::format("cannot read \"{}\"", path));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Trim(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const size_t last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

long long ModificationTimeNs(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return -1;
  return static_cast<long long>(st.st_mtim.tv_sec) * 1'000'000'000LL + st.st_mtim.tv_nsec;
}

class AuthInterceptor final : public grpc::experimental::Interceptor {
 public:
  AuthInterceptor(grpc::experimental::ServerRpcInfo* info, TokenAuthenticator* authenticator)
      : info_(info), authenticator_(authenticator) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::POST_RECV_INITIAL_METADATA) &&
        !IsExemptFromAuth(info_->method()) &&
        !authenticator_->Allows(*methods->GetRecvInitialMetadata())) {
      grpc_call_cancel_with_status(info_->server_context()->c_call(), GRPC_STATUS_UNAUTHENTICATED,
                                   kUnauthenticated, nullptr);
    }
    methods->Proceed();
  }

 private:
  grpc::experimental::ServerRpcInfo* info_;
  TokenAuthenticator* authenticator_;
};

class AuthInterceptorFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit AuthInterceptorFactory(std::shared_ptr<TokenAuthenticator> authenticator)
      : authenticator_(std::move(authenticator)) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    return new AuthInterceptor(info, authenticator_.get());
  }

 private:
  std::shared_ptr<TokenAuthenticator> authenticator_;
};

}  // namespace

StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(const TlsFiles& tls) {
  if (tls.cert.empty() && tls.key.empty()) {
    if (!tls.client_ca.empty()) {
      return InvalidArgumentError("tls_client_ca", "needs --tls-cert and --tls-key");
    }
    return grpc::InsecureServerCredentials();
  }
  if (tls.cert.empty()) return InvalidArgumentError("tls_cert", "is required with --tls-key");
  if (tls.key.empty()) return InvalidArgumentError("tls_key", "is required with --tls-cert");
  StatusOr<std::string> cert = ReadFile(tls.cert, "tls_cert");
  if (!cert.ok()) return cert.status();
  StatusOr<std::string> key = ReadFile(tls.key, "tls_key");
  if (!key.ok()) return key.status();
  grpc::SslServerCredentialsOptions options(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  if (!tls.client_ca.empty()) {
    StatusOr<std::string> ca = ReadFile(tls.client_ca, "tls_client_ca");
    if (!ca.ok()) return ca.status();
    options.pem_root_certs = *ca;
    options.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  options.pem_key_cert_pairs.push_back({*key, *cert});
  return grpc::SslServerCredentials(options);
}

bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  // Every byte of the longer string is looked at, whatever matched before.
  const size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

StatusOr<std::shared_ptr<TokenAuthenticator>> TokenAuthenticator::FromFile(
    const std::string& path) {
  std::shared_ptr<TokenAuthenticator> auth(new TokenAuthenticator(path));
  GEODESIC_RETURN_IF_ERROR(auth->Load());
  return auth;
}

Status TokenAuthenticator::Load() {
  const long long mtime = ModificationTimeNs(path_);
  StatusOr<std::string> text = ReadFile(path_, "auth_token_file");
  if (!text.ok()) return text.status();
  std::string token = Trim(*text);
  if (token.empty()) {
    return InvalidArgumentError("auth_token_file", fmt::format("\"{}\" holds no token", path_));
  }
  token_ = std::move(token);
  mtime_ns_ = mtime;
  return OkStatus();
}

std::string TokenAuthenticator::CurrentToken() {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (now >= next_check_) {
    next_check_ = now + std::chrono::seconds(1);
    if (ModificationTimeNs(path_) != mtime_ns_) {
      const Status s = Load();
      LogEvent(s.ok() ? spdlog::level::info : spdlog::level::err, "auth_token_reloaded",
               {{"file", path_},
                {"ok", std::string(s.ok() ? "true" : "false")},
                {"error", s.ok() ? std::string() : s.ToString()}});
    }
  }
  return token_;
}

bool TokenAuthenticator::Allows(std::string_view authorization) {
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization.size() <= kBearer.size() || authorization.substr(0, 7) != kBearer) {
    return false;
  }
  return ConstantTimeEquals(authorization.substr(kBearer.size()), CurrentToken());
}

bool TokenAuthenticator::Allows(const std::multimap<grpc::string_ref, grpc::string_ref>& metadata) {
  const auto it = metadata.find("authorization");
  if (it == metadata.end()) return false;
  return Allows(std::string_view(it->second.data(), it->second.size()));
}

bool IsExemptFromAuth(std::string_view method) {
  return method.starts_with("/grpc.health.v1.Health/");
}

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeAuthInterceptorFactory(
    std::shared_ptr<TokenAuthenticator> authenticator) {
  return std::make_unique<AuthInterceptorFactory>(std::move(authenticator));
}

grpc::Status Unauthenticated() {
  return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, kUnauthenticated);
}

}  // namespace geodesic::server
