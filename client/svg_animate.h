#pragma once
// An animated SVG of the arm moving along a trajectory (SMIL, no script; loops): per projection
// of the end effector (svg_plot.h's EndEffectorViews) a panel with the end-effector trace
// (<polyline class="curve" data-series="ee...">) and the arm (<polyline class="arm"
// data-pose="moving">, its points animated through every frame), and a time readout above: one
// <text class="time" data-frame="k"> per frame, each visible only during its frame.
//
// The root element carries data-figure="animation", data-frames (frames) and data-seconds (one
// loop's playing time). Without SMIL (or at time 0) the figure shows the first frame.

#include <ostream>
#include <string>

#include "trajectory_data.h"

namespace geodesic::cli {

struct AnimationOptions {
  /// At most this many frames (evenly spaced samples, first and last included).
  int max_frames = 200;
  /// One loop plays in the trajectory's own time, clamped to [min_seconds, max_seconds].
  double min_seconds = 2.0, max_seconds = 20.0;
};

/// Frames of the animation: min(samples, options.max_frames); 0 without chain points.
int AnimationFrameCount(const Trajectory& trajectory, const AnimationOptions& options = {});

/// The animation's SVG. Requires trajectory.has_chain() and has_end_effector(); otherwise returns
/// an empty string.
std::string RenderTrajectoryAnimation(const Trajectory& trajectory, const std::string& title,
                                      const AnimationOptions& options = {});

/// Writes RenderTrajectoryAnimation to path. On failure (no chain points in the samples, or the
/// file cannot be written) returns false and sets *error.
bool WriteTrajectoryAnimation(const Trajectory& trajectory, const std::string& title,
                              const std::string& path, std::string* error);

/// The CLI's --animate: writes the animation to path; on failure prints "error: ..." to err and
/// returns false; on success, when `report`, prints "animation written to PATH (N frames)" to out.
bool WriteAnimationAndReport(const Trajectory& trajectory, const std::string& title,
                             const std::string& path, bool report, std::ostream& out,
                             std::ostream& err);

/// Help text of the CLI's --animate flag.
inline constexpr const char* kAnimateFlagHelp =
    "Write an animated SVG (SMIL, no script; loops) of the arm moving along the trajectory, with "
    "the end-effector trace and a time readout; spatial arms in a top and a side view";

}  // namespace geodesic::cli
