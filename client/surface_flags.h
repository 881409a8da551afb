#pragma once
// The surface-figure flags of the subcommands: `metric --surface`, `shoot`/`solve
// --plot-surface` (the figure itself: surface_figure.h).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_options.h"
#include "geodesic/v1/geodesic.grpc.pb.h"
#include "trajectory_data.h"

namespace geodesic::cli {

/// Adds `flag` ("--surface" or "--plot-surface") storing the SVG path in *path.
void AddSurfaceOption(CLI::App* app, const std::string& flag, bool with_geodesic,
                      std::string* path);

/// Draws the surface of the request's robot and metric with the trajectory's path (or, when it
/// is empty, the configuration q marked) into path. Prints a summary in table format. Returns
/// the exit code (0 when written).
int PlotSurface(const ConnectionOptions& connection, v1::GeodesicService::Stub& stub,
                const v1::Robot& robot, const v1::Metric& metric, const Trajectory& trajectory,
                const std::vector<double>& q, const std::string& title, const std::string& path);

}  // namespace geodesic::cli
