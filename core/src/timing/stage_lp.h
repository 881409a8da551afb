#pragma once
// The linear program of one TOPP-RA stage, in two variables: u (path acceleration s̈) and
// x (squared path speed ṡ²). Every constraint α·u + β·x <= γ is stored once normalized by |α|,
// as a line bounding u from above (u <= p + q·x, α > 0) or below (u >= p + q·x, α < 0), or as a
// bound on x alone (α = 0); the loops below are then multiply-adds without divisions.
//
// Solved in closed form: for fixed x the feasible u form the interval [L(x), U(x)] with U concave
// and L convex piecewise linear (a min and a max of lines), so g(x) = U(x) − L(x) is concave and
// the largest feasible x is the largest root of g (or the bound on x alone). It is found by
// Newton's method on the piecewise-linear g from the right: every step moves to the root of the
// piece of g active there, which lies at or right of the true root (g is below each of its
// pieces), so the iteration is monotone and ends after at most one step per piece (a handful in
// practice; the number of lines + 4 is the cap).

#include <limits>
#include <vector>

namespace geodesic::internal {

class StageLines {
 public:
  /// Room for `lines` lines on each side (the Add* calls beyond it grow the storage).
  void Reserve(int lines) {
    if (static_cast<int>(up_p_.size()) < lines) {
      up_p_.resize(lines);
      up_q_.resize(lines);
      lo_p_.resize(lines);
      lo_q_.resize(lines);
    }
  }
  void Clear() {
    uppers_ = lowers_ = 0;
    x_max_ = std::numeric_limits<double>::infinity();
    x_min_ = -std::numeric_limits<double>::infinity();
    contradictory_ = false;
  }
  /// α·u + β·x <= γ.
  void Add(double alpha, double beta, double gamma);
  /// |a·u + b·x| <= c (c >= 0): one division.
  void AddBand(double a, double b, double c);
  /// u <= p + q·x and u >= p + q·x.
  void AddUpper(double p, double q) { Push(p, q, &up_p_, &up_q_, &uppers_); }
  void AddLower(double p, double q) { Push(p, q, &lo_p_, &lo_q_, &lowers_); }
  /// x <= v, x >= v.
  void AddXMax(double v) { x_max_ = v < x_max_ ? v : x_max_; }
  void AddXMin(double v) { x_min_ = v > x_min_ ? v : x_min_; }

  int uppers() const { return uppers_; }
  int lowers() const { return lowers_; }
  double x_max() const { return x_max_; }
  double x_min() const { return x_min_; }
  bool contradictory() const { return contradictory_; }  ///< some 0 <= γ < 0
  const double* up_p() const { return up_p_.data(); }
  const double* up_q() const { return up_q_.data(); }
  const double* lo_p() const { return lo_p_.data(); }
  const double* lo_q() const { return lo_q_.data(); }

 private:
  static void Push(double p, double q, std::vector<double>* ps, std::vector<double>* qs, int* n) {
    if (*n == static_cast<int>(ps->size())) {
      ps->resize(2 * *n + 8);
      qs->resize(2 * *n + 8);
    }
    (*ps)[*n] = p;
    (*qs)[*n] = q;
    ++*n;
  }

  std::vector<double> up_p_, up_q_, lo_p_, lo_q_;
  int uppers_ = 0, lowers_ = 0;
  double x_max_ = std::numeric_limits<double>::infinity();
  double x_min_ = -std::numeric_limits<double>::infinity();
  bool contradictory_ = false;
};

/// Relative tolerance of the feasibility decisions: a constraint counts as met when violated by
/// at most this fraction of the magnitude of its terms (a few rounding errors). Tight on purpose:
/// the controllability constraint x + 2Δs·u <= x_max has terms ~x/Δs, so whatever x is allowed
/// beyond K_k shows up as s̈ error amplified by 1/Δs.
inline constexpr double kLpTolerance = 1e-14;

/// The largest (sign = +1) or smallest (sign = −1) x of the polygon. Returns false if the
/// polygon is empty or unbounded in that direction of x.
bool ExtremeX(const StageLines& lines, int sign, double* x);

/// The interval of u at fixed x (±infinity when unbounded on a side); bounds on x alone are not
/// checked.
struct UBounds {
  double lo = 0.0, hi = 0.0;
  /// Magnitudes |p| + |q·x| of the terms of the binding lower and upper bound: their rounding
  /// errors are ~eps times these. A nearly u-free constraint (α ≈ 0, e.g. q'_i ≈ 0 at a joint's
  /// turning point) gives a huge scale: its bound on u is then mostly rounding noise.
  double lo_scale = 0.0, hi_scale = 0.0;
};
UBounds UInterval(const StageLines& lines, double x);

/// A u in the interval, preferring the largest: hi if lo <= hi. If the interval is empty by no
/// more than the rounding errors of its bounds (x on the boundary of the polygon), the bound
/// with the smaller rounding error (the other constraint is then violated only within its own
/// noise); otherwise the midpoint.
double LargestU(const UBounds& b);

}  // namespace geodesic::internal
