#pragma once
// What `shoot` and `solve` do with a streamed trajectory once it is complete: write it in the
// chosen format (csv, joint-trajectory, or the table with its summary) and the figures asked for
// (--plot, --animate, --plot-surface, --view). JSON is written message by message while streaming.

#include <iosfwd>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_options.h"
#include "geodesic/v1/geodesic.grpc.pb.h"
#include "output_format.h"
#include "trajectory_data.h"
#include "view_page.h"

namespace geodesic::cli {

/// The figure flags shared by shoot and solve.
struct FigureFlags {
  std::string plot, animate, plot_surface, view;

  /// Adds --plot (with its help text), --animate, --plot-surface and --view.
  void Add(CLI::App* app, const std::string& plot_help);
  /// The figures draw the arm: the samples must carry chain points.
  bool DrawArm() const { return !plot.empty() || !animate.empty() || !view.empty(); }
  /// The figures draw the joint-interpolation baseline.
  bool DrawBaseline() const { return !plot.empty() || !view.empty(); }
};

/// Writes `trajectory` to out in `format`. Table: `heading`, the summary lines, the time law's
/// active-constraint table, then `rows` samples. JSON: nothing (already streamed).
void WriteTrajectoryOutput(OutputFormat format, const Trajectory& trajectory,
                           const std::string& heading, const SummaryLines& summary,
                           const v1::TimeLaw& time_law, int rows, std::ostream& out);

/// Writes the figures asked for, titled `title` (the surface: after the request's robot and
/// metric; the 3-D view: with `answer`); reports each in table format. Returns kExitOk, or the
/// exit code of the last figure that could not be written.
int WriteFigures(const FigureFlags& figures, const Trajectory& trajectory, const std::string& title,
                 const std::string& query, const ConnectionOptions& connection,
                 v1::GeodesicService::Stub& stub, const v1::Robot& robot, const v1::Metric& metric,
                 const ViewAnswer& answer);

}  // namespace geodesic::cli
