#include "trajectory_output.h"

#include <iostream>

#include "proto_output.h"
#include "rpc_error.h"
#include "surface_flags.h"
#include "svg_animate.h"
#include "svg_plot.h"
#include "time_law_flags.h"

namespace geodesic::cli {

void FigureFlags::Add(CLI::App* app, const std::string& plot_help) {
  app->add_option("--plot", plot, plot_help);
  app->add_option("--animate", animate, kAnimateFlagHelp);
  AddSurfaceOption(app, "--plot-surface", true, &plot_surface);
  app->add_option("--view", view, kViewFlagHelp);
}

void WriteTrajectoryOutput(OutputFormat format, const Trajectory& trajectory,
                           const std::string& heading, const SummaryLines& summary,
                           const v1::TimeLaw& time_law, int rows, std::ostream& out) {
  switch (format) {
    case OutputFormat::kCsv:
      WriteTrajectoryCsv(trajectory, out);
      return;
    case OutputFormat::kJointTrajectory:
      WriteJointTrajectoryJson(trajectory, out);
      return;
    case OutputFormat::kTable:
      out << heading << '\n';
      WriteSummary(summary, out);
      out << '\n';
      WriteActiveConstraints(time_law, trajectory, out);
      WriteTrajectoryTable(trajectory, rows, out);
      return;
    case OutputFormat::kJson:
      return;
  }
}

int WriteFigures(const FigureFlags& figures, const Trajectory& trajectory, const std::string& title,
                 const std::string& query, const ConnectionOptions& connection,
                 v1::GeodesicService::Stub& stub, const v1::Robot& robot, const v1::Metric& metric,
                 const ViewAnswer& answer) {
  if (trajectory.points.empty()) return kExitOk;
  const bool table = connection.format == OutputFormat::kTable;
  int code = kExitOk;
  if (!figures.plot.empty()) {
    std::string error;
    if (!WriteTrajectorySvg(trajectory, title, figures.plot, &error)) {
      std::cerr << "error: " << error << '\n';
      code = kExitOutputError;
    } else if (table) {
      std::cout << "plot written to " << figures.plot << " (" << ExpectedCurveCount(trajectory)
                << " curves)\n";
    }
  }
  if (!figures.animate.empty() &&
      !WriteAnimationAndReport(trajectory, title, figures.animate, table, std::cout, std::cerr)) {
    code = kExitOutputError;
  }
  if (!figures.plot_surface.empty()) {
    const int surface = PlotSurface(connection, stub, robot, metric, trajectory, {},
                                    "Riemannian surface (Fig. 5): " + query, figures.plot_surface);
    if (surface != kExitOk) code = surface;
  }
  if (!figures.view.empty() &&
      !WriteViewAndReport(trajectory, answer, figures.view, table, std::cout, std::cerr)) {
    code = kExitOutputError;
  }
  return code;
}

}  // namespace geodesic::cli
