#include "svg_plot.h"

#include "svg_time_law.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "svg_util.h"

namespace geodesic::cli {
namespace {

constexpr const char* kArmColor = "#3a3a3a";

}  // namespace

std::string ArmStyle(double opacity) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", opacity);
  return std::string("fill=\"none\" stroke=\"") + kArmColor +
         "\" stroke-width=\"4\" stroke-linejoin=\"round\" stroke-linecap=\"round\" "
         "opacity=\"" +
         buf +
         "\" marker-start=\"url(#arm-joint)\" marker-mid=\"url(#arm-joint)\" "
         "marker-end=\"url(#arm-joint)\"";
}

std::vector<size_t> EvenlySpacedIndices(size_t n, size_t count) {
  std::vector<size_t> out;
  if (n == 0 || count == 0) return out;
  if (count == 1) return {n - 1};
  const size_t m = std::min(n, count);
  for (size_t k = 0; k < m; ++k) {
    out.push_back(static_cast<size_t>(std::llround(
        static_cast<double>(k) * static_cast<double>(n - 1) / static_cast<double>(m - 1))));
  }
  return out;
}

namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
  double span() const { return hi - lo; }
};

// Pads a data range by 5 % and gives flat or empty ranges a visible height, so that a constant
// curve (the metric speed of a geodesic) is drawn mid-panel instead of on the frame.
Range Padded(Range r) {
  if (r.empty()) return {-1.0, 1.0};
  if (r.span() <= 1e-12 * std::max(1.0, std::max(std::abs(r.lo), std::abs(r.hi)))) {
    const double half = std::max(1e-3, 0.05 * std::abs(r.lo));
    return {r.lo - half, r.hi + half};
  }
  const double pad = 0.05 * r.span();
  return {r.lo - pad, r.hi + pad};
}

// Ticks at 1, 2 or 5 times a power of ten, about `target` of them inside [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target, double* step_out) {
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  *step_out = step;
  return ticks;
}

std::string TickLabel(double v, double step) {
  // Enough decimals to tell neighbouring ticks apart, no more.
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[32];
  if (std::abs(v) >= 1e5 || (v != 0.0 && std::abs(v) < 1e-4)) {
    std::snprintf(buf, sizeof(buf), "%.3g", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  }
  return buf;
}

}  // namespace

PanelFrame RenderPanel(const PlotPanel& panel, double ox, double oy, double width, double height,
                       std::ostringstream& svg) {
  constexpr double kLeft = 78, kRight = 18, kTop = 34, kBottom = 52;
  const double pw = width - kLeft - kRight, ph = height - kTop - kBottom;
  const double px0 = ox + kLeft, py0 = oy + kTop;

  Range xr, yr;
  for (const PlotSeries& s : panel.series) {
    for (double v : s.x) xr.Add(v);
    for (double v : s.y) yr.Add(v);
  }
  for (double v : panel.extent_x) xr.Add(v);
  for (double v : panel.extent_y) yr.Add(v);
  if (panel.min_relative_y_span > 0.0 && !yr.empty()) {
    const double need = panel.min_relative_y_span * std::max(std::abs(yr.lo), std::abs(yr.hi));
    if (yr.span() < need) {
      const double mid = 0.5 * (yr.lo + yr.hi);
      yr = {mid - 0.5 * need, mid + 0.5 * need};
    }
  }
  xr = Padded(xr);
  yr = Padded(yr);
  if (panel.equal_aspect) {
    // One unit is the same number of pixels on both axes: widen the tighter axis around its
    // centre.
    const double scale = std::min(pw / xr.span(), ph / yr.span());
    const double xc = 0.5 * (xr.lo + xr.hi), yc = 0.5 * (yr.lo + yr.hi);
    xr = {xc - 0.5 * pw / scale, xc + 0.5 * pw / scale};
    yr = {yc - 0.5 * ph / scale, yc + 0.5 * ph / scale};
  }
  const PanelFrame frame{px0, py0, pw, ph, xr.lo, xr.hi, yr.lo, yr.hi};
  auto X = [&](double v) { return frame.X(v); };
  auto Y = [&](double v) { return frame.Y(v); };

  svg << "<g class=\"panel\">\n";
  svg << "<text x=\"" << Px(ox + width / 2) << "\" y=\"" << Px(oy + 22)
      << "\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\">"
      << XmlEscape(panel.title) << "</text>\n";
  svg << "<rect x=\"" << Px(px0) << "\" y=\"" << Px(py0) << "\" width=\"" << Px(pw)
      << "\" height=\"" << Px(ph) << "\" fill=\"white\" stroke=\"#333\"/>\n";

  double xstep = 1, ystep = 1;
  for (double t : NiceTicks(xr.lo, xr.hi, 6, &xstep)) {
    const double x = X(t);
    svg << "<line x1=\"" << Px(x) << "\" y1=\"" << Px(py0) << "\" x2=\"" << Px(x) << "\" y2=\""
        << Px(py0 + ph) << "\" stroke=\"#e5e5e5\"/>\n";
    svg << "<text x=\"" << Px(x) << "\" y=\"" << Px(py0 + ph + 17)
        << "\" text-anchor=\"middle\" font-size=\"12\">" << TickLabel(t, xstep) << "</text>\n";
  }
  for (double t : NiceTicks(yr.lo, yr.hi, 6, &ystep)) {
    const double y = Y(t);
    svg << "<line x1=\"" << Px(px0) << "\" y1=\"" << Px(y) << "\" x2=\"" << Px(px0 + pw)
        << "\" y2=\"" << Px(y) << "\" stroke=\"#e5e5e5\"/>\n";
    svg << "<text x=\"" << Px(px0 - 6) << "\" y=\"" << Px(y + 4)
        << "\" text-anchor=\"end\" font-size=\"12\">" << TickLabel(t, ystep) << "</text>\n";
  }
  svg << "<text x=\"" << Px(px0 + pw / 2) << "\" y=\"" << Px(oy + height - 12)
      << "\" text-anchor=\"middle\" font-size=\"14\">" << XmlEscape(panel.x_label) << "</text>\n";
  const double ylx = ox + 18, yly = py0 + ph / 2;
  svg << "<text x=\"" << Px(ylx) << "\" y=\"" << Px(yly) << "\" text-anchor=\"middle\" "
      << "font-size=\"14\" transform=\"rotate(-90 " << Px(ylx) << ' ' << Px(yly) << ")\">"
      << XmlEscape(panel.y_label) << "</text>\n";

  // Curves, clipped to the plot area.
  static int clip_counter = 0;
  const std::string clip_id = "clip" + std::to_string(++clip_counter);
  svg << "<clipPath id=\"" << clip_id << "\"><rect x=\"" << Px(px0) << "\" y=\"" << Px(py0)
      << "\" width=\"" << Px(pw) << "\" height=\"" << Px(ph) << "\"/></clipPath>\n";
  svg << "<g clip-path=\"url(#" << clip_id << ")\">\n";
  for (const PlotSeries& s : panel.series) {
    if (s.kind == "arm") {
      svg << "<polyline class=\"arm\" data-pose=\"" << s.pose << "\" " << ArmStyle(s.opacity)
          << " points=\"";
    } else {
      svg << "<polyline class=\"curve\" data-series=\"" << XmlEscape(s.id) << "\" fill=\"none\" "
          << "stroke=\"" << s.color << "\" stroke-width=\"2\""
          << (s.dashed ? " stroke-dasharray=\"7 5\"" : "") << " points=\"";
    }
    const size_t m = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < m; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      svg << Px(X(s.x[i])) << ',' << Px(Y(s.y[i])) << ' ';
    }
    svg << "\"/>\n";
  }
  svg << "</g>\n";
  if (panel.mark_endpoints && !panel.series.empty() && !panel.series[0].x.empty()) {
    // Labels go towards the panel centre so that they stay inside the plot area.
    const PlotSeries& s = panel.series[0];
    auto mark = [&](double x, double y, const char* color, const char* text) {
      const bool right = x > px0 + pw / 2, low = y > py0 + ph / 2;
      svg << "<circle cx=\"" << Px(x) << "\" cy=\"" << Px(y) << "\" r=\"5\" fill=\"" << color
          << "\"/>\n<text x=\"" << Px(right ? x - 8 : x + 8) << "\" y=\""
          << Px(low ? y - 8 : y + 16) << "\" text-anchor=\"" << (right ? "end" : "start")
          << "\" font-size=\"12\">" << text << "</text>\n";
    };
    mark(X(s.x.front()), Y(s.y.front()), "#2ca02c", "start");
    mark(X(s.x.back()), Y(s.y.back()), "#d62728", "end");
  }

  // Legend in the corner of the plot area that hides the fewest data points.
  std::vector<const PlotSeries*> legend;
  size_t longest = 0;
  for (const PlotSeries& s : panel.series) {
    if (s.label.empty()) continue;
    legend.push_back(&s);
    longest = std::max(longest, s.label.size());
  }
  const double lw = 44 + 7.0 * static_cast<double>(longest), lh = 8 + 18.0 * legend.size();
  const double corners[4][2] = {{px0 + pw - lw - 8, py0 + 8},
                                {px0 + 8, py0 + 8},
                                {px0 + pw - lw - 8, py0 + ph - lh - 8},
                                {px0 + 8, py0 + ph - lh - 8}};
  int best = 0;
  long best_hidden = -1;
  for (int c = 0; c < 4; ++c) {
    long hidden = 0;
    for (const PlotSeries& s : panel.series) {
      const size_t m = std::min(s.x.size(), s.y.size());
      for (size_t i = 0; i < m; ++i) {
        const double x = X(s.x[i]), y = Y(s.y[i]);
        if (x >= corners[c][0] - 12 && x <= corners[c][0] + lw + 12 && y >= corners[c][1] - 12 &&
            y <= corners[c][1] + lh + 12) {
          ++hidden;
        }
      }
    }
    if (best_hidden < 0 || hidden < best_hidden) {
      best = c;
      best_hidden = hidden;
    }
  }
  const double lx = corners[best][0], ly = corners[best][1];
  svg << "<g class=\"legend\"><rect x=\"" << Px(lx) << "\" y=\"" << Px(ly) << "\" width=\""
      << Px(lw) << "\" height=\"" << Px(lh)
      << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n";
  for (size_t i = 0; i < legend.size(); ++i) {
    const PlotSeries& s = *legend[i];
    const double y = ly + 16 + 18.0 * static_cast<double>(i);
    svg << "<line x1=\"" << Px(lx + 6) << "\" y1=\"" << Px(y - 4) << "\" x2=\"" << Px(lx + 32)
        << "\" y2=\"" << Px(y - 4) << "\" stroke=\"" << s.color << "\" stroke-width=\""
        << (s.kind == "arm" ? 4 : 2) << "\"" << (s.dashed ? " stroke-dasharray=\"7 5\"" : "")
        << "/>\n";
    svg << "<text x=\"" << Px(lx + 38) << "\" y=\"" << Px(y) << "\" font-size=\"12\">"
        << XmlEscape(s.label) << "</text>\n";
  }
  svg << "</g>\n</g>\n";
  return frame;
}

std::string SvgDocumentStart(int width, int height, const std::string& title,
                             const std::string& figure, const std::string& root_attributes) {
  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << ' ' << height << "\" data-figure=\"" << XmlEscape(figure)
      << '"' << root_attributes << " font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  // The arm's joints: a dot at every vertex of its polyline (follows animated points too).
  svg << "<defs><marker id=\"arm-joint\" viewBox=\"-5 -5 10 10\" markerWidth=\"9\" "
      << "markerHeight=\"9\" markerUnits=\"userSpaceOnUse\" refX=\"0\" refY=\"0\">"
      << "<circle r=\"4\" fill=\"" << kArmColor << "\"/></marker></defs>\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << width / 2 << "\" y=\"27\" text-anchor=\"middle\" font-size=\"18\">"
      << XmlEscape(title) << "</text>\n";
  return svg.str();
}

const char* PaletteColor(int i) {
  return kPalette[((i % kPaletteSize) + kPaletteSize) % kPaletteSize];
}

std::string RenderSvg(const std::string& title, const std::vector<PlotPanel>& panels, int columns,
                      int panel_width, int panel_height, const std::string& figure) {
  columns = std::max(1, columns);
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  const int title_height = 40;
  const int width = columns * panel_width;
  const int height = title_height + std::max(1, rows) * panel_height;
  std::ostringstream svg;
  svg << SvgDocumentStart(width, height, title, figure);
  for (size_t i = 0; i < panels.size(); ++i) {
    const int col = static_cast<int>(i) % columns, row = static_cast<int>(i) / columns;
    RenderPanel(panels[i], col * panel_width, title_height + row * panel_height, panel_width,
                panel_height, svg);
  }
  svg << "</svg>\n";
  return svg.str();
}

namespace {

// A baseline's end-effector path in one projection (dashed); none when it is empty.
void AddPathOverlay(const std::vector<std::array<double, 3>>& points, const char* label,
                    const std::string& id, const char* color, int axis, PlotPanel* panel) {
  if (points.empty()) return;
  PlotSeries series{label, id, {}, {}, color, true};
  for (const auto& e : points) {
    series.x.push_back(e[0]);
    series.y.push_back(e[static_cast<size_t>(axis)]);
  }
  panel->series.push_back(std::move(series));
}

PlotPanel MakePanel(std::string title, std::string x_label, std::string y_label) {
  PlotPanel panel;
  panel.title = std::move(title);
  panel.x_label = std::move(x_label);
  panel.y_label = std::move(y_label);
  return panel;
}

// The arm at kArmPoses evenly spaced samples, faint (first) to strong (last), the first one
// labelled for the legend.
void AddArmPoses(const Trajectory& trajectory, const EndEffectorView& view, PlotPanel* panel) {
  if (!trajectory.has_chain()) return;
  const std::vector<size_t> poses = EvenlySpacedIndices(trajectory.points.size(), kArmPoses);
  for (size_t k = 0; k < poses.size(); ++k) {
    const double strength =
        poses.size() > 1 ? static_cast<double>(k) / static_cast<double>(poses.size() - 1) : 1.0;
    PlotSeries arm =
        ArmPoseSeries(trajectory.points[poses[k]], view, static_cast<int>(k), 0.2 + 0.8 * strength);
    if (k == 0) arm.label = "arm at " + std::to_string(poses.size()) + " times (faint: early)";
    panel->series.push_back(std::move(arm));
  }
}

}  // namespace

std::vector<PlotPanel> TrajectoryPanels(const Trajectory& trajectory) {
  const int n = trajectory.dof;
  std::vector<double> t;
  for (const TrajectoryPoint& p : trajectory.points) t.push_back(p.t);

  PlotPanel angles = MakePanel("Joint angles", "t [s]", "joint angle q [rad]");
  PlotPanel rates = MakePanel("Joint rates", "t [s]", "joint rate q\u0307 [rad/s]");
  for (int i = 0; i < n; ++i) {
    const std::string name = trajectory.JointName(i);
    PlotSeries q{"q" + std::to_string(i) + " (" + name + ")",
                 "q" + std::to_string(i),
                 t,
                 {},
                 kPalette[i % kPaletteSize],
                 false};
    PlotSeries qd{"qd" + std::to_string(i) + " (" + name + ")",
                  "qd" + std::to_string(i),
                  t,
                  {},
                  kPalette[i % kPaletteSize],
                  false};
    for (const TrajectoryPoint& p : trajectory.points) {
      q.y.push_back(p.q[i]);
      qd.y.push_back(p.qd[i]);
    }
    angles.series.push_back(std::move(q));
    rates.series.push_back(std::move(qd));
  }
  std::vector<PlotPanel> panels = {std::move(angles), std::move(rates)};

  if (trajectory.has_end_effector()) {
    for (const EndEffectorView& view : EndEffectorViews(trajectory.spatial)) {
      PlotPanel path = MakePanel(view.title, "x [m]", view.y_label);
      path.equal_aspect = true;
      path.mark_endpoints = true;
      PlotSeries geo{"geodesic", std::string("ee") + view.tag, {}, {}, kPalette[0], false};
      for (const TrajectoryPoint& p : trajectory.points) {
        geo.x.push_back(p.ee[0]);
        geo.y.push_back(p.ee[static_cast<size_t>(view.axis)]);
      }
      path.series.push_back(std::move(geo));
      AddPathOverlay(trajectory.baseline_ee, "joint interpolation (baseline)",
                     std::string("baseline-ee") + view.tag, kPalette[3], view.axis, &path);
      AddPathOverlay(trajectory.pinv_ee, "pseudo-inverse (Lagrange, Fig. 9b)",
                     std::string("pinv-ee") + view.tag, kPalette[2], view.axis, &path);
      AddArmPoses(trajectory, view, &path);
      panels.push_back(std::move(path));
    }
  }

  PlotPanel speed = MakePanel("Metric speed (constant along a geodesic)", "t [s]",
                              "\u221a(q\u0307\u1d40 g(q) q\u0307)");
  speed.min_relative_y_span = 0.02;
  PlotSeries s{"metric speed", "speed", t, {}, kPalette[4], false};
  for (const TrajectoryPoint& p : trajectory.points) s.y.push_back(p.speed);
  speed.series.push_back(std::move(s));
  panels.push_back(std::move(speed));
  for (PlotPanel& panel : TimeLawPanels(trajectory)) panels.push_back(std::move(panel));
  return panels;
}

std::vector<EndEffectorView> EndEffectorViews(bool spatial) {
  if (!spatial) return {{"End-effector path", "y [m]", 1, ""}};
  return {{"End-effector path, top view (x-y)", "y [m]", 1, ""},
          {"End-effector path, side view (x-z)", "z [m]", 2, "-side"}};
}

PlotSeries ArmPoseSeries(const TrajectoryPoint& point, const EndEffectorView& view, int pose,
                         double opacity) {
  PlotSeries arm{"", "arm", {}, {}, kArmColor, false};
  arm.kind = "arm";
  arm.pose = pose;
  arm.opacity = opacity;
  for (const auto& c : point.chain) {
    arm.x.push_back(c[0]);
    arm.y.push_back(c[static_cast<size_t>(view.axis)]);
  }
  return arm;
}

int ExpectedArmCount(const Trajectory& trajectory) {
  if (!trajectory.has_end_effector() || !trajectory.has_chain()) return 0;
  const int views = trajectory.spatial ? 2 : 1;
  return views * static_cast<int>(std::min<size_t>(trajectory.points.size(), kArmPoses));
}

int ExpectedCurveCount(const Trajectory& trajectory) {
  int count = 2 * trajectory.dof + 1;
  const int views = trajectory.spatial ? 2 : 1;
  if (trajectory.has_end_effector()) {
    count += views *
             (1 + (trajectory.baseline_ee.empty() ? 0 : 1) + (trajectory.pinv_ee.empty() ? 0 : 1));
  }
  return count + TimeLawCurveCount(trajectory);
}

bool WriteTrajectorySvg(const Trajectory& trajectory, const std::string& title,
                        const std::string& path, std::string* error) {
  return WriteTextFile(
      path, RenderSvg(title, TrajectoryPanels(trajectory), 2, 600, 420, "trajectory"), error);
}

}  // namespace geodesic::cli
