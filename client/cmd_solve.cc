// `geodesic solve`: the two-point geodesic from q0 to q1.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "baseline_flags.h"
#include "commands.h"
#include "geodesic/v1/geodesic.grpc.pb.h"
#include "output_format.h"
#include "proto_output.h"
#include "rpc_error.h"
#include "surface_flags.h"
#include "svg_animate.h"
#include "svg_plot.h"
#include "time_law_flags.h"
#include "trajectory_output.h"
#include "vector_parse.h"

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;

struct SolveFlags {
  ConnectionOptions connection;
  ModelOptions model;
  SamplingFlags sampling;
  std::string q0, q1, lower, upper;
  std::vector<std::string> vias;
  int nodes = 64;
  double tolerance = 1e-10, polish_tolerance = 1e-10;
  int max_iterations = 200;
  bool no_polish = false, no_wraparound = false;
  double duration = 1.0, metric_speed = 0.0;
  TimeOptimalFlags time_optimal;
  int batch_size = 0;
  int rows = 11;
  FigureFlags figures;
  bool print_request = false;
  std::string progress = "auto";
  std::string method = "auto";
  std::string search = "multi_start";
  BaselineFlag baseline;
  CLI::App* app = nullptr;
};

const char* OutcomeName(v1::TwoPointOutcome o) {
  return v1::TwoPointOutcome_Name(o).c_str() + 18;  // strip "TWO_POINT_OUTCOME_"
}

// "geodesic saves 10.86 %" or, when vias or limits make the path worse than the unconstrained
// baseline, "path is 7.2 % above it".
std::string Saved(double geodesic, double baseline) {
  if (!(baseline > 0.0)) return "n/a";
  const double saved = 100.0 * (baseline - geodesic) / baseline;
  return saved >= 0.0 ? "geodesic saves " + FormatNumber(saved, 4) + " %"
                      : "path is " + FormatNumber(-saved, 4) + " % above it (vias or limits)";
}

SummaryLines Summary(const v1::TwoPointSummary& s, const Trajectory& trajectory,
                     const BaselineFlag& baseline, const std::string& query,
                     const std::string& peer, double client_s) {
  SummaryLines lines = {{"query", query}, {"outcome", OutcomeName(s.outcome())}};
  if (!s.message().empty()) lines.push_back({"message", s.message()});
  lines.push_back({"length", FormatNumber(s.length(), 12)});
  lines.push_back({"energy", FormatNumber(s.energy(), 12) + " (½ ∫ q'ᵀ g q' ds, s in [0, 1])"});
  if (baseline.joint()) {
    lines.push_back({"baseline length", FormatNumber(s.baseline().length(), 12) +
                                            " (joint interpolation; " +
                                            Saved(s.length(), s.baseline().length()) + ")"});
    lines.push_back({"baseline energy", FormatNumber(s.baseline().energy(), 12) + " (" +
                                            Saved(s.energy(), s.baseline().energy()) + ")"});
  }
  if (baseline.given()) {
    AppendBaselineComparison(baseline.joint() ? &s.baseline() : nullptr,
                             s.has_pinv_baseline() ? &s.pinv_baseline() : nullptr, s.length(),
                             &lines);
  }
  lines.push_back(
      {"iterations", std::to_string(s.iterations()) + " " + s.solver() + " (" + s.solver_status() +
                         ")" +
                         (s.polished() ? ", polish " + std::to_string(s.polish_iterations()) +
                                             (s.polish_succeeded() ? " (succeeded)" : " (failed)")
                                       : ", no polish")});
  lines.push_back({"endpoint residual",
                   s.polished() ? FormatNumber(s.endpoint_residual(), 3) : "n/a (not polished)"});
  if (!s.polished()) {
    lines.push_back({"discretization error", FormatNumber(s.discretization_error(), 3)});
  }
  lines.push_back({"constrained", s.constrained() ? "yes (a joint bound is active)" : "no"});
  std::vector<double> v0(s.v0().begin(), s.v0().end());
  lines.push_back({"v0 = dq/ds(0)", FormatVector(v0, 10) + " rad"});
  bool wrapped = false;
  for (std::int64_t k : s.wrap()) wrapped = wrapped || k != 0;
  if (wrapped) {
    std::vector<double> target(s.q1_target().begin(), s.q1_target().end());
    lines.push_back({"q1 reached as", FormatVector(target, 10) + " rad (q1 + 2πk)"});
  }
  lines.push_back({"nodes N", std::to_string(s.nodes())});
  lines.push_back({"duration", FormatNumber(s.duration(), 10) + " s, " +
                                   std::to_string(s.sample_count()) + " samples"});
  for (auto& line : TimeLawLines(s.time_law(), trajectory)) lines.push_back(std::move(line));
  const v1::TwoPointTimings& t = s.timings();
  lines.push_back({"time", "solve " + FormatNumber(t.solve_seconds() * 1e3, 4) + " ms (Newton " +
                               FormatNumber(t.newton_seconds() * 1e3, 4) + ", Ipopt " +
                               FormatNumber(t.ipopt_seconds() * 1e3, 4) + ", polish " +
                               FormatNumber(t.polish_seconds() * 1e3, 4) + "), server " +
                               FormatNumber(t.server_seconds() * 1e3, 4) + " ms, client " +
                               FormatNumber(client_s * 1e3, 4) + " ms"});
  lines.push_back({"server", peer});
  return lines;
}

RequestResult SolveOnce(const SolveFlags& f, const v1::SolveTwoPointRequest& request,
                        v1::GeodesicService::Stub& stub, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  grpc::ClientContext context;
  PrepareContext(f.connection, &context);
  std::unique_ptr<grpc::ClientReader<v1::SolveTwoPointResponse>> reader =
      stub.SolveTwoPoint(&context, request);
  Trajectory trajectory;
  v1::TwoPointSummary summary;
  bool have_summary = false, progress_shown = false;
  const bool tty = isatty(STDERR_FILENO) != 0;
  const bool json = f.connection.format == OutputFormat::kJson && !quiet;
  v1::SolveTwoPointResponse response;
  while (reader->Read(&response)) {
    if (json) std::cout << ToJsonLine(response) << '\n';
    if (response.has_progress() && !quiet) {
      const v1::Progress& p = response.progress();
      // On a terminal one line is rewritten in place; otherwise (--progress on into a file) each
      // iteration gets its own line, without control characters.
      std::fprintf(stderr,
                   "%ssolving: iteration %d  energy %.10g  inf_pr %.2e  inf_du %.2e  %.2f s%s",
                   tty ? "\r\033[K" : "", p.iteration(), p.objective(), p.inf_pr(), p.inf_du(),
                   p.elapsed_seconds(), tty ? "" : "\n");
      std::fflush(stderr);
      progress_shown = tty;
    } else if (progress_shown) {
      std::fputs("\r\033[K", stderr);
      progress_shown = false;
    }
    if (response.has_samples()) AppendSamples(response.samples(), &trajectory);
    if (response.has_summary()) {
      summary = response.summary();
      SetChain(summary.chain(), &trajectory);
      have_summary = true;
    }
  }
  if (progress_shown) std::fputs("\r\033[K", stderr);
  const grpc::Status status = reader->Finish();
  RequestResult result;
  result.peer = context.peer();
  if (!StreamSucceeded(status, have_summary, "SolveTwoPoint", quiet, &result)) return result;
  const double client_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const bool converged = summary.outcome() == v1::TWO_POINT_OUTCOME_CONVERGED;
  const bool timed = !TimeLawFailed(summary.time_law());
  result.exit_code = converged && timed ? kExitOk : kExitNotConverged;
  result.brief = std::string("OK ") + OutcomeName(summary.outcome()) + " length " +
                 FormatNumber(summary.length(), 12) + " iterations " +
                 std::to_string(summary.iterations());
  if (quiet) return result;

  const std::string query = DescribeQuery(request.robot(), request.metric());
  SetBaselinePaths(f.baseline, summary.baseline(), summary.pinv_baseline(), &trajectory);
  SetTimeLawLimits(summary.time_law(), &trajectory);
  WriteTrajectoryOutput(f.connection.format, trajectory, "Two-point geodesic (solve)",
                        Summary(summary, trajectory, f.baseline, query, result.peer, client_s),
                        summary.time_law(), f.rows, std::cout);
  if (!timed) {
    std::cerr << "warning: no trajectory within the limits: " << summary.time_law().message()
              << " (exit code " << kExitNotConverged << ")\n";
  }
  if (!converged) {
    std::cerr << "warning: the solve did not converge: " << OutcomeName(summary.outcome())
              << (summary.message().empty() ? "" : ": " + summary.message())
              << "; the path is not a geodesic (exit code " << kExitNotConverged << ")\n";
  }
  const int figures =
      WriteFigures(f.figures, trajectory, "Two-point geodesic: " + query, query, f.connection, stub,
                   request.robot(), request.metric(), SolveViewAnswer(summary, request.metric()));
  if (figures != kExitOk) result.exit_code = figures;
  return result;
}

// "--via 32:0.5,1" -> node 32, q = (0.5, 1).
bool ParseVia(const std::string& text, bool degrees, v1::ViaPoint* via, std::string* error) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0) {
    *error = "--via '" + text + "': expected NODE:q0,q1,... (e.g. 32:0.5,1.0)";
    return false;
  }
  try {
    size_t used = 0;
    const int node = std::stoi(text.substr(0, colon), &used);
    if (used != colon) throw std::invalid_argument("node");
    via->set_node(node);
  } catch (const std::exception&) {
    *error = "--via '" + text + "': node '" + text.substr(0, colon) + "' is not an integer";
    return false;
  }
  std::optional<std::vector<double>> q =
      ParseVector(text.substr(colon + 1), "--via " + text.substr(0, colon), degrees, error);
  if (!q) return false;
  for (double v : *q) via->add_q(v);
  return true;
}

int RunSolve(const SolveFlags& f) {
  v1::SolveTwoPointRequest request;
  std::string error;
  const PaperExample* ex = f.model.Example();
  std::vector<double> q0, q1;
  const CLI::App& app = *f.app;
  auto usage = [&error]() {
    std::cerr << "error: " << error << "\nRun with --help for usage.\n";
    return kExitUsage;
  };
  if (!BuildRobotAndMetric(f.model, request.mutable_robot(), request.mutable_metric(), &error) ||
      !VectorFlag(f.model, "--q0", f.q0, ex ? &ex->q0 : nullptr, &q0, &error) ||
      !VectorFlag(f.model, "--q1", f.q1, ex ? &ex->q1 : nullptr, &q1, &error)) {
    return usage();
  }
  for (double v : q0) request.add_q0(v);
  for (double v : q1) request.add_q1(v);
  request.set_nodes(f.nodes);
  if (app.count("--lower") != app.count("--upper")) {
    error = "--lower and --upper go together (use inf / -inf for an unbounded joint)";
    return usage();
  }
  if (app.count("--lower")) {
    std::optional<std::vector<double>> lo =
        ParseVector(f.lower, "--lower", f.model.degrees, &error, true);
    if (!lo) return usage();
    std::optional<std::vector<double>> hi =
        ParseVector(f.upper, "--upper", f.model.degrees, &error, true);
    if (!hi) return usage();
    for (double v : *lo) request.mutable_limits()->add_lower(v);
    for (double v : *hi) request.mutable_limits()->add_upper(v);
  }
  for (const std::string& text : f.vias) {
    if (!ParseVia(text, f.model.degrees, request.add_vias(), &error)) return usage();
  }
  v1::TwoPointSolverOptions* options = request.mutable_options();
  if (app.count("--tolerance")) options->set_tolerance(f.tolerance);
  if (app.count("--max-iterations")) options->set_max_iterations(f.max_iterations);
  if (f.no_polish) options->set_polish(false);
  if (app.count("--polish-tolerance")) options->set_polish_tolerance(f.polish_tolerance);
  if (f.no_wraparound) options->set_try_wraparound(false);
  if (f.method == "ipopt") options->set_method(v1::SOLVER_METHOD_IPOPT);
  if (f.method == "newton") options->set_method(v1::SOLVER_METHOD_NEWTON);
  if (f.search == "local") options->set_search(v1::TWO_POINT_SEARCH_LOCAL);
  if (f.search == "exhaustive") options->set_search(v1::TWO_POINT_SEARCH_EXHAUSTIVE);
  f.sampling.Fill(app, request.mutable_sampling());
  // The figures draw the arm.
  if (f.figures.DrawArm()) {
    request.mutable_sampling()->set_include_chain_points(true);
  }
  std::optional<v1::TimeOptimal> time_optimal;
  if (!BuildTimeOptimal(f.time_optimal, f.model, app, &time_optimal, &error)) return usage();
  if (time_optimal) {
    *request.mutable_time_scaling()->mutable_time_optimal() = std::move(*time_optimal);
  } else if (app.count("--metric-speed")) {
    request.mutable_time_scaling()->set_metric_speed(f.metric_speed);
  } else {
    request.mutable_time_scaling()->set_duration(app.count("--duration") ? f.duration
                                                 : ex                    ? ex->solve_duration
                                                                         : 1.0);
  }
  request.set_report_progress(
      f.progress == "on" ||
      (f.progress == "auto" && f.connection.repeat == 1 && isatty(STDERR_FILENO)));
  request.set_batch_size(f.batch_size);
  request.set_baseline_kind(f.baseline.ToProto());

  if (f.print_request) {
    std::cout << ToJsonLine(request) << '\n';
    return kExitOk;
  }
  int exit_code = kExitOk;
  std::shared_ptr<grpc::Channel> channel = Connect(f.connection, &exit_code);
  if (!channel) return exit_code;
  std::unique_ptr<v1::GeodesicService::Stub> stub = v1::GeodesicService::NewStub(channel);
  return RunRepeated(f.connection, [&](bool quiet) { return SolveOnce(f, request, *stub, quiet); });
}

}  // namespace

void AddSolveCommand(CLI::App* parent, CommandAction* run) {
  auto flags = std::make_shared<SolveFlags>();
  CLI::App* app = parent->add_subcommand(
      "solve",
      "Two-point geodesic: the shortest path from q0 to q1 under the metric (the discretized "
      "curve energy minimized by Newton, or Ipopt where a joint bound is active, then "
      "Newton-shooting polish), time-scaled and sampled. "
      "Example: geodesic solve --example a --plot fig.svg");
  flags->app = app;
  AddConnectionOptions(app, &flags->connection, Formats::kTrajectory, true);
  AddModelOptions(app, &flags->model);
  app->add_option("--q0", flags->q0,
                  "Start configuration, rad (deg with --degrees), comma-separated; pi allowed");
  app->add_option("--q1", flags->q1,
                  "Goal configuration, rad (deg with --degrees), comma-separated. With --example "
                  "the default is q(T) of the paper's initial-value geodesic (T = 1 s for a, b; "
                  "0.25 s for c, also the default --duration), so the solve recovers the "
                  "paper's qd0 as v0 / T");
  app->add_option("--nodes,-N", flags->nodes,
                  "N, number of segments of the discretization (nodes q_0..q_N), >= 2")
      ->capture_default_str();
  app->add_option("--lower", flags->lower,
                  "Lower joint limits, rad (deg with --degrees), comma-separated, -inf allowed; "
                  "needs --upper. Default: the robot's own limits (none for the built-in arms)");
  app->add_option("--upper", flags->upper, "Upper joint limits, like --lower; inf allowed");
  app->add_option("--via", flags->vias,
                  "Pin an interior node: NODE:q0,q1,... (NODE in 1..N-1, angles like --q0); "
                  "repeatable");
  app->add_option("--tolerance", flags->tolerance,
                  "Stationarity tolerance of the discrete solve, > 0 (Ipopt's scaled NLP error; "
                  "for Newton the energy gradient's max-norm)")
      ->capture_default_str();
  app->add_option("--max-iterations", flags->max_iterations,
                  "Iteration cap (Newton + Ipopt), >= 1; reaching it exits with code 5")
      ->capture_default_str();
  app->add_option("--method", flags->method,
                  "Back end: auto (Newton on the block-tridiagonal Hessian, Ipopt from where a "
                  "joint bound stops it), ipopt, newton")
      ->check(CLI::IsMember({"auto", "ipopt", "newton"}))
      ->capture_default_str();
  app->add_option("--search", flags->search,
                  "Global search for the shortest geodesic: local (one descent per wrap-around "
                  "candidate, fastest), multi_start, exhaustive (offline)")
      ->check(CLI::IsMember({"local", "multi_start", "exhaustive"}))
      ->capture_default_str();
  app->add_flag("--no-polish", flags->no_polish,
                "Skip the Newton-shooting polish (the answer is then the discrete solution, "
                "second-order accurate in 1/N)");
  app->add_option("--polish-tolerance", flags->polish_tolerance,
                  "Endpoint residual target of the polish, rad, > 0")
      ->capture_default_str();
  app->add_flag("--no-wraparound", flags->no_wraparound,
                "Do not consider q1 + 2πk on periodic (unbounded revolute) joints");
  flags->sampling.Add(app);
  auto* duration = app->add_option("--duration", flags->duration,
                                   "Time scaling: total duration of the trajectory, seconds, > 0")
                       ->capture_default_str();
  auto* speed = app->add_option("--metric-speed", flags->metric_speed,
                                "Time scaling instead of --duration: constant metric speed "
                                "√(q̇ᵀ g q̇), > 0; duration = length / speed");
  duration->excludes(speed);
  CLI::Option* optimal = AddTimeOptimalFlags(app, &flags->time_optimal);
  optimal->excludes(duration);
  optimal->excludes(speed);
  app->add_option("--batch-size", flags->batch_size,
                  "Samples per streamed message, 1..4096; 0 = server default")
      ->capture_default_str();
  app->add_option("--progress", flags->progress,
                  "Solver progress line on stderr: auto (only when stderr is a terminal), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app->add_option("--rows", flags->rows,
                  "Table format: samples shown (evenly spaced, first and last included); 0 = all")
      ->capture_default_str();
  flags->figures.Add(app,
                     "Write an SVG figure: joint angles and rates vs time (paper Fig. 2/4/8), the "
                     "end-effector path with the joint-interpolation baseline overlaid (Fig. 3a "
                     "vs 3b) and the metric speed");
  AddBaselineFlag(app, &flags->baseline);
  app->add_flag("--print-request", flags->print_request,
                "Print the request as protobuf canonical JSON and exit without sending it");
  app->callback([flags, run]() { *run = [flags]() { return RunSolve(*flags); }; });
}

}  // namespace geodesic::cli
