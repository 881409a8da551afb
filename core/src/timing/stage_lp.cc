#include "timing/stage_lp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace geodesic::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The binding line of U(y) = min(p + Q·y) or L(y) = max(p + Q·y), Q = sign·q, with the magnitude
// of its terms. Among lines within the tolerance of the extreme value (one pass: ties are judged
// against the extreme so far), picks the one that stays extreme left of y (Newton moves y down):
// for U the largest slope, for L the smallest.
struct Binding {
  int index = -1;
  double value = 0.0, scale = 0.0, slope = 0.0;
};

template <bool kUpper>
Binding Bind(const double* p, const double* q, int n, int sign, double y) {
  Binding b{-1, kUpper ? kInf : -kInf, 0.0, 0.0};
  for (int j = 0; j < n; ++j) {
    const double slope = sign * q[j];
    const double v = p[j] + slope * y;
    const double tol = kLpTolerance * (std::abs(p[j]) + std::abs(q[j] * y));
    if (kUpper ? v < b.value - tol : v > b.value + tol) {
      b = Binding{j, v, 0.0, slope};
    } else if (kUpper ? (v <= b.value + tol && slope > b.slope)
                      : (v >= b.value - tol && slope < b.slope)) {
      b.index = j;  // a tie: keep the extreme value, take the line that stays extreme left of y
      b.slope = slope;
      b.value = kUpper ? std::min(b.value, v) : std::max(b.value, v);
    }
  }
  if (b.index >= 0) b.scale = std::abs(p[b.index]) + std::abs(q[b.index] * y);
  return b;
}

// The same with ties judged against the final extreme value (two passes): the fallback when the
// one-pass choice gives a piece of g that does not grow towards smaller y.
template <bool kUpper>
Binding BindCarefully(const double* p, const double* q, int n, int sign, double y) {
  Binding b = Bind<kUpper>(p, q, n, sign, y);
  if (b.index < 0) return b;
  const double tol = kLpTolerance * b.scale;
  for (int j = 0; j < n; ++j) {
    const double slope = sign * q[j];
    const double v = p[j] + slope * y;
    if (kUpper ? (v <= b.value + tol && slope > b.slope)
               : (v >= b.value - tol && slope < b.slope)) {
      b.index = j;
      b.slope = slope;
    }
  }
  return b;
}

}  // namespace

void StageLines::Add(double alpha, double beta, double gamma) {
  if (alpha > 0.0) {
    AddUpper(gamma / alpha, -beta / alpha);
  } else if (alpha < 0.0) {
    AddLower(gamma / alpha, -beta / alpha);
  } else if (beta > 0.0) {
    AddXMax(gamma / beta);
  } else if (beta < 0.0) {
    AddXMin(gamma / beta);
  } else if (gamma < 0.0) {
    contradictory_ = true;
  }
}

void StageLines::AddBand(double a, double b, double c) {
  if (a != 0.0) {
    const double r = 1.0 / a, q = -b * r, w = c * std::abs(r);
    AddUpper(w, q);
    AddLower(-w, q);
  } else if (b != 0.0) {
    AddXMax(c / std::abs(b));
    AddXMin(-c / std::abs(b));
  }
}

bool ExtremeX(const StageLines& h, int sign, double* x_out) {
  if (h.contradictory()) return false;
  // Bounds on y = sign·x from the constraints without u.
  const double yhi = sign > 0 ? h.x_max() : -h.x_min();
  const double ylo = sign > 0 ? h.x_min() : -h.x_max();
  if (!(yhi < kInf)) return false;
  if (ylo > yhi + kLpTolerance * (std::abs(ylo) + std::abs(yhi))) return false;
  double y = yhi;
  const int max_steps = h.uppers() + h.lowers() + 4;
  for (int step = 0; step < max_steps; ++step) {
    Binding upper = Bind<true>(h.up_p(), h.up_q(), h.uppers(), sign, y);
    Binding lower = Bind<false>(h.lo_p(), h.lo_q(), h.lowers(), sign, y);
    if (upper.index < 0 || lower.index < 0 ||
        upper.value >= lower.value - kLpTolerance * (upper.scale + lower.scale)) {
      *x_out = sign * y;
      return true;
    }
    // The root of the piece U_k − L_j of g: where the two lines meet. The piece must grow
    // towards smaller y (slope < 0), else g < 0 everywhere left of y too.
    double dslope = upper.slope - lower.slope;
    if (!(dslope < 0.0)) {
      upper = BindCarefully<true>(h.up_p(), h.up_q(), h.uppers(), sign, y);
      lower = BindCarefully<false>(h.lo_p(), h.lo_q(), h.lowers(), sign, y);
      dslope = upper.slope - lower.slope;
      if (!(dslope < 0.0)) return false;
    }
    const double root = (h.lo_p()[lower.index] - h.up_p()[upper.index]) / dslope;
    if (!(root < y)) {  // rounding: g(y) is negative only by a rounding error
      *x_out = sign * y;
      return true;
    }
    if (root < ylo - kLpTolerance * (std::abs(ylo) + std::abs(root))) return false;
    y = std::max(root, ylo);
  }
  return false;
}

UBounds UInterval(const StageLines& h, double x) {
  UBounds b{-kInf, kInf, 0.0, 0.0};
  int hi_index = -1, lo_index = -1;
  for (int j = 0; j < h.uppers(); ++j) {
    const double v = h.up_p()[j] + h.up_q()[j] * x;
    if (v < b.hi) {
      b.hi = v;
      hi_index = j;
    }
  }
  for (int j = 0; j < h.lowers(); ++j) {
    const double v = h.lo_p()[j] + h.lo_q()[j] * x;
    if (v > b.lo) {
      b.lo = v;
      lo_index = j;
    }
  }
  if (hi_index >= 0) b.hi_scale = std::abs(h.up_p()[hi_index]) + std::abs(h.up_q()[hi_index] * x);
  if (lo_index >= 0) b.lo_scale = std::abs(h.lo_p()[lo_index]) + std::abs(h.lo_q()[lo_index] * x);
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
