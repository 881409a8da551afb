#pragma once
// Isometric embedding in R³ of a 2-joint configuration space whose metric depends on θ2 only
// (paper Fig. 5, after Rodnay & Rimon's visualization of 2-DOF dynamics).
//
// Completing the square, ds² = g11 (dθ1 + (g12/g11) dθ2)² + (det g / g11) dθ2², which is the
// metric of a surface of revolution
//   X(θ1, θ2) = (r cos φ, r sin φ, z),  φ = k (θ1 + h(θ2)),  r = √g11 / k,
//   h' = g12 / g11,  dσ/dθ2 = √(det g / g11),  dz/dθ2 = √((dσ/dθ2)² − (dr/dθ2)²).
// k = 1 unless |d√g11/dσ| exceeds 1 somewhere: then no full turn exists, k is set just above
// that maximum (by kSlopeMargin, so that dz/dθ2 stays away from 0), and one turn of the surface
// covers only 2π/k of θ1 (the partial angle).
//
// The metric is sampled at θ2 nodes (Fourier for a periodic joint, Chebyshev for a bounded one,
// refined until the coefficients decay; the sampled ∂g/∂θ2 checks the interpolant), and h, σ, z
// are antiderivatives of adaptive piecewise Chebyshev series of their integrands, so X is
// accurate to rounding. Where g is singular (det g → 0 or g11 → 0; e.g. the arc-length metric
// of the 2R at θ2 = 0, π) a band of ±band() rad of θ2 is clipped: the surface falls apart into
// sheets (θ2 intervals), each integrated on its own and chained for continuity.
//
// Pure C++: no gRPC, no Eigen; the metric comes through MetricSampler.

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace geodesic::cli {

/// g and ∂g/∂θ2 at one θ2 (θ1 does not matter).
struct MetricAt {
  double g11 = 0, g12 = 0, g22 = 0;
  double d11 = 0, d12 = 0, d22 = 0;  ///< ∂g_ij/∂θ2
};

/// Evaluates the metric at θ2. Returns false with *error when it cannot.
using MetricSampler = std::function<bool(double theta2, MetricAt* out, std::string* error)>;

/// The θ2 range: periodic (θ2 ≡ θ2 + 2π, a continuous joint) or bounded [lower, upper].
struct Theta2Domain {
  bool periodic = true;
  double lower = 0.0, upper = 0.0;  ///< bounded only; finite, lower < upper
};

/// One regular piece of the surface: θ2 in [lo, hi].
struct Sheet {
  double lo = 0.0, hi = 0.0;
};

/// The meridian at one θ2: radius, height, the angle offset h and the arc length σ (from the
/// sheet's start, chained across sheets), and which sheet.
struct MeridianPoint {
  double r = 0.0, z = 0.0, h = 0.0, sigma = 0.0;
  int sheet = -1;
};

using Point3 = std::array<double, 3>;

class SurfaceEmbedding {
 public:
  /// k exceeds the largest |d√g11/dσ| by this factor when that exceeds 1.
  static constexpr double kSlopeMargin = 1.001;
  /// Half-width (rad of θ2) of the band clipped around a singular point.
  static constexpr double kBand = 0.01;

  /// Samples the metric and builds the embedding. False with *error when the sampler fails, the
  /// domain is invalid, g is not resolved by the finest sampling, or nothing regular is left.
  static bool Build(const MetricSampler& sampler, const Theta2Domain& domain, SurfaceEmbedding* out,
                    std::string* error);

  double k() const { return k_; }
  /// max |d√g11/dσ| over the sheets (≤ 1 for a full turn).
  double max_slope() const { return max_slope_; }
  bool full_turn() const { return k_ == 1.0; }
  /// The θ1 span one turn of the surface covers: 2π/k.
  double theta1_span() const;
  const std::vector<Sheet>& sheets() const { return sheets_; }
  /// θ2 where g is singular (the centres of the clipped bands), in the domain.
  const std::vector<double>& singular_points() const { return singular_; }
  bool periodic() const { return domain_.periodic; }
  /// Metric evaluations used (the sampler's calls).
  int evaluations() const { return evaluations_; }

  /// θ2 mapped into the domain (periodic: into [start, start + 2π)).
  double Wrap(double theta2) const;
  /// The meridian at θ2 (wrapped first). False when θ2 is in a clipped band or outside.
  bool Meridian(double theta2, MeridianPoint* out) const;
  /// X(θ1, θ2) for a meridian point.
  Point3 Point(double theta1, const MeridianPoint& m) const;
  /// X(θ1, θ2); false in a clipped band or outside the domain.
  bool X(double theta1, double theta2, Point3* out) const;
  /// The interpolated metric at θ2 (wrapped).
  MetricAt Metric(double theta2) const;

  /// One Chebyshev panel of a sheet: the antiderivatives of h', σ', z' in t ∈ [-1, 1] (0 at
  /// t = -1) and their values at the panel's start, from the sheet's start.
  struct Panel {
    double a = 0.0, b = 0.0;
    std::array<std::vector<double>, 3> integral;
    std::array<double, 3> base = {0, 0, 0};
  };

 private:
  bool Sample(const MetricSampler& sampler, std::string* error);
  void FindSingularBands();
  void FindSlope();
  bool IntegrateSheets(std::string* error);
  int SheetOf(double theta2) const;

  Theta2Domain domain_;
  double start_ = 0.0;  ///< periodic: the domain is [start_, start_ + 2π)
  /// g11, g12, g22: Fourier (a0, a1, b1, a2, b2, ...) or Chebyshev series, and (Chebyshev
  /// only) their derivatives' series.
  std::array<std::vector<double>, 3> coef_, dcoef_;
  std::vector<double> singular_;
  std::vector<Sheet> sheets_;
  std::vector<std::vector<Panel>> panels_;         ///< per sheet
  std::vector<std::array<double, 3>> sheet_base_;  ///< h, σ, z at each sheet's lo
  double k_ = 1.0, max_slope_ = 0.0;
  int evaluations_ = 0;
};

/// The first fundamental form (E, F, G) = (Xθ1·Xθ1, Xθ1·Xθ2, Xθ2·Xθ2) of the embedding at
/// (θ1, θ2), by 8th-order central differences of X with step `step`. False when the stencil
/// leaves the sheet.
bool FirstFundamentalForm(const SurfaceEmbedding& surface, double theta1, double theta2,
                          std::array<double, 3>* efg, double step = 1e-2);

/// A curve in joint space mapped onto the surface: runs of 3-D points, broken where the curve
/// leaves a sheet (a clipped band, the periodic seam). `dropped` counts samples in clipped bands.
struct SurfaceCurve {
  std::vector<std::vector<Point3>> runs;
  int dropped = 0;
  int points() const;
};

SurfaceCurve MapCurve(const SurfaceEmbedding& surface, const std::vector<double>& theta1,
                      const std::vector<double>& theta2);

}  // namespace geodesic::cli
