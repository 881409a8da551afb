#pragma once
// The panels of a time-optimal answer's figure (issue 12): each joint's rate and acceleration as
// a fraction of its limit, with the limit band at ±1, and the phase plane ṡ(s) under its limit
// curves. Every data curve and band is a class="curve" polyline with its own data-series.

#include <vector>

#include "svg_plot.h"
#include "trajectory_data.h"

namespace geodesic::cli {

/// Panels for the limits the trajectory carries (none when it has no limits: not time-optimal).
std::vector<PlotPanel> TimeLawPanels(const Trajectory& trajectory);

/// Number of curves TimeLawPanels() draws.
int TimeLawCurveCount(const Trajectory& trajectory);

}  // namespace geodesic::cli
