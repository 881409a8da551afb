#pragma once
// Hand-written SVG line plots: the paper's figures for one query (joint angles and rates against
// time, Fig. 2/4/8; the end-effector path with the joint-interpolation baseline, Fig. 3a/3b).
//
// Every data curve is a <polyline class="curve" data-series="..."> so that tests and scripts can
// count and identify them; axes, ticks and legend swatches use other elements.

#include <string>
#include <vector>

#include "trajectory_data.h"

namespace geodesic::cli {

struct PlotSeries {
  std::string label;  ///< legend text
  std::string id;     ///< data-series attribute, e.g. "q0", "baseline-ee"
  std::vector<double> x, y;
  std::string color = "#1f77b4";
  bool dashed = false;
};

struct PlotPanel {
  std::string title;
  std::string x_label;  ///< with unit, e.g. "t [s]"
  std::string y_label;
  std::vector<PlotSeries> series;
  /// Same scale on both axes (for paths in the plane, so a straight line looks straight and
  /// circles look round).
  bool equal_aspect = false;
  /// The y range spans at least this fraction of the largest |y| (0: fit the data). A constant
  /// quantity then shows as a flat line instead of its rounding noise blown up to full height.
  double min_relative_y_span = 0.0;
  /// Circles at the first point of the first series ("start") and its last point ("end").
  bool mark_endpoints = false;
};

/// Renders panels on a grid of `columns` columns, each panel_width × panel_height pixels, under
/// a figure title. Non-finite points split a curve rather than corrupt it.
std::string RenderSvg(const std::string& title, const std::vector<PlotPanel>& panels,
                      int columns = 2, int panel_width = 600, int panel_height = 420);

/// The figure for a trajectory: joint angles, joint rates, metric speed against time and, when
/// the end effector is known, its path in the x-y plane with the baseline (if any) overlaid.
/// Curves: 2·dof + 1 (speed) + 1 (end-effector path, if known) + 1 (baseline, if given) + 1
/// (pseudo-inverse baseline, if given), the last three per projection.
std::vector<PlotPanel> TrajectoryPanels(const Trajectory& trajectory);

/// Number of class="curve" polylines TrajectoryPanels() produces for this trajectory.
int ExpectedCurveCount(const Trajectory& trajectory);

/// Writes RenderSvg(title, TrajectoryPanels(trajectory)) to path. On failure returns false and
/// sets *error ("cannot write plot.svg: No such file or directory").
bool WriteTrajectorySvg(const Trajectory& trajectory, const std::string& title,
                        const std::string& path, std::string* error);

}  // namespace geodesic::cli
