// `geodesic view`: the 3-D view (view_page.h) of one configuration, with a scene's obstacles.
#include <iostream>
#include <memory>

#include "commands.h"
#include "geodesic/v1/geodesic.grpc.pb.h"
#include "proto_output.h"
#include "rpc_error.h"
#include "scene_file.h"
#include "view_page.h"

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;

struct ViewFlags {
  ConnectionOptions connection;
  ModelOptions model;
  std::string q, scene, out;
  bool print_request = false;
};

// The configuration as a one-sample trajectory at rest, drawn from the server's chain points.
Trajectory AtRest(const v1::EvaluateMetricRequest& request, const v1::EvaluateMetricResponse& r) {
  Trajectory trajectory;
  SetChain(r.chain(), &trajectory);
  TrajectoryPoint p;
  p.q.assign(request.q().begin(), request.q().end());
  p.qd.assign(p.q.size(), 0.0);
  p.qdd.assign(p.q.size(), 0.0);
  p.ee = {r.end_effector().x(), r.end_effector().y(), r.end_effector().z()};
  p.speed = 0.0;
  for (const v1::Point3& c : r.chain_points()) p.chain.push_back({c.x(), c.y(), c.z()});
  trajectory.dof = static_cast<int>(p.q.size());
  trajectory.points.push_back(std::move(p));
  return trajectory;
}

int RunView(const ViewFlags& f) {
  v1::EvaluateMetricRequest request;
  std::string error;
  const PaperExample* ex = f.model.Example();
  std::vector<double> q;
  ViewAnswer answer;
  answer.kind = "configuration";
  if (!f.scene.empty()) {
    answer.scene.emplace();
    if (!ReadSceneFile(f.scene, &*answer.scene, &error)) {
      std::cerr << "error: " << error << '\n';
      return kExitUsage;
    }
  }
  if (!BuildRobotAndMetric(f.model, request.mutable_robot(), request.mutable_metric(), &error) ||
      !VectorFlag(f.model, "--q", f.q, ex ? &ex->q0 : nullptr, &q, &error)) {
    std::cerr << "error: " << error << "\nRun with --help for usage.\n";
    return kExitUsage;
  }
  for (double v : q) request.add_q(v);
  if (f.print_request) {
    std::cout << ToJsonLine(request) << '\n';
    return kExitOk;
  }
  int exit_code = kExitOk;
  std::shared_ptr<grpc::Channel> channel = Connect(f.connection, &exit_code);
  if (!channel) return exit_code;
  std::unique_ptr<v1::GeodesicService::Stub> stub = v1::GeodesicService::NewStub(channel);
  grpc::ClientContext context;
  PrepareContext(f.connection, &context);
  v1::EvaluateMetricResponse response;
  const grpc::Status status = stub->EvaluateMetric(&context, request, &response);
  if (!status.ok()) {
    PrintRpcError(status, "EvaluateMetric", std::cerr);
    return ExitCodeFor(status, true);
  }
  answer.robot = response.chain().robot();
  answer.metric = request.metric();
  return WriteViewAndReport(AtRest(request, response), answer, f.out, true, std::cout, std::cerr)
             ? kExitOk
             : kExitOutputError;
}

}  // namespace

void AddViewCommand(CLI::App* parent, CommandAction* run) {
  auto flags = std::make_shared<ViewFlags>();
  CLI::App* app = parent->add_subcommand(
      "view",
      "Write the interactive 3-D view (one self-contained HTML file, opens offline) of the arm "
      "at one configuration, with a scene's obstacles; shoot and solve write it for a whole "
      "trajectory with --view. Example: geodesic view --robot panda --q 0,-0.5,0,-2,0,1.5,0.8 "
      "--scene shelf.json --out view.html");
  AddConnectionOptions(app, &flags->connection, Formats::kNone, false);
  AddModelOptions(app, &flags->model);
  app->add_option("--q", flags->q,
                  "Configuration, rad (deg with --degrees), comma-separated; with --example the "
                  "paper's q0");
  app->add_option("--scene", flags->scene,
                  "Obstacles to draw: a geodesic.v1.Scene in protobuf's JSON mapping, e.g. "
                  "{\"obstacles\": [{\"id\": \"shelf\", \"box\": {\"center\": {\"x\": 0.5}, "
                  "\"half_extents\": [0.1, 0.3, 0.2]}}]} (base frame, metres)");
  app->add_option("--out,-o", flags->out, "The HTML file to write")->required();
  app->add_flag("--print-request", flags->print_request,
                "Print the EvaluateMetric request as protobuf canonical JSON and exit without "
                "sending it");
  app->callback([flags, run]() { *run = [flags]() { return RunView(*flags); }; });
}

}  // namespace geodesic::cli
