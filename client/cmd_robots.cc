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

const char* JointTypeLabel(v1::JointType type) {
  switch (type) {
    case v1::JOINT_TYPE_REVOLUTE:
      return "revolute";
    case v1::JOINT_TYPE_CONTINUOUS:
      return "continuous";
    case v1::JOINT_TYPE_PRISMATIC:
      return "prismatic";
    default:
      return "unknown";
  }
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
      // One row per joint; lists of a robot's planar parameters are ';'-separated.
      std::cout << "robot,dof,joint,name,type,lower,upper,max_velocity,max_acceleration,"
                   "end_effector,link_lengths,tip_masses,description\n";
      for (const v1::RobotInfo& robot : r.robots()) {
        const v1::ChainInfo& chain = robot.chain();
        for (int j = 0; j < chain.joints_size(); ++j) {
          const v1::Joint& joint = chain.joints(j);
          std::cout << robot.name() << ',' << robot.dof() << ',' << j << ',' << joint.name() << ','
                    << JointTypeLabel(joint.type()) << ',' << FormatNumber(joint.lower(), 17) << ','
                    << FormatNumber(joint.upper(), 17) << ','
                    << FormatNumber(joint.max_velocity(), 17) << ','
                    << FormatNumber(joint.max_acceleration(), 17) << ','
                    << chain.end_effector_link() << ',' << Join(robot.planar().link_lengths(), ";")
                    << ',' << Join(robot.planar().tip_masses(), ";") << ",\"" << robot.description()
                    << "\"\n";
        }
      }
      break;
    case OutputFormat::kJointTrajectory:  // not offered here (Formats::kBasic)
    case OutputFormat::kTable:
      for (const v1::RobotInfo& robot : r.robots()) {
        SummaryLines lines = {{"name", robot.name()},
                              {"dof", std::to_string(robot.dof())},
                              {"description", robot.description()}};
        if (robot.has_planar()) {
          lines.push_back({"link lengths", Join(robot.planar().link_lengths(), ", ") + " m"});
          lines.push_back({"tip masses", Join(robot.planar().tip_masses(), ", ") + " kg"});
        }
        if (!robot.chain().end_effector_link().empty()) {
          lines.push_back(
              {"chain", robot.chain().base_link() + " .. " + robot.chain().end_effector_link()});
        }
        WriteSummary(lines, std::cout);
        std::cout << "  joints (position limits, speed and acceleration limits):\n";
        for (const v1::Joint& joint : robot.chain().joints()) {
          const char* unit = joint.type() == v1::JOINT_TYPE_PRISMATIC ? "m" : "rad";
          std::cout << "    " << joint.name() << " (" << JointTypeLabel(joint.type()) << "): ["
                    << FormatNumber(joint.lower(), 6) << ", " << FormatNumber(joint.upper(), 6)
                    << "] " << unit << ", " << FormatNumber(joint.max_velocity(), 6) << " " << unit
                    << "/s, " << FormatNumber(joint.max_acceleration(), 6) << " " << unit
                    << "/s^2\n";
        }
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
  AddConnectionOptions(app, connection.get(), Formats::kBasic, true);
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
