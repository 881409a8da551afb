// `geodesic metric`: g(q), its inverse and the Christoffel symbols at one configuration.
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.h"
#include "geodesic/v1/geodesic.grpc.pb.h"
#include "output_format.h"
#include "proto_output.h"
#include "rpc_error.h"
#include "surface_flags.h"

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;

struct MetricFlags {
  ConnectionOptions connection;
  ModelOptions model;
  std::string q;
  bool derivatives = false;
  std::string surface;
  bool print_request = false;
};

void PrintMatrix(const std::string& name, const v1::Matrix& m, std::ostream& out) {
  out << name << " (" << m.rows() << "×" << m.cols() << "):\n";
  for (int i = 0; i < m.rows(); ++i) {
    out << "  ";
    for (int j = 0; j < m.cols(); ++j) {
      out << std::setw(20) << FormatNumber(m.data(i * m.cols() + j), 12);
    }
    out << '\n';
  }
}

// Long format: one row per matrix entry. Index columns not used by a quantity are empty.
void CsvMatrix(const std::string& quantity, const std::string& first_index, const v1::Matrix& m,
               std::ostream& out) {
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) {
      out << quantity << ',' << (first_index.empty() ? "" : first_index + ",") << i << ',' << j
          << (first_index.empty() ? "," : "") << ',' << FormatNumber(m.data(i * m.cols() + j), 17)
          << '\n';
    }
  }
}

RequestResult MetricOnce(const MetricFlags& f, const v1::EvaluateMetricRequest& request,
                         v1::GeodesicService::Stub& stub, bool quiet) {
  grpc::ClientContext context;
  PrepareContext(f.connection, &context);
  v1::EvaluateMetricResponse r;
  const grpc::Status status = stub.EvaluateMetric(&context, request, &r);
  RequestResult result;
  result.peer = context.peer();
  if (!status.ok()) {
    if (!quiet) PrintRpcError(status, "EvaluateMetric", std::cerr);
    result.exit_code = ExitCodeFor(status, true);
    result.brief = std::string(GrpcCodeName(status.error_code())) + ": " + status.error_message();
    return result;
  }
  result.brief = std::string("OK positive_definite ") + (r.positive_definite() ? "yes" : "no") +
                 " rcond " + FormatNumber(r.rcond(), 4);
  if (quiet) return result;
  std::ostream& out = std::cout;
  switch (f.connection.format) {
    case OutputFormat::kJson:
      out << ToJsonLine(r) << '\n';
      break;
    case OutputFormat::kCsv:
      out << "quantity,i,j,k,value\n";
      // g and g_inv: (i, j); christoffel: Γ^i_jk; dg: ∂g_ij/∂q_k with k in the "k" column.
      CsvMatrix("g", "", r.g(), out);
      CsvMatrix("g_inv", "", r.g_inv(), out);
      for (int i = 0; i < r.christoffel_size(); ++i) {
        CsvMatrix("christoffel", std::to_string(i), r.christoffel(i), out);
      }
      for (int k = 0; k < r.dg_size(); ++k) {
        const v1::Matrix& m = r.dg(k);
        for (int i = 0; i < m.rows(); ++i) {
          for (int j = 0; j < m.cols(); ++j) {
            out << "dg," << i << ',' << j << ',' << k << ','
                << FormatNumber(m.data(i * m.cols() + j), 17) << '\n';
          }
        }
      }
      out << "rcond,,,," << FormatNumber(r.rcond(), 17) << '\n';
      out << "end_effector,0,,," << FormatNumber(r.end_effector().x(), 17) << '\n';
      out << "end_effector,1,,," << FormatNumber(r.end_effector().y(), 17) << '\n';
      out << "end_effector,2,,," << FormatNumber(r.end_effector().z(), 17) << '\n';
      break;
    case OutputFormat::kJointTrajectory:  // not offered here (Formats::kBasic)
    case OutputFormat::kTable: {
      std::vector<double> q(request.q().begin(), request.q().end());
      WriteSummary(
          {{"metric", r.description()},
           {"q", FormatVector(q, 10) + " rad"},
           {"positive definite", r.positive_definite() ? "yes" : "no: " + r.message()},
           {"rcond", FormatNumber(r.rcond(), 6)},
           {"end effector",
            FormatVector({r.end_effector().x(), r.end_effector().y(), r.end_effector().z()}, 10) +
                " m"},
           {"server", result.peer}},
          out);
      PrintMatrix("g(q)", r.g(), out);
      if (r.g_inv().rows() > 0) PrintMatrix("g(q)^-1", r.g_inv(), out);
      for (int i = 0; i < r.christoffel_size(); ++i) {
        PrintMatrix("Christoffel Γ^" + std::to_string(i) + "_jk", r.christoffel(i), out);
      }
      for (int k = 0; k < r.dg_size(); ++k) {
        PrintMatrix("∂g/∂q" + std::to_string(k), r.dg(k), out);
      }
      break;
    }
  }
  return result;
}

int RunMetric(const MetricFlags& f) {
  v1::EvaluateMetricRequest request;
  std::string error;
  const PaperExample* ex = f.model.Example();
  std::vector<double> q;
  if (!BuildRobotAndMetric(f.model, request.mutable_robot(), request.mutable_metric(), &error) ||
      !VectorFlag(f.model, "--q", f.q, ex ? &ex->q0 : nullptr, &q, &error)) {
    std::cerr << "error: " << error << "\nRun with --help for usage.\n";
    return kExitUsage;
  }
  for (double v : q) request.add_q(v);
  request.set_include_derivatives(f.derivatives);
  if (f.print_request) {
    std::cout << ToJsonLine(request) << '\n';
    return kExitOk;
  }
  int exit_code = kExitOk;
  std::shared_ptr<grpc::Channel> channel = Connect(f.connection, &exit_code);
  if (!channel) return exit_code;
  std::unique_ptr<v1::GeodesicService::Stub> stub = v1::GeodesicService::NewStub(channel);
  const int code =
      RunRepeated(f.connection, [&](bool quiet) { return MetricOnce(f, request, *stub, quiet); });
  if (code != kExitOk || f.surface.empty()) return code;
  return PlotSurface(
      f.connection, *stub, request.robot(), request.metric(), {}, q,
      "Riemannian surface (Fig. 5): " + DescribeQuery(request.robot(), request.metric()),
      f.surface);
}

}  // namespace

void AddMetricCommand(CLI::App* parent, CommandAction* run) {
  auto flags = std::make_shared<MetricFlags>();
  CLI::App* app = parent->add_subcommand(
      "metric",
      "Evaluate the metric g(q), its inverse and the Christoffel symbols Γ^i_jk at one "
      "configuration. Example: geodesic metric --example c");
  AddConnectionOptions(app, &flags->connection, Formats::kBasic, true);
  AddModelOptions(app, &flags->model);
  app->add_option("--q", flags->q,
                  "Configuration, rad (deg with --degrees), comma-separated; with --example the "
                  "paper's q0");
  app->add_flag("--derivatives", flags->derivatives, "Also print ∂g/∂q_k");
  AddSurfaceOption(app, "--surface", false, &flags->surface);
  app->add_flag("--print-request", flags->print_request,
                "Print the request as protobuf canonical JSON and exit without sending it");
  app->callback([flags, run]() { *run = [flags]() { return RunMetric(*flags); }; });
}

}  // namespace geodesic::cli
