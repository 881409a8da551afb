#pragma once
// A constant lower bound of a metric over a joint box, for excluding wrap-around images:
//   g(q) ⪰ A  for every q in the box   ⇒   length(path from a to b) ≥ |b − a|_A = √(ΔᵀAΔ),
// since ∫₀¹ √(q'ᵀ g q') ds ≥ ∫₀¹ |q'|_A ds ≥ |∫₀¹ q' ds|_A (|·|_A is a norm). On a periodic
// joint (unbounded revolute) g is 2π-periodic in that joint, so a bound over one period holds
// on the whole line, which is where the paths to q1 + 2πk run.
//
// A = t·H with H the harmonic mean of g over the box ((mean of g⁻¹)⁻¹: ⪯ g on average, which
// makes t large) and t = min over the box of λ_min(H^-½ g(q) H^-½), bounded from below on a grid
// of cells: at a cell centre c with half-widths δ,
//   λ_min(C(q)) ≥ min over the cell's vertices of λ_min(C(c) + Σ_k (q − c)_k ∂_k C(c)) − R,
// because λ_min of a matrix that is affine in q is concave in q (its minimum over a box is at a
// vertex), and by Weyl's inequality the Taylor remainder shifts it by at most
//   R = ½ Σ_kl δ_k δ_l sup_cell ‖∂_k∂_l C‖₂.
// The one estimate in it: that supremum is taken as 1.5 × the largest ‖∂_k∂_l C‖_F over all
// cell centres (Frobenius ≥ spectral norm); the remainder is ~1 % of t on the paper's arms.
//
// Joints on which g does not depend (the base joint of a planar arm, whose rotation moves the
// whole arm rigidly: ∂g/∂q_k = 0 at four probe points) are not gridded. The bound is unavailable
// when a joint is neither periodic nor bounded on both sides, when more than three joints are
// left to grid (the grid would cost more than the search), or when t <= 0 (the metric
// degenerates in the box, e.g. the arc-length metric at a stretched arm).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geodesic/metric.h"

namespace geodesic::internal {

struct LengthBound {
  bool available = false;
  Eigen::MatrixXd a;  ///< A = t·H (n×n) when available
  double t = 0.0;
  std::string why_not;  ///< when not available

  /// |delta|_A: a lower bound on the length of any path in the box whose ends differ by delta;
  /// 0 when the bound is not available.
  double Of(const Eigen::VectorXd& delta) const;
  /// A lower bound on |u|_A over all u with |u|_∞ >= 1 (√λ_min(A)); 0 when not available.
  double min_gain = 0.0;
};

/// periodic[i]: joint i is periodic (bounds ignored); otherwise [lower[i], upper[i]] must be
/// finite for the bound to be available.
LengthBound ComputeLengthBound(const Metric& metric, const std::vector<bool>& periodic,
                               const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

}  // namespace geodesic::internal
