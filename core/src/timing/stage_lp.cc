#include "stage_lp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace geodesic::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The line of constraint j as a bound on u at x: u <= (γ − βx)/α (α > 0) or u >= (α < 0), with
// its slope in x and the magnitude of its terms (for relative tolerances). b is β·sign.
struct Bound {
  int index = -1;
  double value = 0.0;
  double scale = 0.0;
};

// The upper bound U(x) = min over α > 0 and the lower bound L(x) = max over α < 0. Among bounds
// within the tolerance of the extreme value, picks the one that stays extreme left of x (to
// move x down): for U the largest slope −b/α, for L the smallest.
void Bounds(const HalfPlanes& h, int sign, double x, Bound* upper, Bound* lower) {
  *upper = Bound{-1, kInf, 0.0};
  *lower = Bound{-1, -kInf, 0.0};
  for (int j = 0; j < h.size(); ++j) {
    const double a = h.alpha(j);
    if (a == 0.0) continue;
    const double b = sign * h.beta(j), g = h.gamma(j);
    const double v = (g - b * x) / a;
    if (a > 0.0) {
      if (v < upper->value) *upper = Bound{j, v, (std::abs(g) + std::abs(b * x)) / a};
    } else if (v > lower->value) {
      *lower = Bound{j, v, (std::abs(g) + std::abs(b * x)) / -a};
    }
  }
  // Tie-breaking pass.
  const double tol_u = kLpTolerance * (upper->scale + 1e-300);
  const double tol_l = kLpTolerance * (lower->scale + 1e-300);
  double best_u_slope = -kInf, best_l_slope = kInf;
  if (upper->index >= 0) best_u_slope = -sign * h.beta(upper->index) / h.alpha(upper->index);
  if (lower->index >= 0) best_l_slope = -sign * h.beta(lower->index) / h.alpha(lower->index);
  for (int j = 0; j < h.size(); ++j) {
    const double a = h.alpha(j);
    if (a == 0.0) continue;
    const double b = sign * h.beta(j), g = h.gamma(j);
    const double v = (g - b * x) / a;
    const double slope = -b / a;
    if (a > 0.0) {
      if (v <= upper->value + tol_u && slope > best_u_slope) {
        best_u_slope = slope;
        upper->index = j;
      }
    } else if (v >= lower->value - tol_l && slope < best_l_slope) {
      best_l_slope = slope;
      lower->index = j;
    }
  }
}

}  // namespace

bool ExtremeX(const HalfPlanes& h, int sign, double* x_out) {
  // Bounds on y = sign·x from the constraints without u: b·y <= γ with b = sign·β.
  double ylo = -kInf, yhi = kInf;
  for (int j = 0; j < h.size(); ++j) {
    if (h.alpha(j) != 0.0) continue;
    const double b = sign * h.beta(j), g = h.gamma(j);
    if (b > 0.0) {
      yhi = std::min(yhi, g / b);
    } else if (b < 0.0) {
      ylo = std::max(ylo, g / b);
    } else if (g < 0.0) {
      return false;  // 0 <= γ < 0
    }
  }
  if (!(yhi < kInf)) return false;
  if (ylo > yhi + kLpTolerance * (std::abs(ylo) + std::abs(yhi))) return false;
  double y = yhi;
  const int max_steps = h.size() + 4;
  for (int step = 0; step < max_steps; ++step) {
    Bound upper, lower;
    Bounds(h, sign, y, &upper, &lower);
    if (upper.index < 0 || lower.index < 0 ||
        upper.value >= lower.value - kLpTolerance * (upper.scale + lower.scale)) {
      *x_out = sign * y;
      return true;
    }
    // Root of the piece U_k − L_j of g: the intersection of lines k and j.
    const int k = upper.index, j = lower.index;
    const double ak = h.alpha(k), bk = sign * h.beta(k), gk = h.gamma(k);
    const double aj = h.alpha(j), bj = sign * h.beta(j), gj = h.gamma(j);
    const double det = ak * bj - aj * bk;  // > 0 iff the piece grows towards smaller y
    if (!(det > 0.0)) return false;
    const double root = (ak * gj - aj * gk) / det;
    if (!(root < y)) {  // rounding: g(y) is negative only by a rounding error
      *x_out = sign * y;
      return true;
    }
    if (root < ylo - kLpTolerance * (std::abs(ylo) + std::abs(root))) return false;
    y = std::max(root, ylo);
  }
  return false;
}

UBounds UInterval(const HalfPlanes& h, double x) {
  UBounds b{-kInf, kInf, 0.0, 0.0};
  for (int j = 0; j < h.size(); ++j) {
    const double a = h.alpha(j);
    if (a == 0.0) continue;
    const double v = (h.gamma(j) - h.beta(j) * x) / a;
    if (a > 0.0) {
      if (v < b.hi) {
        b.hi = v;
        b.hi_scale = (std::abs(h.gamma(j)) + std::abs(h.beta(j) * x)) / a;
      }
    } else if (v > b.lo) {
      b.lo = v;
      b.lo_scale = (std::abs(h.gamma(j)) + std::abs(h.beta(j) * x)) / -a;
    }
  }
  return b;
}

double LargestU(const UBounds& b) {
  if (b.hi >= b.lo) return b.hi;
  if (b.lo - b.hi <= 16.0 * kLpTolerance * (b.lo_scale + b.hi_scale)) {
    return b.hi_scale <= b.lo_scale ? b.hi : b.lo;
  }
  return 0.5 * (b.lo + b.hi);
}

}  // namespace geodesic::internal
