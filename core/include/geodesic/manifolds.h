#pragma once
// Verification manifolds with closed-form geodesics and distances, for tests and benchmarks.

#include "geodesic/metric.h"

namespace geodesic {

/// Unit sphere in coordinates (θ, φ): g = diag(1, sin²θ), valid for 0 < θ < π.
MetricPtr MakeSphereMetric();
/// Great-circle distance between (θ, φ) points of the unit sphere.
double SphereDistance(const VectorRef& a, const VectorRef& b);
/// Poincaré half-plane (x, y), y > 0: g = I / y².
MetricPtr MakePoincareMetric();
/// Hyperbolic distance: arccosh(1 + |a-b|² / (2 a_y b_y)).
double PoincareDistance(const VectorRef& a, const VectorRef& b);

}  // namespace geodesic
