#pragma once
// The linear program of one TOPP-RA stage, in two variables: u (path acceleration s̈) and
// x (squared path speed ṡ²), under half-planes α·u + β·x <= γ. Solved in closed form: for fixed
// x the feasible u form an interval [L(x), U(x)] with U concave and L convex piecewise linear
// (a min and a max of lines), so g(x) = U(x) − L(x) is concave and the largest feasible x is the
// largest root of g (or the bound from the constraints free of u). It is found by Newton's method
// on the piecewise-linear g from the right: every step moves to the root of one piece of g, which
// lies at or right of the true root (g is below each of its pieces), so the iteration is monotone
// and ends in at most one step per piece (a handful in practice; m + 4 is the cap).

#include <vector>

namespace geodesic::internal {

class HalfPlanes {
 public:
  void Clear() {
    alpha_.clear();
    beta_.clear();
    gamma_.clear();
  }
  void Reserve(int m) {
    alpha_.reserve(m);
    beta_.reserve(m);
    gamma_.reserve(m);
  }
  /// α·u + β·x <= γ.
  void Add(double alpha, double beta, double gamma) {
    alpha_.push_back(alpha);
    beta_.push_back(beta);
    gamma_.push_back(gamma);
  }
  int size() const { return static_cast<int>(alpha_.size()); }
  double alpha(int j) const { return alpha_[j]; }
  double beta(int j) const { return beta_[j]; }
  double gamma(int j) const { return gamma_[j]; }

 private:
  std::vector<double> alpha_, beta_, gamma_;
};

/// Relative tolerance of the feasibility decisions: a constraint counts as met when violated by
/// at most this fraction of the magnitude of its terms (a few rounding errors). Tight on purpose:
/// the controllability constraint x + 2Δs·u <= x_max has terms ~x/Δs, so whatever x is allowed
/// beyond K_k shows up as s̈ error amplified by 1/Δs.
inline constexpr double kLpTolerance = 1e-14;

/// The largest (sign = +1) or smallest (sign = −1) x of the polygon. Returns false if the
/// polygon is empty or unbounded in that direction of x.
bool ExtremeX(const HalfPlanes& h, int sign, double* x);

/// The interval of u at fixed x (±infinity when unbounded on a side). Constraints without u
/// (α = 0) are not checked.
struct UBounds {
  double lo = 0.0, hi = 0.0;
  /// Magnitudes (|γ| + |β·x|)/|α| of the terms of the binding lower and upper bound: their
  /// rounding errors are ~eps times these. A nearly u-free constraint (α ≈ 0, e.g. q'_i ≈ 0 at a
  /// joint's turning point) gives a huge scale: its bound on u is then mostly rounding noise.
  double lo_scale = 0.0, hi_scale = 0.0;
};
UBounds UInterval(const HalfPlanes& h, double x);

/// A u in the interval, preferring the largest: hi if lo <= hi. If the interval is empty by no
/// more than the rounding errors of its bounds (x on the boundary of the polygon), the bound
/// with the smaller rounding error (the other constraint is then violated only within its own
/// noise); otherwise the midpoint.
double LargestU(const UBounds& b);

}  // namespace geodesic::internal
