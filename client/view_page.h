#pragma once
// The 3-D view of an answer as one self-contained HTML page (`shoot|solve --view FILE.html`,
// `geodesic view`): the arm drawn from its chain points at every sample (capsules; the collision
// spheres when the answer carries its geometry and body poses), the end-effector trace, the
// joint-interpolation baseline, the scene's obstacles, the minimum clearance, a time slider and
// the joint angles and rates against time. It opens offline: three.js and the viewer are inlined.
//
// The page is the template view_assets/page.html filled with the page's JSON (schema
// "geodesic.view/1", documented at the top of view_assets/viewer.js and in the README), three.js
// and viewer.js (view_assets.h). The Python package's ShootResult.view / SolveResult.view write
// the same page from the same files (geodesic_client/view.py).

#include <iosfwd>
#include <limits>
#include <optional>
#include <string>

#include "geodesic/v1/geodesic.pb.h"
#include "trajectory_data.h"

namespace geodesic::cli {

/// What the page says about the answer besides its samples (trajectory_data.h's Trajectory: t,
/// q, qd, qdd, ee, speed, chain points, body poses, joints and the baseline's end-effector path).
struct ViewAnswer {
  std::string kind;             ///< "shoot", "solve" or "configuration"
  std::string robot;            ///< ChainInfo.robot
  geodesic::v1::Metric metric;  ///< the request's
  std::string outcome;          ///< e.g. "CONVERGED", "COMPLETED"; "" for a configuration
  double length = std::numeric_limits<double>::quiet_NaN();    ///< NaN: unknown (null)
  double duration = std::numeric_limits<double>::quiet_NaN();  ///< s; NaN: none (null)
  /// Drawn when present: the obstacles (and the margin in the summary).
  std::optional<geodesic::v1::Scene> scene;
  /// Drawn when present and the samples carry body poses: the robot's collision spheres.
  std::optional<geodesic::v1::RobotGeometryInfo> geometry;
  /// Shown when present: the minimum clearance in the summary and marked in the scene.
  std::optional<geodesic::v1::Clearance> clearance;
};

/// The answer of a shot: outcome, length (metric speed × t_reached; NaN once retimed) and
/// duration (t_reached, or the time law's duration).
ViewAnswer ShootViewAnswer(const geodesic::v1::ShootSummary& summary,
                           const geodesic::v1::Metric& metric, const Trajectory& trajectory);
/// The answer of a two-point solve: outcome, length and duration.
ViewAnswer SolveViewAnswer(const geodesic::v1::TwoPointSummary& summary,
                           const geodesic::v1::Metric& metric);

/// The page's JSON: numbers as shortest round-trip decimals (null when not finite), the scene,
/// geometry and clearance in protobuf's JSON mapping with the proto field names, every '<'
/// written as \u003c so that the text can sit inside a <script> element.
std::string ViewPageJson(const Trajectory& trajectory, const ViewAnswer& answer);

/// The whole page.
std::string RenderViewPage(const Trajectory& trajectory, const ViewAnswer& answer);

/// The CLI's --view: writes RenderViewPage to path. On failure (no chain points, the file cannot
/// be written) prints "error: ..." to err and returns false; on success, when `report`, prints
/// "view written to PATH (N samples, K KiB)" to out.
bool WriteViewAndReport(const Trajectory& trajectory, const ViewAnswer& answer,
                        const std::string& path, bool report, std::ostream& out, std::ostream& err);

/// Help text of the CLI's --view flag.
inline constexpr const char* kViewFlagHelp =
    "Write an interactive 3-D view (one self-contained HTML file, opens offline): the arm at "
    "every sample, the end-effector trace and the joint-interpolation baseline, a time slider "
    "with play/pause, orbit and zoom, the summary, and the joint angles and rates against time";

}  // namespace geodesic::cli
