// TLS and bearer-token authentication (issue 11): a TLS server refuses plaintext clients; with
// a token file every RPC but health needs "authorization: Bearer <token>" (UNAUTHENTICATED
// otherwise, reflection included); mutual TLS refuses clients without a certificate from its
// CA; a rotated token file takes effect without a restart. Certificates are made at test time.

#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "auth.h"
#include "server_test_util.h"
#include "test_certs.h"

namespace geodesic::server::testing {
namespace {

constexpr char kToken[] = "s3cret-token-0123456789";

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
}

struct SecureServer {
  std::unique_ptr<GeodesicServer> server;
  std::string target;

  SecureServer(const TestCerts& certs, bool mutual, const std::string& token_file) {
    ServerOptions options;
    options.listen_address = "127.0.0.1:0";
    options.tls.cert = certs.Path("server.crt");
    options.tls.key = certs.Path("server.key");
    if (mutual) options.tls.client_ca = certs.Path("ca.crt");
    options.auth_token_file = token_file;
    auto started = GeodesicServer::Start(options);
    if (!started.ok()) {
      ADD_FAILURE() << started.status().ToString();
      return;
    }
    server = std::move(*started);
    target = "127.0.0.1:" + std::to_string(server->port());
  }
};

std::shared_ptr<grpc::Channel> TlsChannel(const TestCerts& certs, const std::string& target,
                                          const std::string& ca = "ca.crt",
                                          bool client_cert = false) {
  grpc::SslCredentialsOptions tls;
  tls.pem_root_certs = certs.Read(ca);
  if (client_cert) {
    tls.pem_cert_chain = certs.Read("client.crt");
    tls.pem_private_key = certs.Read("client.key");
  }
  return grpc::CreateChannel(target, grpc::SslCredentials(tls));
}

grpc::Status ShootWithToken(grpc::Channel* channel, const std::string& authorization) {
  auto stub =
      v1::GeodesicService::NewStub(std::shared_ptr<grpc::Channel>(channel, [](grpc::Channel*) {}));
  grpc::ClientContext context;
  SetDeadline(&context, 30);
  if (!authorization.empty()) context.AddMetadata("authorization", authorization);
  auto reader = stub->Shoot(&context, PaperShoot('b'));
  v1::ShootResponse response;
  int messages = 0;
  while (reader->Read(&response)) ++messages;
  grpc::Status status = reader->Finish();
  if (status.ok()) {
    EXPECT_GE(messages, 2);
  }
  return status;
}

TEST(TlsAuth, EveryRpcButHealthNeedsTheToken) {
  TestCerts certs;
  ASSERT_TRUE(certs.ok) << certs.Read("openssl.log");
  WriteFile(certs.Path("token"), std::string(kToken) + "\n");
  SecureServer s(certs, /*mutual=*/false, certs.Path("token"));
  ASSERT_NE(s.server, nullptr);
  auto channel = TlsChannel(certs, s.target);

  EXPECT_EQ(ShootWithToken(channel.get(), std::string("Bearer ") + kToken).error_code(),
            grpc::StatusCode::OK);
  for (const std::string& bad :
       {std::string(), std::string("Bearer wrong"), std::string("Bearer ") + kToken + "x",
        std::string(kToken), std::string("Basic ") + kToken}) {
    const grpc::Status status = ShootWithToken(channel.get(), bad);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << "'" << bad << "'";
    EXPECT_NE(status.error_message().find("authorization: Bearer"), std::string::npos)
        << status.error_message();
  }

  auto stub = v1::GeodesicService::NewStub(channel);
  {
    grpc::ClientContext context;
    v1::ListRobotsResponse robots;
    EXPECT_EQ(stub->ListRobots(&context, v1::ListRobotsRequest(), &robots).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
  }
  {
    grpc::ClientContext context;
    v1::EvaluateMetricRequest request;
    request.mutable_robot()->set_builtin_name("planar2r");
    request.mutable_metric()->set_kind(v1::METRIC_KIND_KINETIC);
    request.add_q(0.1);
    request.add_q(0.2);
    v1::EvaluateMetricResponse response;
    EXPECT_EQ(stub->EvaluateMetric(&context, request, &response).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
  }
  EXPECT_EQ(CallTwoPoint(stub.get(), SmallTwoPoint()).status.error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  // Reflection is not exempt.
  grpc::Status reflection;
  ReflectionExchange(channel.get(), EncodeStringField(7, ""), &reflection);
  EXPECT_EQ(reflection.error_code(), grpc::StatusCode::UNAUTHENTICATED)
      << reflection.error_message();
  // Health is: orchestrators probe it without credentials.
  grpc::Status health;
  EXPECT_EQ(HealthCheck(channel.get(), "", &health), 1) << health.error_message();
  EXPECT_EQ(HealthCheck(channel.get(), kServiceName, &health), 1) << health.error_message();
  EXPECT_EQ(s.server->service().solves_in_flight(), 0);
}

TEST(TlsAuth, PlaintextClientAndUntrustedCaAreRefused) {
  TestCerts certs;
  ASSERT_TRUE(certs.ok) << certs.Read("openssl.log");
  SecureServer s(certs, /*mutual=*/false, "");
  ASSERT_NE(s.server, nullptr);
  auto plaintext = grpc::CreateChannel(s.target, grpc::InsecureChannelCredentials());
  EXPECT_EQ(ShootWithToken(plaintext.get(), "").error_code(), grpc::StatusCode::UNAVAILABLE);
  auto untrusted = TlsChannel(certs, s.target, "other-ca.crt");
  EXPECT_EQ(ShootWithToken(untrusted.get(), "").error_code(), grpc::StatusCode::UNAVAILABLE);
  // Without a token file no token is needed.
  EXPECT_EQ(ShootWithToken(TlsChannel(certs, s.target).get(), "").error_code(),
            grpc::StatusCode::OK);
}

TEST(TlsAuth, MutualTlsNeedsAClientCertificateFromItsCa) {
  TestCerts certs;
  ASSERT_TRUE(certs.ok) << certs.Read("openssl.log");
  SecureServer s(certs, /*mutual=*/true, "");
  ASSERT_NE(s.server, nullptr);
  EXPECT_EQ(ShootWithToken(TlsChannel(certs, s.target).get(), "").error_code(),
            grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(ShootWithToken(TlsChannel(certs, s.target, "ca.crt", true).get(), "").error_code(),
            grpc::StatusCode::OK);
}

TEST(TlsAuth, RotatedTokenFileTakesEffectWithoutRestart) {
  TestCerts certs;
  ASSERT_TRUE(certs.ok);
  const std::string file = certs.Path("token");
  WriteFile(file, "first-token");
  ServerOptions options;
  options.listen_address = "127.0.0.1:0";
  options.auth_token_file = file;
  auto server = GeodesicServer::Start(options);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string((*server)->port()),
                                     grpc::InsecureChannelCredentials());
  EXPECT_EQ(ShootWithToken(channel.get(), "Bearer first-token").error_code(), grpc::StatusCode::OK);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a new modification time
  WriteFile(file, "second-token\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // checked once a second
  EXPECT_EQ(ShootWithToken(channel.get(), "Bearer first-token").error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ShootWithToken(channel.get(), "Bearer second-token").error_code(),
            grpc::StatusCode::OK);
  // An emptied file keeps the last good token.
  WriteFile(file, "");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  EXPECT_EQ(ShootWithToken(channel.get(), "Bearer second-token").error_code(),
            grpc::StatusCode::OK);
}

TEST(TlsAuth, BadConfigurationNamesTheFlag) {
  ServerOptions options;
  options.listen_address = "127.0.0.1:0";
  options.tls.cert = "/nonexistent/server.crt";
  options.tls.key = "/nonexistent/server.key";
  auto started = GeodesicServer::Start(options);
  ASSERT_FALSE(started.ok());
  EXPECT_EQ(started.status().field(), "tls_cert");
  options.tls = {};
  options.tls.client_ca = "/x";
  EXPECT_EQ(GeodesicServer::Start(options).status().field(), "tls_client_ca");
  options.tls = {};
  options.auth_token_file = "/nonexistent/token";
  EXPECT_EQ(GeodesicServer::Start(options).status().field(), "auth_token_file");
}

TEST(TlsAuth, ConstantTimeEqualsComparesWholeStrings) {
  EXPECT_TRUE(ConstantTimeEquals("abc", "abc"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abd"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abcd"));
  EXPECT_FALSE(ConstantTimeEquals("", "a"));
  EXPECT_TRUE(ConstantTimeEquals("", ""));
}

}  // namespace
}  // namespace geodesic::server::testing
