#include "svg_time_law.h"

#include <string>

namespace geodesic::cli {
namespace {

bool HasLimits(const std::vector<double>& limits, const Trajectory& trajectory) {
  return static_cast<int>(limits.size()) == trajectory.dof && !trajectory.points.empty();
}

bool HasAccelerations(const Trajectory& trajectory) {
  return static_cast<int>(trajectory.points.front().qdd.size()) == trajectory.dof;
}

// A dashed horizontal line at y over [x0, x1].
PlotSeries Band(const std::string& label, const std::string& id, double x0, double x1, double y) {
  return {label, id, {x0, x1}, {y, y}, "#444444", true};
}

// value(point, i) / limit[i] for every joint against t, with the band |ratio| <= 1.
template <class Value>
PlotPanel RatioPanel(const Trajectory& trajectory, const std::vector<double>& limit,
                     const std::string& title, const std::string& y_label,
                     const std::string& id_prefix, Value value) {
  PlotPanel panel;
  panel.title = title;
  panel.x_label = "t [s]";
  panel.y_label = y_label;
  for (int i = 0; i < trajectory.dof; ++i) {
    PlotSeries s{
        trajectory.JointName(i), id_prefix + std::to_string(i), {}, {}, PaletteColor(i), false};
    for (const TrajectoryPoint& p : trajectory.points) {
      s.x.push_back(p.t);
      s.y.push_back(value(p, i) / limit[static_cast<size_t>(i)]);
    }
    panel.series.push_back(std::move(s));
  }
  const double t0 = trajectory.points.front().t, t1 = trajectory.points.back().t;
  panel.series.push_back(Band("limit", id_prefix + "limit-upper", t0, t1, 1.0));
  panel.series.push_back(Band("", id_prefix + "limit-lower", t0, t1, -1.0));
  return panel;
}

bool HasPhasePlane(const Trajectory& trajectory) {
  const PhasePlaneData& p = trajectory.phase_plane;
  return !p.s.empty() && p.s.size() == p.sdot.size() && !p.grid_s.empty() &&
         p.grid_s.size() == p.velocity_limit.size() &&
         p.grid_s.size() == p.controllable_limit.size();
}

PlotPanel PhasePlanePanel(const PhasePlaneData& phase) {
  PlotPanel panel;
  panel.title = "Phase plane: path speed against path parameter";
  panel.x_label = "s";
  panel.y_label = "s\u0307 [1/s]";
  panel.series.push_back({"velocity limit", "phase-velocity-limit", phase.grid_s,
                          phase.velocity_limit, "#7f7f7f", true});
  panel.series.push_back({"controllable limit (reachable end)", "phase-controllable-limit",
                          phase.grid_s, phase.controllable_limit, PaletteColor(3), true});
  panel.series.push_back({"s\u0307(s) of the trajectory", "phase-profile", phase.s, phase.sdot,
                          PaletteColor(0), false});
  return panel;
}

}  // namespace

std::vector<PlotPanel> TimeLawPanels(const Trajectory& trajectory) {
  std::vector<PlotPanel> panels;
  if (HasLimits(trajectory.max_velocity, trajectory)) {
    panels.push_back(
        RatioPanel(trajectory, trajectory.max_velocity, "Joint rates against their limits",
                   "q\u0307\u1d62 / v\u1d62", "qd-ratio",
                   [](const TrajectoryPoint& p, int i) { return p.qd[static_cast<size_t>(i)]; }));
  }
  if (HasLimits(trajectory.max_acceleration, trajectory) && HasAccelerations(trajectory)) {
    panels.push_back(RatioPanel(
        trajectory, trajectory.max_acceleration, "Joint accelerations against their limits",
        "q\u0308\u1d62 / a\u1d62", "qdd-ratio",
        [](const TrajectoryPoint& p, int i) { return p.qdd[static_cast<size_t>(i)]; }));
  }
  if (HasPhasePlane(trajectory)) panels.push_back(PhasePlanePanel(trajectory.phase_plane));
  return panels;
}

int TimeLawCurveCount(const Trajectory& trajectory) {
  int count = 0;
  if (HasLimits(trajectory.max_velocity, trajectory)) count += trajectory.dof + 2;
  if (HasLimits(trajectory.max_acceleration, trajectory) && HasAccelerations(trajectory)) {
    count += trajectory.dof + 2;
  }
  if (HasPhasePlane(trajectory)) count += 3;
  return count;
}

}  // namespace geodesic::cli
