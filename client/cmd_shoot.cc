// `geodesic shoot`: the initial-value geodesic from (q0, qd0).
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <limits>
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

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;

struct ShootFlags {
  ConnectionOptions connection;
  ModelOptions model;
  SamplingFlags sampling;
  std::string q0, qd0;
  double t_final = 1.0;
  double rtol = 1e-10, atol = 1e-12, min_rcond = 1e-10;
  long max_steps = 1'000'000;
  int batch_size = 0;
  int rows = 11;
  FigureFlags figures;
  bool print_request = false;
  TimeOptimalFlags time_optimal;
  BaselineFlag baseline;
  CLI::App* app = nullptr;
};

const char* OutcomeName(v1::ShootOutcome o) { return v1::ShootOutcome_Name(o).c_str() + 14; }

SummaryLines Summary(const v1::ShootSummary& s, const Trajectory& trajectory,
                     const std::string& query, const std::string& peer, double client_s) {
  SummaryLines lines = {{"query", query}, {"outcome", OutcomeName(s.outcome())}};
  if (!s.message().empty()) lines.push_back({"message", s.message()});
  lines.push_back({"time reached", FormatNumber(s.t_reached(), 10) + " s"});
  const bool retimed = !s.time_law().law().empty();
  double length = std::numeric_limits<double>::quiet_NaN();  // unknown once retimed
  if (retimed) {
    // The samples follow the time law, not the geodesic's own time: no constant speed to show.
    for (auto& line : TimeLawLines(s.time_law(), trajectory)) lines.push_back(std::move(line));
    lines.push_back({"duration", FormatNumber(s.time_law().duration(), 10) + " s (retimed)"});
  } else if (!trajectory.points.empty()) {
    // A geodesic keeps its metric speed; its drift measures the integration error.
    const double v0 = trajectory.points.front().speed;
    double drift = 0.0;
    for (const TrajectoryPoint& p : trajectory.points)
      drift = std::max(drift, std::abs(p.speed - v0));
    lines.push_back({"metric speed", FormatNumber(v0, 12) + " (max relative drift " +
                                         FormatNumber(v0 > 0 ? drift / v0 : drift, 3) + ")"});
    length = v0 * s.t_reached();
    lines.push_back({"length", FormatNumber(length, 12) + " (metric speed × time)"});
    lines.push_back({"energy", FormatNumber(0.5 * v0 * v0 * s.t_reached(), 12) +
                                   " (½ ∫ q̇ᵀ g q̇ dt over [0, t])"});
  }
  if (s.has_baseline()) {
    lines.push_back({"baseline length", FormatNumber(s.baseline().length(), 12) +
                                            " (joint interpolation q0 -> q(t))"});
    lines.push_back(
        {"baseline energy", FormatNumber(s.baseline().energy(), 12) +
                                " (½ ∫ q'ᵀ g q' ds, s in [0, 1]; geodesic: length²/2)"});
  }
  if (s.has_baseline() || s.has_pinv_baseline()) {
    AppendBaselineComparison(s.has_baseline() ? &s.baseline() : nullptr,
                             s.has_pinv_baseline() ? &s.pinv_baseline() : nullptr, length, &lines);
  }
  lines.push_back({"samples", std::to_string(s.sample_count())});
  lines.push_back({"integrator steps", std::to_string(s.steps()) + " accepted, " +
                                           std::to_string(s.rejected_steps()) + " rejected, " +
                                           std::to_string(s.metric_evaluations()) +
                                           " metric evaluations"});
  lines.push_back({"time", "solve " + FormatNumber(s.solve_seconds() * 1e3, 4) + " ms, server " +
                               FormatNumber(s.server_seconds() * 1e3, 4) + " ms, client " +
                               FormatNumber(client_s * 1e3, 4) + " ms"});
  lines.push_back({"server", peer});
  return lines;
}

RequestResult ShootOnce(const ShootFlags& f, const v1::ShootRequest& request,
                        v1::GeodesicService::Stub& stub, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  grpc::ClientContext context;
  PrepareContext(f.connection, &context);
  std::unique_ptr<grpc::ClientReader<v1::ShootResponse>> reader = stub.Shoot(&context, request);
  Trajectory trajectory;
  v1::ShootSummary summary;
  bool have_summary = false;
  const bool json = f.connection.format == OutputFormat::kJson && !quiet;
  v1::ShootResponse response;
  while (reader->Read(&response)) {
    if (json) std::cout << ToJsonLine(response) << '\n';
    if (response.has_samples()) AppendSamples(response.samples(), &trajectory);
    if (response.has_summary()) {
      summary = response.summary();
      SetChain(summary.chain(), &trajectory);
      have_summary = true;
    }
  }
  const grpc::Status status = reader->Finish();
  RequestResult result;
  result.peer = context.peer();
  if (!StreamSucceeded(status, have_summary, "Shoot", quiet, &result)) return result;
  const double client_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const bool completed = summary.outcome() == v1::SHOOT_OUTCOME_COMPLETED;
  result.exit_code = completed ? kExitOk : kExitNotConverged;
  result.brief = std::string("OK ") + OutcomeName(summary.outcome()) + " t " +
                 FormatNumber(summary.t_reached(), 8) + " samples " +
                 std::to_string(summary.sample_count());
  if (quiet) return result;

  const std::string query = DescribeQuery(request.robot(), request.metric());
  SetTimeLawLimits(summary.time_law(), &trajectory);
  // Paper Fig. 3b: the joint interpolation between the same end points, for comparison.
  // Fig. 9b: the pseudo-inverse baseline, with --baseline pinv or all.
  SetBaselinePaths(f.baseline, summary.baseline(), summary.pinv_baseline(), &trajectory);
  WriteTrajectoryOutput(f.connection.format, trajectory, "Initial-value geodesic (shoot)",
                        Summary(summary, trajectory, query, result.peer, client_s),
                        summary.time_law(), f.rows, std::cout);
  if (TimeLawFailed(summary.time_law())) {
    std::cerr << "warning: no trajectory within the limits: " << summary.time_law().message()
              << '\n';
    result.exit_code = kExitNotConverged;
  }
  if (!completed) {
    std::cerr << "warning: integration did not complete: " << OutcomeName(summary.outcome())
              << (summary.message().empty() ? "" : ": " + summary.message()) << '\n';
  }
  if (!f.figures.plot.empty() && f.baseline.joint() && trajectory.baseline_ee.empty()) {
    std::cerr << "warning: plot without baseline (the metric is singular on the chord)\n";
  }
  const int figures = WriteFigures(f.figures, trajectory, "Initial-value geodesic: " + query, query,
                                   f.connection, stub, request.robot(), request.metric(),
                                   ShootViewAnswer(summary, request.metric(), trajectory));
  if (figures != kExitOk) result.exit_code = figures;
  return result;
}

int RunShoot(const ShootFlags& f) {
  v1::ShootRequest request;
  std::string error;
  const PaperExample* ex = f.model.Example();
  std::vector<double> q0, qd0;
  if (!BuildRobotAndMetric(f.model, request.mutable_robot(), request.mutable_metric(), &error) ||
      !VectorFlag(f.model, "--q0", f.q0, ex ? &ex->q0 : nullptr, &q0, &error) ||
      !VectorFlag(f.model, "--qd0", f.qd0, ex ? &ex->qd0 : nullptr, &qd0, &error)) {
    std::cerr << "error: " << error << "\nRun with --help for usage.\n";
    return kExitUsage;
  }
  for (double v : q0) request.add_q0(v);
  for (double v : qd0) request.add_qd0(v);
  const CLI::App& app = *f.app;
  request.set_t_final(app.count("--t-final") ? f.t_final : ex ? ex->t_final : 1.0);
  f.sampling.Fill(app, request.mutable_sampling());
  // The figures draw the arm.
  if (f.figures.DrawArm()) {
    request.mutable_sampling()->set_include_chain_points(true);
  }
  if (app.count("--rtol")) request.set_rtol(f.rtol);
  if (app.count("--atol")) request.set_atol(f.atol);
  if (app.count("--min-rcond")) request.set_min_rcond(f.min_rcond);
  if (app.count("--max-steps")) request.set_max_steps(f.max_steps);
  request.set_batch_size(f.batch_size);
  request.set_include_baseline(f.figures.DrawBaseline());
  request.set_baseline_kind(f.baseline.ToProto());
  std::optional<v1::TimeOptimal> time_optimal;
  if (!BuildTimeOptimal(f.time_optimal, f.model, app, &time_optimal, &error)) {
    std::cerr << "error: " << error << "\nRun with --help for usage.\n";
    return kExitUsage;
  }
  if (time_optimal) {
    *request.mutable_time_scaling()->mutable_time_optimal() = std::move(*time_optimal);
  }

  if (f.print_request) {
    std::cout << ToJsonLine(request) << '\n';
    return kExitOk;
  }
  int exit_code = kExitOk;
  std::shared_ptr<grpc::Channel> channel = Connect(f.connection, &exit_code);
  if (!channel) return exit_code;
  std::unique_ptr<v1::GeodesicService::Stub> stub = v1::GeodesicService::NewStub(channel);
  return RunRepeated(f.connection, [&](bool quiet) { return ShootOnce(f, request, *stub, quiet); });
}

}  // namespace

void AddShootCommand(CLI::App* parent, CommandAction* run) {
  auto flags = std::make_shared<ShootFlags>();
  CLI::App* app = parent->add_subcommand(
      "shoot",
      "Initial-value geodesic: integrate q'' = -Gamma(q)(q', q') from (q0, qd0) over "
      "[0, t-final] and stream the samples. Example: geodesic shoot --example a --plot fig.svg");
  flags->app = app;
  AddConnectionOptions(app, &flags->connection, Formats::kTrajectory, true);
  AddModelOptions(app, &flags->model);
  app->add_option("--q0", flags->q0,
                  "Start configuration, rad (deg with --degrees), comma-separated, one entry per "
                  "joint; pi allowed: pi/6,2pi/3");
  app->add_option("--qd0", flags->qd0,
                  "Start joint rates, rad/s (deg/s with --degrees), comma-separated");
  app->add_option("--t-final", flags->t_final, "End of the time span [0, T], seconds, > 0")
      ->capture_default_str();
  flags->sampling.Add(app);
  AddTimeOptimalFlags(app, &flags->time_optimal);
  app->add_option("--rtol", flags->rtol, "Integrator relative tolerance per step, in (0, 1)")
      ->capture_default_str();
  app->add_option("--atol", flags->atol, "Integrator absolute tolerance per step, > 0")
      ->capture_default_str();
  app->add_option("--max-steps", flags->max_steps, "Cap on integrator steps, > 0")
      ->capture_default_str();
  app->add_option("--min-rcond", flags->min_rcond,
                  "Stop (outcome SINGULARITY) when the reciprocal condition number of g falls "
                  "below this, in (0, 1)")
      ->capture_default_str();
  app->add_option("--batch-size", flags->batch_size,
                  "Samples per streamed message, 1..4096; 0 = server default")
      ->capture_default_str();
  app->add_option("--rows", flags->rows,
                  "Table format: samples shown (evenly spaced, first and last included); 0 = all")
      ->capture_default_str();
  flags->figures.Add(app,
                     "Write an SVG figure: joint angles and rates vs time (paper Fig. 2/4/8), the "
                     "end-effector path with the joint-interpolation baseline (Fig. 3a vs 3b) and "
                     "the metric speed");
  AddBaselineFlag(app, &flags->baseline);
  app->add_flag("--print-request", flags->print_request,
                "Print the request as protobuf canonical JSON and exit without sending it");
  app->callback([flags, run]() { *run = [flags]() { return RunShoot(*flags); }; });
}

}  // namespace geodesic::cli
