#include "svg_surface.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "svg_util.h"

namespace geodesic::cli {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kWidth = 900;
constexpr double kTop = 50, kPlotHeight = 560, kMargin = 30;
constexpr int kFacetsAround = 48, kFacetsAlong = 40;  // per full turn / per 2π of θ2
constexpr int kTheta1Lines = 12, kTheta2LinesPerSheet = 7, kLineRefine = 4;
constexpr int kCaptionChars = 120;

using Vec3 = std::array<double, 3>;
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Unit(const Vec3& a) {
  const double n = std::sqrt(Dot(a, a));
  return n > 0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : Vec3{0, 0, 0};
}

std::string Num(double v, int digits = 4) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

// Four decimals, without "-0.0000".
std::string Fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4f", std::abs(v) < 5e-5 ? 0.0 : v);
  return buf;
}

// An orthographic (axonometric) view from azimuth 35° and the given elevation; depth grows
// towards the eye.
struct View {
  Vec3 u, w, eye;
  double scale = 1.0, ox = 0.0, oy = 0.0;
  explicit View(double elevation_deg = 25.0) {
    const double az = 35.0 * kPi / 180.0, el = elevation_deg * kPi / 180.0;
    eye = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    u = {-std::sin(az), std::cos(az), 0.0};
    w = Cross(eye, u);
  }
  double Sx(const Vec3& p) const { return ox + scale * Dot(p, u); }
  double Sy(const Vec3& p) const { return oy - scale * Dot(p, w); }
  double Depth(const Vec3& p) const { return Dot(p, eye); }
};

struct Facet {
  std::array<Vec3, 4> corners;
  int sheet = 0;
  double depth = 0.0;
  double light = 1.0;
};

// Screen-space triangles with depth, for the hidden-line test.
struct Triangle {
  double x[3], y[3], d[3];
  double xmin, xmax, ymin, ymax;
};

bool Covers(const Triangle& t, double x, double y, double depth, double eps) {
  if (x < t.xmin || x > t.xmax || y < t.ymin || y > t.ymax) return false;
  const double det = (t.y[1] - t.y[2]) * (t.x[0] - t.x[2]) + (t.x[2] - t.x[1]) * (t.y[0] - t.y[2]);
  if (std::abs(det) < 1e-12) return false;
  const double a = ((t.y[1] - t.y[2]) * (x - t.x[2]) + (t.x[2] - t.x[1]) * (y - t.y[2])) / det;
  const double b = ((t.y[2] - t.y[0]) * (x - t.x[2]) + (t.x[0] - t.x[2]) * (y - t.y[2])) / det;
  const double c = 1.0 - a - b;
  if (a < -1e-9 || b < -1e-9 || c < -1e-9) return false;
  return a * t.d[0] + b * t.d[1] + c * t.d[2] > depth + eps;
}

// A line on the surface: its 3-D points (runs broken where it leaves a sheet).
struct Line {
  std::string attributes;  // data-grid=... data-line=...
  std::vector<std::vector<Vec3>> runs;
};

std::vector<std::string> Wrap(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > kCaptionChars) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string Rgb(const int base[3], double light) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", static_cast<int>(base[0] * light),
                static_cast<int>(base[1] * light), static_cast<int>(base[2] * light));
  return buf;
}

class Renderer {
 public:
  Renderer(const SurfaceEmbedding& s, const SurfaceFigure& f, SurfaceSvgStats* stats)
      : surface_(s), figure_(f), stats_(stats) {}
  std::string Render();

 private:
  void ChooseTheta1Range();
  void BuildFacets();
  void BuildLines();
  void Fit();
  bool Hidden(const Vec3& p) const;
  void EmitLine(const std::vector<Vec3>& run, const std::string& attributes,
                const std::string& visible_style, const std::string& hidden_style,
                std::ostringstream& svg) const;

  const SurfaceEmbedding& surface_;
  const SurfaceFigure& figure_;
  SurfaceSvgStats* stats_;
  View view_;
  double t1_lo_ = 0.0, t1_hi_ = 0.0;
  std::vector<Facet> facets_;
  std::vector<Triangle> triangles_;
  std::vector<Line> grid_;
  SurfaceCurve curve_;
  double eps_ = 0.0;
  bool flat_ = false;  ///< z constant: all sheets in one plane
};

void Renderer::ChooseTheta1Range() {
  // Centred on the geodesic (or the marked point) so that it lies on the drawn sheet.
  double centre = 0.0;
  if (!figure_.curve_theta1.empty()) {
    const auto [lo, hi] =
        std::minmax_element(figure_.curve_theta1.begin(), figure_.curve_theta1.end());
    if (std::isfinite(*lo) && std::isfinite(*hi)) centre = 0.5 * (*lo + *hi);
  } else if (figure_.has_point && std::isfinite(figure_.point_theta1)) {
    centre = figure_.point_theta1;
  }
  t1_lo_ = centre - 0.5 * surface_.theta1_span();
  t1_hi_ = centre + 0.5 * surface_.theta1_span();
}

void Renderer::BuildFacets() {
  const Vec3 light =
      Unit({view_.eye[0] - 0.3 * view_.u[0], view_.eye[1] - 0.3 * view_.u[1], view_.eye[2] + 0.8});
  for (size_t s = 0; s < surface_.sheets().size(); ++s) {
    const Sheet& sheet = surface_.sheets()[s];
    const int along = std::max(
        12, static_cast<int>(std::lround(kFacetsAlong * (sheet.hi - sheet.lo) / (2 * kPi))));
    std::vector<MeridianPoint> meridian(static_cast<size_t>(along + 1));
    for (int j = 0; j <= along; ++j) {
      // The sheet's own ends: no wrapping (a periodic sheet's end is its start + 2π).
      const double x = sheet.lo + (sheet.hi - sheet.lo) * j / along;
      surface_.Meridian(std::min(x, sheet.hi - 1e-12 * (sheet.hi - sheet.lo)),
                        &meridian[static_cast<size_t>(j)]);
    }
    for (int i = 0; i < kFacetsAround; ++i) {
      const double a = t1_lo_ + (t1_hi_ - t1_lo_) * i / kFacetsAround;
      const double b = t1_lo_ + (t1_hi_ - t1_lo_) * (i + 1) / kFacetsAround;
      for (int j = 0; j < along; ++j) {
        Facet f;
        f.sheet = static_cast<int>(s);
        const MeridianPoint& m0 = meridian[static_cast<size_t>(j)];
        const MeridianPoint& m1 = meridian[static_cast<size_t>(j) + 1];
        f.corners = {surface_.Point(a, m0), surface_.Point(b, m0), surface_.Point(b, m1),
                     surface_.Point(a, m1)};
        const Vec3 n =
            Unit(Cross(Sub(f.corners[2], f.corners[0]), Sub(f.corners[3], f.corners[1])));
        f.light = 0.35 + 0.65 * std::abs(Dot(n, light));
        for (const Vec3& c : f.corners) f.depth += 0.25 * view_.Depth(c);
        facets_.push_back(f);
      }
    }
  }
  // Sheets that overlap in one plane (the arc-length disc, elbow up over elbow down) cannot be
  // ordered by depth: there the later sheet is drawn over the earlier one.
  std::sort(facets_.begin(), facets_.end(), [&](const Facet& a, const Facet& b) {
    if (flat_ && a.sheet != b.sheet) return a.sheet < b.sheet;
    return a.depth < b.depth;
  });
}

void Renderer::BuildLines() {
  const int t1_lines = surface_.full_turn() ? kTheta1Lines : kTheta1Lines + 1;
  for (int i = 0; i < t1_lines; ++i) {
    const double t1 = t1_lo_ + (t1_hi_ - t1_lo_) * i / kTheta1Lines;
    Line line{"data-grid=\"theta1\" data-line=\"" + std::to_string(i) + "\"", {}};
    for (const Sheet& sheet : surface_.sheets()) {
      const int n = kLineRefine * kFacetsAlong;
      std::vector<Vec3> run;
      for (int j = 0; j <= n; ++j) {
        MeridianPoint m;
        const double x = sheet.lo + (sheet.hi - sheet.lo) * j / n;
        if (surface_.Meridian(std::min(x, sheet.hi - 1e-12 * (sheet.hi - sheet.lo)), &m)) {
          run.push_back(surface_.Point(t1, m));
        }
      }
      line.runs.push_back(std::move(run));
    }
    grid_.push_back(std::move(line));
  }
  stats_->theta1_lines = t1_lines;
  int index = 0;
  for (const Sheet& sheet : surface_.sheets()) {
    for (int j = 0; j < kTheta2LinesPerSheet; ++j) {
      const double x = sheet.lo + (sheet.hi - sheet.lo) * j / (kTheta2LinesPerSheet - 1);
      MeridianPoint m;
      if (!surface_.Meridian(std::min(x, sheet.hi - 1e-12 * (sheet.hi - sheet.lo)), &m)) continue;
      Line line{"data-grid=\"theta2\" data-line=\"" + std::to_string(index++) + "\"", {{}}};
      const int n = kLineRefine * kFacetsAround;
      for (int i = 0; i <= n; ++i) {
        line.runs[0].push_back(surface_.Point(t1_lo_ + (t1_hi_ - t1_lo_) * i / n, m));
      }
      grid_.push_back(std::move(line));
    }
  }
  stats_->theta2_lines = index;
  curve_ = MapCurve(surface_, figure_.curve_theta1, figure_.curve_theta2);
  stats_->curve_points = curve_.points();
  stats_->curve_dropped = curve_.dropped;
}

void Renderer::Fit() {
  double xlo = kInf, xhi = -kInf, ylo = kInf, yhi = -kInf;
  double dlo = kInf, dhi = -kInf;
  for (const Facet& f : facets_) {
    for (const Vec3& c : f.corners) {
      xlo = std::min(xlo, Dot(c, view_.u));
      xhi = std::max(xhi, Dot(c, view_.u));
      ylo = std::min(ylo, Dot(c, view_.w));
      yhi = std::max(yhi, Dot(c, view_.w));
      dlo = std::min(dlo, view_.Depth(c));
      dhi = std::max(dhi, view_.Depth(c));
    }
  }
  const double pw = kWidth - 2 * kMargin, ph = kPlotHeight;
  const double span_x = std::max(xhi - xlo, 1e-9), span_y = std::max(yhi - ylo, 1e-9);
  view_.scale = std::min(pw / span_x, ph / span_y);
  view_.ox = kWidth / 2.0 - view_.scale * 0.5 * (xlo + xhi);
  view_.oy = kTop + ph / 2.0 + view_.scale * 0.5 * (ylo + yhi);
  // A point on a facet sits within the facets' flatness error of it; the far side is a
  // diameter away.
  eps_ = 0.02 * std::max({span_x, span_y, dhi - dlo});
  for (const Facet& f : facets_) {
    for (int half = 0; half < 2; ++half) {
      const int idx[3] = {0, half == 0 ? 1 : 2, half == 0 ? 2 : 3};
      Triangle t;
      for (int k = 0; k < 3; ++k) {
        const Vec3& c = f.corners[static_cast<size_t>(idx[k])];
        t.x[k] = view_.Sx(c);
        t.y[k] = view_.Sy(c);
        t.d[k] = view_.Depth(c);
      }
      t.xmin = std::min({t.x[0], t.x[1], t.x[2]});
      t.xmax = std::max({t.x[0], t.x[1], t.x[2]});
      t.ymin = std::min({t.y[0], t.y[1], t.y[2]});
      t.ymax = std::max({t.y[0], t.y[1], t.y[2]});
      triangles_.push_back(t);
    }
  }
}

bool Renderer::Hidden(const Vec3& p) const {
  const double x = view_.Sx(p), y = view_.Sy(p), d = view_.Depth(p);
  return std::any_of(triangles_.begin(), triangles_.end(),
                     [&](const Triangle& t) { return Covers(t, x, y, d, eps_); });
}

// One run as polylines split into visible and hidden stretches (sharing their boundary point).
void Renderer::EmitLine(const std::vector<Vec3>& run, const std::string& attributes,
                        const std::string& visible_style, const std::string& hidden_style,
                        std::ostringstream& svg) const {
  if (run.size() < 2) return;
  std::vector<bool> hidden;
  hidden.reserve(run.size());
  for (const Vec3& p : run) hidden.push_back(Hidden(p));
  size_t from = 0;
  while (from + 1 < run.size()) {
    size_t to = from + 1;
    while (to + 1 < run.size() && hidden[to] == hidden[from]) ++to;
    svg << "<polyline " << attributes << " data-hidden=\"" << (hidden[from] ? 1 : 0)
        << "\" fill=\"none\" " << (hidden[from] ? hidden_style : visible_style) << " points=\"";
    for (size_t i = from; i <= to; ++i)
      svg << Px(view_.Sx(run[i])) << ',' << Px(view_.Sy(run[i])) << ' ';
    svg << "\"/>\n";
    from = to;
  }
}

std::string Renderer::Render() {
  ChooseTheta1Range();
  // A flat surface (the arc-length metric's disc) is seen from higher up.
  double zlo = kInf, zhi = -kInf, rmax = 0.0;
  for (const Sheet& sheet : surface_.sheets()) {
    for (int j = 0; j <= 64; ++j) {
      MeridianPoint m;
      if (!surface_.Meridian(sheet.lo + (sheet.hi - sheet.lo) * j / 64 * (1 - 1e-12), &m)) continue;
      zlo = std::min(zlo, m.z);
      zhi = std::max(zhi, m.z);
      rmax = std::max(rmax, m.r);
    }
  }
  if (zhi - zlo < 0.1 * rmax) view_ = View(55.0);
  flat_ = zhi - zlo <= 1e-9 * rmax;
  BuildFacets();
  BuildLines();
  Fit();
  stats_->facets = static_cast<int>(facets_.size());
  stats_->theta1_lo = t1_lo_;
  stats_->theta1_hi = t1_hi_;

  std::vector<std::string> caption;
  std::vector<std::string> caption_tags;
  for (const auto& [tag, text] : SurfaceNotes(surface_, t1_lo_, t1_hi_)) {
    for (const std::string& line : Wrap(text)) {
      caption.push_back(line);
      caption_tags.push_back(tag);
    }
  }
  std::string curve_note = "Grid: " + std::to_string(stats_->theta1_lines) + " θ1 lines, " +
                           std::to_string(stats_->theta2_lines) +
                           " θ2 lines; parts hidden behind the surface are drawn dashed and "
                           "faint.";
  if (!figure_.curve_theta1.empty()) {
    curve_note +=
        " Bold red: the geodesic, green dot at its start, red at its end (" +
        std::to_string(curve_.points()) + " samples" +
        (curve_.dropped ? ", " + std::to_string(curve_.dropped) + " in clipped bands not drawn"
                        : "") +
        ").";
  }
  for (const std::string& line : Wrap(curve_note)) {
    caption.push_back(line);
    caption_tags.emplace_back("grid");
  }
  const int height = static_cast<int>(kTop + kPlotHeight + 24 + 18 * caption.size() + 10);
  stats_->width = kWidth;
  stats_->height = height;

  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << kWidth << ' ' << height << "\" data-figure=\"surface\" data-k=\""
      << Num(surface_.k(), 17) << "\" data-full-turn=\""
      << (surface_.full_turn() ? "true" : "false") << "\" data-sheets=\""
      << surface_.sheets().size()
      << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  svg << "<rect data-background=\"1\" width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text data-title=\"1\" x=\"" << kWidth / 2
      << "\" y=\"30\" text-anchor=\"middle\" font-size=\"18\">" << XmlEscape(figure_.title)
      << "</text>\n";

  static const int kSheetColors[][3] = {{90, 140, 200}, {230, 160, 80}, {110, 180, 120}};
  svg << "<g class=\"surface\">\n";
  for (const Facet& f : facets_) {
    const std::string color = Rgb(kSheetColors[f.sheet % 3], f.light);
    svg << "<polygon data-facet=\"" << f.sheet << "\" fill=\"" << color << "\" stroke=\"" << color
        << "\" stroke-width=\"0.6\" points=\"";
    for (const Vec3& c : f.corners) svg << Px(view_.Sx(c)) << ',' << Px(view_.Sy(c)) << ' ';
    svg << "\"/>\n";
  }
  svg << "</g>\n<g class=\"grid\">\n";
  const std::string grid_visible = "stroke=\"#1a1a1a\" stroke-width=\"0.9\" stroke-opacity=\"0.7\"";
  const std::string grid_hidden =
      "stroke=\"#1a1a1a\" stroke-width=\"0.7\" stroke-opacity=\"0.25\" stroke-dasharray=\"3 3\"";
  for (const Line& line : grid_) {
    for (const auto& run : line.runs)
      EmitLine(run, line.attributes, grid_visible, grid_hidden, svg);
  }
  svg << "</g>\n";
  if (!curve_.runs.empty()) {
    svg << "<g class=\"geodesic\">\n";
    for (const auto& run : curve_.runs) {
      for (const Vec3& p : run) stats_->curve_screen.push_back({view_.Sx(p), view_.Sy(p)});
      if (run.size() == 1) {
        svg << "<circle data-curve=\"geodesic\" data-hidden=\"0\" cx=\"" << Px(view_.Sx(run[0]))
            << "\" cy=\"" << Px(view_.Sy(run[0])) << "\" r=\"2\" fill=\"#d62728\"/>\n";
      }
      EmitLine(run, "data-curve=\"geodesic\"",
               "stroke=\"#d62728\" stroke-width=\"3.5\" stroke-linecap=\"round\"",
               "stroke=\"#d62728\" stroke-width=\"2\" stroke-opacity=\"0.5\" "
               "stroke-dasharray=\"6 4\"",
               svg);
    }
    auto marker = [&](const Vec3& p, const char* name, const char* color) {
      svg << "<circle data-marker=\"" << name << "\" cx=\"" << Px(view_.Sx(p)) << "\" cy=\""
          << Px(view_.Sy(p)) << "\" r=\"5\" fill=\"" << color << "\" stroke=\"white\"/>\n";
    };
    marker(curve_.runs.front().front(), "start", "#2ca02c");
    marker(curve_.runs.back().back(), "end", "#d62728");
    svg << "</g>\n";
  }
  Vec3 q;
  if (figure_.has_point && surface_.X(figure_.point_theta1, figure_.point_theta2, &q)) {
    svg << "<circle data-marker=\"q\" cx=\"" << Px(view_.Sx(q)) << "\" cy=\"" << Px(view_.Sy(q))
        << "\" r=\"5\" fill=\"#d62728\" stroke=\"white\"/>\n";
  }
  for (size_t i = 0; i < caption.size(); ++i) {
    svg << "<text data-note=\"" << caption_tags[i] << "\" x=\"" << kMargin << "\" y=\""
        << Px(kTop + kPlotHeight + 24 + 18.0 * static_cast<double>(i)) << "\" font-size=\"12\">"
        << XmlEscape(caption[i]) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> SurfaceNotes(const SurfaceEmbedding& surface,
                                                              double theta1_lo, double theta1_hi) {
  std::vector<std::pair<std::string, std::string>> notes;
  notes.emplace_back("construction",
                     "Isometric embedding of (θ1, θ2; g) in R³ as a surface of revolution: "
                     "φ = k (θ1 + h(θ2)), r = √g11 / k, h′ = g12/g11, meridian arc length "
                     "dσ = √(det g / g11) dθ2, dz = √(dσ² − dr²).");
  if (surface.full_turn()) {
    notes.emplace_back("full-turn", "k = 1 (max |d√g11/dσ| = " + Num(surface.max_slope()) +
                                        " ≤ 1): θ1 covers a full turn of the surface.");
  } else {
    notes.emplace_back(
        "partial-angle",
        "Partial angle: |d√g11/dσ| reaches " + Num(surface.max_slope()) +
            " > 1, so no full turn exists; k = " + Num(surface.k()) +
            " and one turn of the surface covers θ1 over 2π/k = " + Num(surface.theta1_span()) +
            " rad only (drawn: θ1 in [" + Num(theta1_lo) + ", " + Num(theta1_hi) +
            "]); other θ1 wrap around onto it.");
  }
  if (!surface.singular_points().empty()) {
    std::string where;
    for (double s : surface.singular_points()) where += (where.empty() ? "" : ", ") + Fixed(s);
    notes.emplace_back("clipped", "g is singular at θ2 = " + where + " rad: bands of ±" +
                                      Num(SurfaceEmbedding::kBand) +
                                      " rad around them are clipped, leaving " +
                                      std::to_string(surface.sheets().size()) + " sheet(s).");
  }
  return notes;
}

std::string RenderSurfaceSvg(const SurfaceEmbedding& surface, const SurfaceFigure& figure,
                             SurfaceSvgStats* stats) {
  *stats = {};
  return Renderer(surface, figure, stats).Render();
}

}  // namespace geodesic::cli
