#pragma once
// The paper's Fig. 5: the Riemannian surface of a 2-joint arm (surface_embedding.h) drawn as a
// hand-written SVG: an axonometric view of the surface as Lambert-shaded facets (painter's
// order), its coordinate grid (θ1 and θ2 lines) and the geodesic as a bold curve. Lines are
// tested point by point against the facets in front of them: hidden parts are drawn dashed and
// faint.
//
// Elements carry data attributes for tests: the root data-figure="surface"; <polygon
// data-facet="SHEET">; <polyline data-grid="theta1|theta2" data-line="I" data-hidden="0|1">;
// <polyline data-curve="geodesic" data-hidden="0|1">; <circle data-marker="start|end|q">;
// caption <text data-note="...">.

#include <string>
#include <vector>

#include "surface_embedding.h"

namespace geodesic::cli {

struct SurfaceFigure {
  std::string title;
  /// The geodesic's samples (θ1, θ2), rad; empty for none.
  std::vector<double> curve_theta1, curve_theta2;
  /// One configuration to mark (the metric command's q).
  bool has_point = false;
  double point_theta1 = 0.0, point_theta2 = 0.0;
};

/// What was drawn, for the CLI's summary and for tests.
struct SurfaceSvgStats {
  int facets = 0, theta1_lines = 0, theta2_lines = 0;
  int curve_points = 0;                     ///< geodesic samples drawn
  int curve_dropped = 0;                    ///< samples in clipped bands, not drawn
  double theta1_lo = 0.0, theta1_hi = 0.0;  ///< the θ1 range of the drawn sheet
  /// The geodesic's points in SVG coordinates, in order (the projection of MapCurve's points).
  std::vector<std::array<double, 2>> curve_screen;
  int width = 0, height = 0;
};

/// The caption: the construction, k and the partial angle (when k > 1), the clipped bands.
/// `theta1_lo`/`theta1_hi` is the drawn θ1 range.
std::vector<std::pair<std::string, std::string>> SurfaceNotes(const SurfaceEmbedding& surface,
                                                              double theta1_lo, double theta1_hi);

std::string RenderSurfaceSvg(const SurfaceEmbedding& surface, const SurfaceFigure& figure,
                             SurfaceSvgStats* stats);

}  // namespace geodesic::cli
