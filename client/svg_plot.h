#pragma once
// Hand-written SVG line plots: the paper's figures for one query (joint angles and rates against
// time, Fig. 2/4/8; the end-effector path with the joint-interpolation baseline, Fig. 3a/3b).
//
// Every data curve is a <polyline class="curve" data-series="..."> and every drawn pose of the
// arm a <polyline class="arm" data-pose="k"> (joints marked), so that tests and scripts can count
// and identify them; axes, ticks and legend swatches use other elements. The root element says
// which figure it is (data-figure="trajectory").

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "svg_util.h"  // XmlEscape, Px, WriteTextFile
#include "trajectory_data.h"

namespace geodesic::cli {

/// The figures' colour cycle (matplotlib's tab10): colour i modulo 10.
const char* PaletteColor(int i);

struct PlotSeries {
  std::string label;  ///< legend text
  std::string id;     ///< data-series attribute, e.g. "q0", "baseline-ee"
  std::vector<double> x, y;
  std::string color = "#1f77b4";
  bool dashed = false;
  /// "curve" (a data curve) or "arm" (a stick figure of the arm, drawn thicker with its joints
  /// marked, data-pose = pose). A series with an empty label stays out of the legend.
  std::string kind = "curve";
  int pose = -1;
  double opacity = 1.0;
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
  /// Points the axes include without drawing them (e.g. everywhere an animated arm reaches).
  std::vector<double> extent_x, extent_y;
};

/// Where a rendered panel's data went: the plot area (px) and the data range it shows.
struct PanelFrame {
  double px0 = 0, py0 = 0, pw = 1, ph = 1;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  double X(double x) const { return px0 + (x - x_lo) / (x_hi - x_lo) * pw; }
  double Y(double y) const { return py0 + ph - (y - y_lo) / (y_hi - y_lo) * ph; }
};

/// Draws one panel (frame, ticks, labels, clipped curves and arms, legend) at (ox, oy), width ×
/// height px, and returns its frame, so that callers can overlay more in its data coordinates.
PanelFrame RenderPanel(const PlotPanel& panel, double ox, double oy, double width, double height,
                       std::ostringstream& svg);

/// The start of an SVG document width × height px: the root element (with data-figure =
/// `figure` and `root_attributes`, e.g. ` data-frames="5"`), the shared definitions (the arm's
/// joint marker), a white background and the title. Close it with "</svg>\n".
std::string SvgDocumentStart(int width, int height, const std::string& title,
                             const std::string& figure, const std::string& root_attributes = "");

/// The attributes that draw an arm's stick figure (stroke, width, joint markers), for
/// <polyline class="arm" ...>.
std::string ArmStyle(double opacity);

/// `count` indices into n items, evenly spaced, first and last included (all when n <= count).
std::vector<size_t> EvenlySpacedIndices(size_t n, size_t count);

/// How the end effector is projected: planar arms in the x-y plane; spatial arms a top view (x-y)
/// and a side view (x-z).
struct EndEffectorView {
  const char* title;
  const char* y_label;
  int axis;         ///< the coordinate on the vertical axis (1: y, 2: z); x is horizontal
  const char* tag;  ///< data-series suffix ("", "-side")
};
std::vector<EndEffectorView> EndEffectorViews(bool spatial);

/// Poses of the arm drawn in the end-effector panels (when the samples carry chain points).
inline constexpr int kArmPoses = 8;

/// The arm's stick figure at `point` (its chain points) projected on `view`: class "arm",
/// data-pose = pose, no legend entry.
PlotSeries ArmPoseSeries(const TrajectoryPoint& point, const EndEffectorView& view, int pose,
                         double opacity);

/// Renders panels on a grid of `columns` columns, each panel_width × panel_height pixels, under
/// a figure title. Non-finite points split a curve rather than corrupt it.
std::string RenderSvg(const std::string& title, const std::vector<PlotPanel>& panels,
                      int columns = 2, int panel_width = 600, int panel_height = 420,
                      const std::string& figure = "plot");

/// The figure for a trajectory: joint angles, joint rates, metric speed against time and, when
/// the end effector is known, its path in the x-y plane with the baselines (if any) overlaid and,
/// when the samples carry chain points, the arm drawn at kArmPoses evenly spaced times (faint
/// first, strong last; in both projections for spatial arms); then the time law's panels
/// (svg_time_law.h). Curves: ExpectedCurveCount().
std::vector<PlotPanel> TrajectoryPanels(const Trajectory& trajectory);

/// Number of class="curve" polylines TrajectoryPanels() produces for this trajectory.
int ExpectedCurveCount(const Trajectory& trajectory);

/// Number of class="arm" polylines TrajectoryPanels() produces (kArmPoses per view, or one per
/// sample when there are fewer; 0 without chain points).
int ExpectedArmCount(const Trajectory& trajectory);

/// Writes RenderSvg(title, TrajectoryPanels(trajectory)) to path. On failure returns false and
/// sets *error ("cannot write plot.svg: No such file or directory").
bool WriteTrajectorySvg(const Trajectory& trajectory, const std::string& title,
                        const std::string& path, std::string* error);

}  // namespace geodesic::cli
