#include "svg_animate.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <vector>

#include "svg_plot.h"

namespace geodesic::cli {
namespace {

constexpr int kPanelWidth = 600, kPanelHeight = 520, kHeaderHeight = 64;

// Where each frame starts in one loop, in [0, 1]: proportional to the samples' times, or evenly
// spaced when the times do not increase strictly (keyTimes must).
std::vector<double> KeyTimes(const Trajectory& trajectory, const std::vector<size_t>& frames) {
  std::vector<double> keys(frames.size(), 0.0);
  if (frames.size() < 2) return keys;
  const double t0 = trajectory.points[frames.front()].t;
  const double span = trajectory.points[frames.back()].t - t0;
  bool increasing = span > 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    keys[k] = span > 0 ? (trajectory.points[frames[k]].t - t0) / span : 0.0;
    if (k > 0 && !(keys[k] > keys[k - 1] + 1e-9)) increasing = false;
  }
  if (!increasing) {
    for (size_t k = 0; k < frames.size(); ++k) {
      keys[k] = static_cast<double>(k) / static_cast<double>(frames.size() - 1);
    }
  }
  keys.front() = 0.0;
  keys.back() = 1.0;
  return keys;
}

std::string Fraction(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  return buf;
}

// The panel of one view: the end-effector trace, start and end marked, its axes wide enough for
// every pose of the arm.
PlotPanel TracePanel(const Trajectory& trajectory, const EndEffectorView& view) {
  PlotPanel panel;
  panel.title = view.title;
  panel.x_label = "x [m]";
  panel.y_label = view.y_label;
  panel.equal_aspect = true;
  panel.mark_endpoints = true;
  PlotSeries trace{"end-effector trace", std::string("ee") + view.tag, {}, {}, "#1f77b4", false};
  const auto axis = static_cast<size_t>(view.axis);
  for (const TrajectoryPoint& p : trajectory.points) {
    trace.x.push_back(p.ee[0]);
    trace.y.push_back(p.ee[axis]);
    for (const auto& c : p.chain) {
      panel.extent_x.push_back(c[0]);
      panel.extent_y.push_back(c[axis]);
    }
  }
  panel.series.push_back(std::move(trace));
  return panel;
}

// "x,y x,y ..." of the arm at `point` in the panel's pixels.
std::string ArmPoints(const TrajectoryPoint& point, const EndEffectorView& view,
                      const PanelFrame& frame) {
  const PlotSeries arm = ArmPoseSeries(point, view, 0, 1.0);
  std::string out;
  for (size_t i = 0; i < arm.x.size(); ++i) {
    if (i > 0) out += ' ';
    out += Px(frame.X(arm.x[i])) + ',' + Px(frame.Y(arm.y[i]));
  }
  return out;
}

std::string Loop(double seconds) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "dur=\"%.3fs\" repeatCount=\"indefinite\"", seconds);
  return buf;
}

void MovingArm(const Trajectory& trajectory, const EndEffectorView& view, const PanelFrame& frame,
               const std::vector<size_t>& frames, const std::vector<double>& keys, double seconds,
               std::ostringstream& svg) {
  svg << "<polyline class=\"arm\" data-pose=\"moving\" data-view=\"" << view.axis << "\" "
      << ArmStyle(1.0) << " points=\"" << ArmPoints(trajectory.points[frames.front()], view, frame)
      << "\">";
  if (frames.size() >= 2) {
    svg << "<animate attributeName=\"points\" calcMode=\"linear\" " << Loop(seconds)
        << " keyTimes=\"";
    for (size_t k = 0; k < keys.size(); ++k) svg << (k ? ";" : "") << Fraction(keys[k]);
    svg << "\" values=\"";
    for (size_t k = 0; k < frames.size(); ++k) {
      svg << (k ? ";" : "") << ArmPoints(trajectory.points[frames[k]], view, frame);
    }
    svg << "\"/>";
  }
  svg << "</polyline>\n";
}

// One text per frame, visible from its key time to the next one's.
void TimeReadout(const Trajectory& trajectory, const std::vector<size_t>& frames,
                 const std::vector<double>& keys, double seconds, int width,
                 std::ostringstream& svg) {
  const size_t n = frames.size();
  for (size_t k = 0; k < n; ++k) {
    char label[64];
    std::snprintf(label, sizeof(label), "t = %.3f s", trajectory.points[frames[k]].t);
    svg << "<text class=\"time\" data-frame=\"" << k << "\" x=\"" << width / 2
        << "\" y=\"54\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\""
        << " visibility=\"" << (k == 0 ? "visible" : "hidden") << "\">" << label;
    if (n >= 2) {
      std::string values, times;
      if (k == 0) {
        values = "visible;hidden";
        times = "0;" + Fraction(keys[1]);
      } else if (k + 1 == n) {
        values = "hidden;visible";
        times = "0;" + Fraction(keys[k]);
      } else {
        values = "hidden;visible;hidden";
        times = "0;" + Fraction(keys[k]) + ";" + Fraction(keys[k + 1]);
      }
      svg << "<animate attributeName=\"visibility\" calcMode=\"discrete\" " << Loop(seconds)
          << " values=\"" << values << "\" keyTimes=\"" << times << "\"/>";
    }
    svg << "</text>\n";
  }
}

double LoopSeconds(const Trajectory& trajectory, const AnimationOptions& options) {
  const double span = trajectory.points.back().t - trajectory.points.front().t;
  return std::clamp(span > 0 ? span : options.min_seconds, options.min_seconds,
                    options.max_seconds);
}

}  // namespace

int AnimationFrameCount(const Trajectory& trajectory, const AnimationOptions& options) {
  if (!trajectory.has_chain()) return 0;
  return static_cast<int>(std::min<size_t>(trajectory.points.size(),
                                           static_cast<size_t>(std::max(2, options.max_frames))));
}

std::string RenderTrajectoryAnimation(const Trajectory& trajectory, const std::string& title,
                                      const AnimationOptions& options) {
  if (!trajectory.has_chain() || !trajectory.has_end_effector()) return "";
  const std::vector<size_t> frames = EvenlySpacedIndices(
      trajectory.points.size(), static_cast<size_t>(AnimationFrameCount(trajectory, options)));
  const std::vector<double> keys = KeyTimes(trajectory, frames);
  const double seconds = LoopSeconds(trajectory, options);
  const std::vector<EndEffectorView> views = EndEffectorViews(trajectory.spatial);
  const int width = kPanelWidth * static_cast<int>(views.size());
  const int height = kHeaderHeight + kPanelHeight;

  char attributes[96];
  std::snprintf(attributes, sizeof(attributes), " data-frames=\"%zu\" data-seconds=\"%.3f\"",
                frames.size(), seconds);
  std::ostringstream svg;
  svg << SvgDocumentStart(width, height, title, "animation", attributes);
  for (size_t v = 0; v < views.size(); ++v) {
    const PanelFrame frame =
        RenderPanel(TracePanel(trajectory, views[v]), static_cast<double>(v) * kPanelWidth,
                    kHeaderHeight, kPanelWidth, kPanelHeight, svg);
    MovingArm(trajectory, views[v], frame, frames, keys, seconds, svg);
  }
  TimeReadout(trajectory, frames, keys, seconds, width, svg);
  svg << "</svg>\n";
  return svg.str();
}

bool WriteTrajectoryAnimation(const Trajectory& trajectory, const std::string& title,
                              const std::string& path, std::string* error) {
  const std::string svg = RenderTrajectoryAnimation(trajectory, title);
  if (svg.empty()) {
    *error = "cannot animate: the samples carry no chain points (the server did not send them)";
    return false;
  }
  return WriteTextFile(path, svg, error);
}

bool WriteAnimationAndReport(const Trajectory& trajectory, const std::string& title,
                             const std::string& path, bool report, std::ostream& out,
                             std::ostream& err) {
  std::string error;
  if (!WriteTrajectoryAnimation(trajectory, title, path, &error)) {
    err << "error: " << error << '\n';
    return false;
  }
  if (report) {
    out << "animation written to " << path << " (" << AnimationFrameCount(trajectory)
        << " frames)\n";
  }
  return true;
}

}  // namespace geodesic::cli
