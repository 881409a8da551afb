#include "surface_embedding.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

namespace geodesic::cli {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// g counts as singular where λmin/λmax or g11/λmax(max) falls below this.
constexpr double kSingularTol = 1e-9;
/// |d√g11/dσ| up to 1 + this still allows a full turn (the arc-length metric has exactly 1).
constexpr double kSlopeTol = 1e-9;
constexpr int kMinSamples = 16, kMaxSamples = 1024;
constexpr int kPanelNodes = 33;
// Bounds on the adaptive panels of one sheet: an integrand that is not smooth (a kink where
// |dr/dσ| touches 1, rounding noise) stops the splitting there instead of running away.
constexpr int kMaxPanelDepth = 20;
constexpr size_t kMaxPanels = 2000;

// ---- Chebyshev series on t ∈ [-1, 1] ----

double ChebNode(int j, int n) { return std::cos(kPi * j / (n - 1)); }

// Coefficients of the interpolant through f at the Lobatto points ChebNode(j, n) (DCT-I).
std::vector<double> ChebCoefficients(const std::vector<double>& f) {
  const int n = static_cast<int>(f.size());
  std::vector<double> c(static_cast<size_t>(n), 0.0);
  for (int k = 0; k < n; ++k) {
    double s = 0.0;
    for (int j = 0; j < n; ++j) {
      const double w = (j == 0 || j == n - 1) ? 0.5 : 1.0;
      s += w * f[static_cast<size_t>(j)] * std::cos(kPi * j * k / (n - 1));
    }
    c[static_cast<size_t>(k)] = 2.0 * s / (n - 1);
  }
  if (n >= 2) {
    c[0] *= 0.5;
    c[static_cast<size_t>(n - 1)] *= 0.5;
  }
  return c;
}

double ChebEval(const std::vector<double>& c, double t) {
  double b1 = 0.0, b2 = 0.0;
  for (size_t k = c.size(); k-- > 1;) {
    const double b0 = 2.0 * t * b1 - b2 + c[k];
    b2 = b1;
    b1 = b0;
  }
  return t * b1 - b2 + c[0];
}

std::vector<double> ChebDerivative(const std::vector<double>& c) {
  const size_t n = c.size();
  std::vector<double> d(n + 1, 0.0);
  for (size_t k = n - 1; k >= 1; --k) {
    d[k - 1] = (k + 1 < d.size() ? d[k + 1] : 0.0) + 2.0 * static_cast<double>(k) * c[k];
  }
  d[0] *= 0.5;
  d.resize(std::max<size_t>(1, n - 1));
  return d;
}

// The antiderivative F with F(-1) = 0.
std::vector<double> ChebIntegral(const std::vector<double>& c) {
  const size_t n = c.size();
  auto at = [&](size_t k) { return k < n ? c[k] : 0.0; };
  std::vector<double> f(n + 1, 0.0);
  f[1] = at(0) - 0.5 * at(2);
  for (size_t k = 2; k <= n; ++k) f[k] = (at(k - 1) - at(k + 1)) / (2.0 * static_cast<double>(k));
  double at_minus_one = 0.0;
  for (size_t k = 1; k <= n; ++k) at_minus_one += (k % 2 ? -1.0 : 1.0) * f[k];
  f[0] = -at_minus_one;
  return f;
}

double Tail(const std::vector<double>& c, size_t from) {
  double t = 0.0;
  for (size_t k = from; k < c.size(); ++k) t = std::max(t, std::abs(c[k]));
  return t;
}

double MaxAbs(const std::vector<double>& c) { return Tail(c, 0); }

// Golden-section minimum of f on [a, b].
template <typename F>
double GoldenMin(F f, double a, double b) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < 80 && b - a > 1e-15 * (1.0 + std::abs(a)); ++i) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = f(d);
    }
  }
  return fc < fd ? c : d;
}

double Det(const MetricAt& m) { return m.g11 * m.g22 - m.g12 * m.g12; }

// min(λmin/λmax, g11/scale): small where g is singular or g11 vanishes.
double Regularity(const MetricAt& m, double scale) {
  const double half_trace = 0.5 * (m.g11 + m.g22);
  const double disc = std::hypot(0.5 * (m.g11 - m.g22), m.g12);
  const double hi = half_trace + disc;
  if (!(hi > 0.0)) return -1.0;
  return std::min((half_trace - disc) / hi, m.g11 / scale);
}

}  // namespace

double SurfaceEmbedding::theta1_span() const { return kTwoPi / k_; }

double SurfaceEmbedding::Wrap(double theta2) const {
  if (!domain_.periodic) return theta2;
  double w = std::fmod(theta2 - start_, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  return start_ + w;
}

MetricAt SurfaceEmbedding::Metric(double theta2) const {
  const double x = Wrap(theta2);
  double v[3], d[3];
  if (domain_.periodic) {
    const size_t modes = (coef_[0].size() - 1) / 2;
    for (int e = 0; e < 3; ++e) {
      const std::vector<double>& c = coef_[static_cast<size_t>(e)];
      v[e] = c[0];
      d[e] = 0.0;
      for (size_t m = 1; m <= modes; ++m) {
        const double mm = static_cast<double>(m), cs = std::cos(mm * x), sn = std::sin(mm * x);
        v[e] += c[2 * m - 1] * cs + c[2 * m] * sn;
        d[e] += mm * (c[2 * m] * cs - c[2 * m - 1] * sn);
      }
    }
  } else {
    const double half = 0.5 * (domain_.upper - domain_.lower);
    const double t = (x - domain_.lower) / half - 1.0;
    for (int e = 0; e < 3; ++e) {
      v[e] = ChebEval(coef_[static_cast<size_t>(e)], t);
      d[e] = ChebEval(dcoef_[static_cast<size_t>(e)], t) / half;
    }
  }
  return {v[0], v[1], v[2], d[0], d[1], d[2]};
}

// Samples g at n nodes and fits the series; doubles n until the coefficients have decayed and
// the fitted ∂g/∂θ2 matches the sampled one.
bool SurfaceEmbedding::Sample(const MetricSampler& sampler, std::string* error) {
  std::map<double, MetricAt> cache;
  const bool periodic = domain_.periodic;
  for (int n = kMinSamples; n <= kMaxSamples; n *= 2) {
    const int count = periodic ? n : n + 1;
    std::vector<double> nodes(static_cast<size_t>(count));
    std::vector<MetricAt> values(static_cast<size_t>(count));
    for (int j = 0; j < count; ++j) {
      const double x = periodic ? start_ + kTwoPi * j / n
                                : 0.5 * (domain_.lower + domain_.upper) +
                                      0.5 * (domain_.upper - domain_.lower) * ChebNode(j, count);
      nodes[static_cast<size_t>(j)] = x;
      auto it = cache.find(x);
      if (it == cache.end()) {
        MetricAt m;
        if (!sampler(x, &m, error)) return false;
        ++evaluations_;
        if (!std::isfinite(m.g11 + m.g12 + m.g22 + m.d11 + m.d12 + m.d22)) {
          *error = "the metric is not finite at theta2 = " + std::to_string(x);
          return false;
        }
        it = cache.emplace(x, m).first;
      }
      values[static_cast<size_t>(j)] = it->second;
    }
    double scale = 0.0, tail = 0.0;
    for (int e = 0; e < 3; ++e) {
      std::vector<double> f;
      f.reserve(values.size());
      for (const MetricAt& m : values) f.push_back(e == 0 ? m.g11 : e == 1 ? m.g12 : m.g22);
      std::vector<double>& c = coef_[static_cast<size_t>(e)];
      if (periodic) {
        // a0, then (a_m, b_m) for m < n/2 (the Nyquist mode must have decayed).
        c.assign(static_cast<size_t>(n - 1), 0.0);
        for (int j = 0; j < n; ++j) c[0] += f[static_cast<size_t>(j)] / n;
        for (int m = 1; m < n / 2; ++m) {
          for (int j = 0; j < n; ++j) {
            const double x = nodes[static_cast<size_t>(j)];
            c[2 * static_cast<size_t>(m) - 1] +=
                2.0 * f[static_cast<size_t>(j)] * std::cos(m * x) / n;
            c[2 * static_cast<size_t>(m)] += 2.0 * f[static_cast<size_t>(j)] * std::sin(m * x) / n;
          }
        }
        double nyquist = 0.0;
        for (int j = 0; j < n; ++j) {
          nyquist +=
              f[static_cast<size_t>(j)] * std::cos(0.5 * n * nodes[static_cast<size_t>(j)]) / n;
        }
        tail = std::max({tail, Tail(c, static_cast<size_t>(n / 2)), std::abs(nyquist)});
      } else {
        c = ChebCoefficients(f);
        dcoef_[static_cast<size_t>(e)] = ChebDerivative(c);
        tail = std::max(tail, Tail(c, static_cast<size_t>(3 * n / 4)));
      }
      scale = std::max(scale, MaxAbs(c));
    }
    if (tail > 1e-13 * scale) continue;
    double worst = 0.0, dscale = scale;
    for (int j = 0; j < count; ++j) {
      const MetricAt fit = Metric(nodes[static_cast<size_t>(j)]);
      const MetricAt& s = values[static_cast<size_t>(j)];
      worst = std::max(
          {worst, std::abs(fit.d11 - s.d11), std::abs(fit.d12 - s.d12), std::abs(fit.d22 - s.d22)});
      dscale = std::max({dscale, std::abs(s.d11), std::abs(s.d12), std::abs(s.d22)});
    }
    if (worst > 1e-8 * dscale) {
      *error = "the sampled dg/dtheta2 disagrees with the derivative of the sampled g (off by " +
               std::to_string(worst) + ")";
      return false;
    }
    return true;
  }
  *error = "the metric's dependence on theta2 is not resolved by " + std::to_string(kMaxSamples) +
           " samples";
  return false;
}

void SurfaceEmbedding::FindSingularBands() {
  const double lo = domain_.periodic ? -kPi : domain_.lower;
  const double span = domain_.periodic ? kTwoPi : domain_.upper - domain_.lower;
  constexpr int kScan = 2048;
  std::vector<double> xs, qs;
  double scale = 0.0;
  std::vector<MetricAt> ms;
  for (int i = 0; i <= kScan; ++i) {
    xs.push_back(lo + span * i / kScan);
    ms.push_back(Metric(xs.back()));
    scale = std::max({scale, ms.back().g11, ms.back().g22});
  }
  for (const MetricAt& m : ms) qs.push_back(Regularity(m, scale));
  auto q = [&](double x) { return Regularity(Metric(x), scale); };
  std::vector<double> found;
  for (int i = 0; i <= kScan; ++i) {
    const double left = i > 0 ? qs[static_cast<size_t>(i) - 1] : kInf;
    const double right = i < kScan ? qs[static_cast<size_t>(i) + 1] : kInf;
    const double here = qs[static_cast<size_t>(i)];
    if (here > left || here > right) continue;
    const double a = xs[static_cast<size_t>(std::max(0, i - 1))];
    const double b = xs[static_cast<size_t>(std::min(kScan, i + 1))];
    const double x = GoldenMin(q, a, b);
    if (std::min(q(x), here) < kSingularTol)
      found.push_back(q(x) < here ? x : xs[static_cast<size_t>(i)]);
  }
  if (domain_.periodic) {
    for (double& x : found) x = std::remainder(x, kTwoPi);  // into [-π, π]
  }
  std::sort(found.begin(), found.end());
  for (double x : found) {
    const bool duplicate =
        !singular_.empty() && (x - singular_.back() < 2 * kBand ||
                               (domain_.periodic && singular_.front() + kTwoPi - x < 2 * kBand));
    if (!duplicate) singular_.push_back(x);
  }
  if (domain_.periodic) {
    start_ = singular_.empty() ? -kPi : singular_.front();
    std::vector<double> cuts = singular_;
    if (cuts.empty()) {
      sheets_.push_back({start_, start_ + kTwoPi});
      return;
    }
    cuts.push_back(start_ + kTwoPi);
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (cuts[i + 1] - cuts[i] > 4 * kBand)
        sheets_.push_back({cuts[i] + kBand, cuts[i + 1] - kBand});
    }
    return;
  }
  double from = domain_.lower;
  for (double s : singular_) {
    if (s - kBand - from > 2 * kBand) sheets_.push_back({from, s - kBand});
    from = std::max(from, s + kBand);
  }
  if (domain_.upper - from > 2 * kBand) sheets_.push_back({from, domain_.upper});
}

// max |d√g11/dσ| = max |∂g11/∂θ2| / (2 √det g) over the sheets, and k from it.
void SurfaceEmbedding::FindSlope() {
  auto slope = [&](double x) {
    const MetricAt m = Metric(x);
    return std::abs(m.d11) / (2.0 * std::sqrt(std::max(Det(m), 1e-300)));
  };
  max_slope_ = 0.0;
  for (const Sheet& s : sheets_) {
    constexpr int kScan = 1024;
    int best = 0;
    double best_value = -1.0;
    for (int i = 0; i <= kScan; ++i) {
      const double v = slope(s.lo + (s.hi - s.lo) * i / kScan);
      if (v > best_value) {
        best_value = v;
        best = i;
      }
    }
    const double step = (s.hi - s.lo) / kScan;
    const double a = std::max(s.lo, s.lo + step * (best - 1));
    const double b = std::min(s.hi, s.lo + step * (best + 1));
    const double x = GoldenMin([&](double t) { return -slope(t); }, a, b);
    max_slope_ = std::max({max_slope_, best_value, slope(x)});
  }
  k_ = max_slope_ > 1.0 + kSlopeTol ? kSlopeMargin * max_slope_ : 1.0;
}

namespace {

// The integrands h' = g12/g11, σ' = √(det/g11), z' = √(σ'² − (d√g11/dθ2)²/k²).
std::array<double, 3> Integrands(const MetricAt& m, double k) {
  const double det = std::max(0.0, Det(m));
  const double num = 4.0 * k * k * det - m.d11 * m.d11;
  // Where |dr/dσ| = 1 exactly (the arc-length metric) num is rounding noise around 0.
  const double zz = num <= 1e-11 * (4.0 * k * k * det + m.d11 * m.d11) ? 0.0 : num;
  return {m.g12 / m.g11, std::sqrt(det / m.g11), std::sqrt(zz / (4.0 * k * k * m.g11))};
}

}  // namespace

bool SurfaceEmbedding::IntegrateSheets(std::string* error) {
  std::array<double, 3> carry = {0, 0, 0};
  for (const Sheet& sheet : sheets_) {
    sheet_base_.push_back(carry);
    std::vector<Panel> panels;
    // Depth-first, left to right, so that the panels come out in order.
    struct Pending {
      double a, b;
      int depth;
    };
    std::vector<Pending> todo;
    constexpr int kInitial = 8;
    for (int i = kInitial - 1; i >= 0; --i) {
      todo.push_back({sheet.lo + (sheet.hi - sheet.lo) * i / kInitial,
                      sheet.lo + (sheet.hi - sheet.lo) * (i + 1) / kInitial, 0});
    }
    while (!todo.empty()) {
      const Pending p = todo.back();
      todo.pop_back();
      std::array<std::vector<double>, 3> f;
      for (int j = 0; j < kPanelNodes; ++j) {
        const double x = 0.5 * (p.a + p.b) + 0.5 * (p.b - p.a) * ChebNode(j, kPanelNodes);
        const std::array<double, 3> v = Integrands(Metric(x), k_);
        for (int e = 0; e < 3; ++e) f[static_cast<size_t>(e)].push_back(v[static_cast<size_t>(e)]);
      }
      bool resolved = true;
      std::array<std::vector<double>, 3> c;
      for (size_t e = 0; e < 3; ++e) {
        if (!std::all_of(f[e].begin(), f[e].end(), [](double v) { return std::isfinite(v); })) {
          *error = "the surface's integrands are not finite on theta2 in [" + std::to_string(p.a) +
                   ", " + std::to_string(p.b) + "]";
          return false;
        }
        c[e] = ChebCoefficients(f[e]);
        resolved = resolved && Tail(c[e], kPanelNodes - 4) <= 1e-14 * (1.0 + MaxAbs(c[e]));
      }
      if (!resolved && p.depth < kMaxPanelDepth && panels.size() + todo.size() < kMaxPanels) {
        const double mid = 0.5 * (p.a + p.b);
        todo.push_back({mid, p.b, p.depth + 1});
        todo.push_back({p.a, mid, p.depth + 1});
        continue;
      }
      Panel panel;
      panel.a = p.a;
      panel.b = p.b;
      const double half = 0.5 * (p.b - p.a);
      for (size_t e = 0; e < 3; ++e) {
        panel.integral[e] = ChebIntegral(c[e]);
        for (double& v : panel.integral[e]) v *= half;
        panel.base[e] = carry[e];
        carry[e] += ChebEval(panel.integral[e], 1.0);
      }
      panels.push_back(std::move(panel));
    }
    panels_.push_back(std::move(panels));
  }
  return true;
}

bool SurfaceEmbedding::Build(const MetricSampler& sampler, const Theta2Domain& domain,
                             SurfaceEmbedding* out, std::string* error) {
  SurfaceEmbedding s;
  s.domain_ = domain;
  if (!domain.periodic && !(std::isfinite(domain.lower) && std::isfinite(domain.upper) &&
                            domain.lower < domain.upper)) {
    *error = "theta2's range must be finite with lower < upper";
    return false;
  }
  s.start_ = -kPi;
  if (!s.Sample(sampler, error)) return false;
  s.FindSingularBands();
  if (s.sheets_.empty()) {
    *error = "the metric is singular on all of theta2's range";
    return false;
  }
  s.FindSlope();
  if (!s.IntegrateSheets(error)) return false;
  *out = std::move(s);
  return true;
}

int SurfaceEmbedding::SheetOf(double x) const {
  for (size_t i = 0; i < sheets_.size(); ++i) {
    if (x >= sheets_[i].lo && x <= sheets_[i].hi) return static_cast<int>(i);
  }
  return -1;
}

bool SurfaceEmbedding::Meridian(double theta2, MeridianPoint* out) const {
  const double x = Wrap(theta2);
  const int s = SheetOf(x);
  if (s < 0) return false;
  const std::vector<Panel>& panels = panels_[static_cast<size_t>(s)];
  auto it = std::upper_bound(panels.begin(), panels.end(), x,
                             [](double v, const Panel& p) { return v < p.a; });
  const Panel& p = it == panels.begin() ? panels.front() : *(it - 1);
  const double t = std::clamp((2.0 * x - p.a - p.b) / (p.b - p.a), -1.0, 1.0);
  std::array<double, 3> v;
  for (size_t e = 0; e < 3; ++e) v[e] = p.base[e] + ChebEval(p.integral[e], t);
  const MetricAt m = Metric(x);
  out->r = std::sqrt(std::max(0.0, m.g11)) / k_;
  out->h = v[0];
  out->sigma = v[1];
  out->z = v[2];
  out->sheet = s;
  return true;
}

Point3 SurfaceEmbedding::Point(double theta1, const MeridianPoint& m) const {
  const double phi = k_ * (theta1 + m.h);
  return {m.r * std::cos(phi), m.r * std::sin(phi), m.z};
}

bool SurfaceEmbedding::X(double theta1, double theta2, Point3* out) const {
  MeridianPoint m;
  if (!Meridian(theta2, &m)) return false;
  *out = Point(theta1, m);
  return true;
}

bool FirstFundamentalForm(const SurfaceEmbedding& surface, double theta1, double theta2,
                          std::array<double, 3>* efg, double step) {
  static constexpr double kWeights[4] = {4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0};
  MeridianPoint centre;
  if (!surface.Meridian(theta2, &centre)) return false;
  const double x = surface.Wrap(theta2);
  Point3 d1 = {0, 0, 0}, d2 = {0, 0, 0};
  for (int j = 1; j <= 4; ++j) {
    const double w = kWeights[j - 1] / step;
    MeridianPoint plus, minus;
    if (!surface.Meridian(x + j * step, &plus) || !surface.Meridian(x - j * step, &minus) ||
        plus.sheet != centre.sheet || minus.sheet != centre.sheet ||
        std::abs(surface.Wrap(x + j * step) - x - j * step) > 1e-12 ||
        std::abs(surface.Wrap(x - j * step) - x + j * step) > 1e-12) {
      return false;
    }
    const Point3 a = surface.Point(theta1 + j * step, centre);
    const Point3 b = surface.Point(theta1 - j * step, centre);
    const Point3 c = surface.Point(theta1, plus);
    const Point3 d = surface.Point(theta1, minus);
    for (size_t i = 0; i < 3; ++i) {
      d1[i] += w * (a[i] - b[i]);
      d2[i] += w * (c[i] - d[i]);
    }
  }
  auto dot = [](const Point3& a, const Point3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  *efg = {dot(d1, d1), dot(d1, d2), dot(d2, d2)};
  return true;
}

int SurfaceCurve::points() const {
  int n = 0;
  for (const auto& run : runs) n += static_cast<int>(run.size());
  return n;
}

SurfaceCurve MapCurve(const SurfaceEmbedding& surface, const std::vector<double>& theta1,
                      const std::vector<double>& theta2) {
  SurfaceCurve curve;
  int last_sheet = -1;
  double last_x = 0.0;
  bool open = false;
  const size_t n = std::min(theta1.size(), theta2.size());
  for (size_t i = 0; i < n; ++i) {
    MeridianPoint m;
    if (!std::isfinite(theta1[i]) || !surface.Meridian(theta2[i], &m)) {
      ++curve.dropped;
      open = false;
      continue;
    }
    const double x = surface.Wrap(theta2[i]);
    if (!open || m.sheet != last_sheet || std::abs(x - last_x) > kPi) curve.runs.emplace_back();
    curve.runs.back().push_back(surface.Point(theta1[i], m));
    open = true;
    last_sheet = m.sheet;
    last_x = x;
  }
  return curve;
}

}  // namespace geodesic::cli
