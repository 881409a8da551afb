// `geodesic health`: the standard grpc.health.v1 check.
#include <iostream>
#include <memory>

#include "commands.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "proto_output.h"
#include "rpc_error.h"

namespace geodesic::cli {
namespace {

using grpc::health::v1::Health;
using grpc::health::v1::HealthCheckRequest;
using grpc::health::v1::HealthCheckResponse;

struct HealthFlags {
  ConnectionOptions connection;
  std::string service;
};

RequestResult HealthOnce(const HealthFlags& f, Health::Stub& stub, bool quiet) {
  grpc::ClientContext context;
  PrepareContext(f.connection, &context);
  HealthCheckRequest request;
  request.set_service(f.service);
  HealthCheckResponse r;
  const grpc::Status status = stub.Check(&context, request, &r);
  RequestResult result;
  result.peer = context.peer();
  if (!status.ok()) {
    if (!quiet) PrintRpcError(status, "Health.Check", std::cerr);
    result.exit_code = ExitCodeFor(status, true);
    result.brief = std::string(GrpcCodeName(status.error_code())) + ": " + status.error_message();
    return result;
  }
  const std::string name = HealthCheckResponse::ServingStatus_Name(r.status());
  const bool serving = r.status() == HealthCheckResponse::SERVING;
  result.exit_code = serving ? kExitOk : kExitServerError;
  result.brief = "OK " + name;
  if (quiet) return result;
  switch (f.connection.format) {
    case OutputFormat::kJson:
      std::cout << ToJsonLine(r) << '\n';
      break;
    case OutputFormat::kCsv:
      std::cout << "service,status,peer\n\"" << f.service << "\"," << name << ',' << result.peer
                << '\n';
      break;
    case OutputFormat::kJointTrajectory:  // not offered here (Formats::kBasic)
    case OutputFormat::kTable:
      std::cout << (f.service.empty() ? "server" : f.service) << ": " << name << " (" << result.peer
                << ")\n";
      break;
  }
  if (!serving) std::cerr << "error: " << f.connection.server << " reports " << name << '\n';
  return result;
}

}  // namespace

void AddHealthCommand(CLI::App* parent, CommandAction* run) {
  auto flags = std::make_shared<HealthFlags>();
  CLI::App* app = parent->add_subcommand(
      "health",
      "Standard gRPC health check (grpc.health.v1.Health/Check). Exit 0 when SERVING, 3 when "
      "NOT_SERVING or the service is unknown, 4 when unreachable");
  AddConnectionOptions(app, &flags->connection, Formats::kBasic, true);
  app->add_option("--service", flags->service,
                  "Service to check: empty = the whole server, or geodesic.v1.GeodesicService")
      ->capture_default_str();
  app->callback([flags, run]() {
    *run = [flags]() {
      int exit_code = kExitOk;
      std::shared_ptr<grpc::Channel> channel = Connect(flags->connection, &exit_code);
      if (!channel) return exit_code;
      std::unique_ptr<Health::Stub> stub = Health::NewStub(channel);
      return RunRepeated(flags->connection,
                         [&](bool quiet) { return HealthOnce(*flags, *stub, quiet); });
    };
  });
}

}  // namespace geodesic::cli
