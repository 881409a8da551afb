// `geodesic robots`: the server's built-in robots.
#include <iostream>
#include <memory>

#include "commands.h"
#include "geodesic/v1/geodesic.grpc.pb.h"
#include "output_format.h"
#include "proto_output.h"
#include "rpc_error.h"

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;

std::string Join(const google::protobuf::RepeatedField<double>& v, const char* sep) {
  std::string out;
  for (int i = 0; i < v.size(); ++i) out += (i ? sep : "") + FormatNumber(v[i], 17);
  return out;
}

RequestResult RobotsOnce(const ConnectionOptions& connection, v1::GeodesicService::Stub& stub,
                         bool quiet) {
  grpc::ClientContext context;
  PrepareContext(connection, &context);
  v1::ListRobotsResponse r;
  const grpc::Status status = stub.ListRobots(&context, v1::ListRobotsRequest(), &r);
  RequestResult result;
  result.peer = context.peer();
  if (!status.ok()) {
    if (!quiet) PrintRpcError(status, "ListRobots", std::cerr);
    result.exit_code = ExitCodeFor(status, true);
    result.brief = std::string(GrpcCodeName(status.error_code())) + ": " + status.error_message();
    return result;
  }
  result.brief = "OK " + std::to_string(r.robots_size()) + " robots";
  if (quiet) return result;
  switch (connection.format) {
    case OutputFormat::kJson:
      std::cout << ToJsonLine(r) << '\n';
      break;
    case OutputFormat::kCsv:
      // Lists inside a field are ';'-separated so that the row stays one CSV record.
      std::cout << "name,dof,link_lengths,tip_masses,lower,upper,description\n";
      for (const v1::RobotInfo& robot : r.robots()) {
        std::cout << robot.name() << ',' << robot.dof() << ','
                  << Join(robot.planar().link_lengths(), ";") << ','
                  << Join(robot.planar().tip_masses(), ";") << ','
                  << Join(robot.planar().limits().lower(), ";") << ','
                  << Join(robot.planar().limits().upper(), ";") << ",\"" << robot.description()
                  << "\"\n";
      }
      break;
    case OutputFormat::kTable:
      for (const v1::RobotInfo& robot : r.robots()) {
        SummaryLines lines = {{"name", robot.name()},
                              {"dof", std::to_string(robot.dof())},
                              {"description", robot.description()},
                              {"link lengths", Join(robot.planar().link_lengths(), ", ") + " m"},
                              {"tip masses", Join(robot.planar().tip_masses(), ", ") + " kg"}};
        if (robot.planar().limits().lower_size() > 0) {
          lines.push_back({"limits", "[" + Join(robot.planar().limits().lower(), ", ") + "] .. [" +
                                         Join(robot.planar().limits().upper(), ", ") + "] rad"});
        } else {
          lines.push_back({"limits", "none (periodic joints)"});
        }
        WriteSummary(lines, std::cout);
        std::cout << '\n';
      }
      break;
  }
  return result;
}

}  // namespace

void AddRobotsCommand(CLI::App* parent, CommandAction* run) {
  auto connection = std::make_shared<ConnectionOptions>();
  CLI::App* app = parent->add_subcommand(
      "robots", "List the server's built-in robots and their parameters (names for --robot)");
  AddConnectionOptions(app, connection.get(), true, true);
  app->callback([connection, run]() {
    *run = [connection]() {
      int exit_code = kExitOk;
      std::shared_ptr<grpc::Channel> channel = Connect(*connection, &exit_code);
      if (!channel) return exit_code;
      std::unique_ptr<v1::GeodesicService::Stub> stub = v1::GeodesicService::NewStub(channel);
      return RunRepeated(*connection,
                         [&](bool quiet) { return RobotsOnce(*connection, *stub, quiet); });
    };
  });
}

}  // namespace geodesic::cli
