#pragma once
// Shared by the time-optimal scaling tests: analytic geometric paths (a joint-space line plus sums
// of sines, q_i(s) = c_i + d_i·s + Σ_h (A_ih sin(ω_h s) + B_ih cos(ω_h s)), with exact derivatives
// of every order; the tests use up to the fourth to bound the error between grid points), the
// closed-form optimum on a line, limits and options, and a least-squares order fit.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "core/test_util.h"
#include "geodesic/time_optimal.h"

namespace geodesic::testing {

class AnalyticPath final : public GeometricPath {
 public:
  AnalyticPath(VectorXd c, VectorXd d, MatrixXd a, MatrixXd b, VectorXd omega)
      : c_(std::move(c)),
        d_(std::move(d)),
        a_(std::move(a)),
        b_(std::move(b)),
        omega_(std::move(omega)) {}

  int dim() const override { return static_cast<int>(c_.size()); }

  void Evaluate(double s, VectorXd* q, VectorXd* dq, VectorXd* ddq) const override {
    if (q) *q = Derivative(0, s);
    if (dq) *dq = Derivative(1, s);
    if (ddq) *ddq = Derivative(2, s);
  }

  bool EvaluateThirdDerivative(double s, VectorXd* dddq) const override {
    if (!exact_third_) return false;
    *dddq = Derivative(3, s);
    return true;
  }

  /// The m-th derivative in s (m >= 0).
  VectorXd Derivative(int m, double s) const {
    VectorXd out = VectorXd::Zero(dim());
    if (m == 0) out = c_ + d_ * s;
    if (m == 1) out = d_;
    for (int h = 0; h < omega_.size(); ++h) {
      const double w = omega_[h];
      const double phase = w * s + m * std::numbers::pi / 2;
      const double scale = std::pow(w, m);
      out += scale * (a_.col(h) * std::sin(phase) + b_.col(h) * std::cos(phase));
    }
    return out;
  }

  /// Whether EvaluateThirdDerivative answers (else the library differentiates q'').
  void set_exact_third(bool exact) { exact_third_ = exact; }

 private:
  VectorXd c_, d_;
  MatrixXd a_, b_;
  VectorXd omega_;
  bool exact_third_ = true;
};

/// q(s) = q0 + s·Δ.
inline std::shared_ptr<AnalyticPath> LinePath(const VectorXd& q0, const VectorXd& delta) {
  const int n = static_cast<int>(q0.size());
  return std::make_shared<AnalyticPath>(q0, delta, MatrixXd::Zero(n, 0), MatrixXd::Zero(n, 0),
                                        VectorXd::Zero(0));
}

/// A circle of radius r about (cx, cy) in two joints, `turns` times around: q = c + r(cos 2πts,
/// sin 2πts).
inline std::shared_ptr<AnalyticPath> CirclePath(double r, double turns) {
  MatrixXd a = MatrixXd::Zero(2, 1), b = MatrixXd::Zero(2, 1);
  b(0, 0) = r;
  a(1, 0) = r;
  return std::make_shared<AnalyticPath>(Vec({0.3, -0.2}), VectorXd::Zero(2), a, b,
                                        Vec({2 * std::numbers::pi * turns}));
}

/// A smooth random path in n joints: a line of slope in [-1, 1] plus `harmonics` sines of
/// frequency hπ (h = 1..harmonics) with amplitudes ~ 0.4/h.
inline std::shared_ptr<AnalyticPath> RandomTrigPath(int n, int harmonics, std::uint64_t seed) {
  std::mt19937_64 rng = SeededRng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  VectorXd c(n), d(n), omega(harmonics);
  MatrixXd a(n, harmonics), b(n, harmonics);
  for (int i = 0; i < n; ++i) {
    c[i] = u(rng);
    d[i] = u(rng);
    for (int h = 0; h < harmonics; ++h) {
      a(i, h) = 0.4 * u(rng) / (h + 1);
      b(i, h) = 0.4 * u(rng) / (h + 1);
    }
  }
  for (int h = 0; h < harmonics; ++h) omega[h] = (h + 1) * std::numbers::pi;
  return std::make_shared<AnalyticPath>(c, d, a, b, omega);
}

inline KinematicLimits Limits(const VectorXd& v, const VectorXd& a,
                              const VectorXd& j = VectorXd()) {
  KinematicLimits l;
  l.max_velocity = v;
  l.max_acceleration = a;
  l.max_jerk = j;
  return l;
}

inline TimeOptimalOptions Options(int intervals, double start = 0.0, double end = 0.0) {
  TimeOptimalOptions o;
  o.grid_intervals = intervals;
  o.start_path_speed = start;
  o.end_path_speed = end;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Straight lines in closed form.
//
// Along q0 + s·Δ, q' = Δ and q'' = 0, so the limits become s-independent bounds on the path
// parameter: ṡ <= ṡmax = min_i v_i/|Δ_i| and |s̈| <= U = min_i a_i/|Δ_i| (the slowest joint's
// ratio decides). In x = ṡ², a constant s̈ = ±U is a line of slope ±2U, so the optimum is
// x*(s) = min(x0 + 2Us, X, x1 + 2U(1 − s)) with X = ṡmax²: accelerate, cruise, brake
// (trapezoid), or, when the two ramps meet below X at x_peak = (x0 + x1 + 2U)/2, accelerate and
// brake (triangle). Its duration:
//   triangle:  T = (2ṡp − ṡ0 − ṡ1)/U with ṡp = √x_peak;
//   trapezoid: T = (2ṡmax − ṡ0 − ṡ1)/U + (1 − s_a − s_d)/ṡmax, s_a = (X − x0)/2U,
//              s_d = (X − x1)/2U.
struct LineCase {
  double X, U, x0, x1;
};

inline double LineDuration(const LineCase& c) {
  const double x_peak = 0.5 * (c.x0 + c.x1 + 2.0 * c.U);
  const double sd0 = std::sqrt(c.x0), sd1 = std::sqrt(c.x1);
  if (x_peak <= c.X) return (2.0 * std::sqrt(x_peak) - sd0 - sd1) / c.U;
  const double vmax = std::sqrt(c.X);
  const double s_a = (c.X - c.x0) / (2.0 * c.U), s_d = (c.X - c.x1) / (2.0 * c.U);
  return (2.0 * vmax - sd0 - sd1) / c.U + (1.0 - s_a - s_d) / vmax;
}

inline double LineX(const LineCase& c, double s) {
  return std::min({c.x0 + 2.0 * c.U * s, c.X, c.x1 + 2.0 * c.U * (1.0 - s)});
}

// The discrete model on N intervals: the backward pass gives K_k = [0, min(X, x1 + 2U(1 − s_k))]
// and the greedy forward pass x_{k+1} = min(x_k + 2UΔs, max K_{k+1}), i.e. x_k = x*(s_k) exactly;
// between grid points ṡ² is linear (constant s̈), so Δt_k = 2Δs/(ṡ_k + ṡ_{k+1}).
inline double LineDurationDiscrete(const LineCase& c, int N) {
  double t = 0.0;
  for (int k = 0; k < N; ++k) {
    t += 2.0 / N /
         (std::sqrt(LineX(c, static_cast<double>(k) / N)) +
          std::sqrt(LineX(c, static_cast<double>(k + 1) / N)));
  }
  return t;
}

// Bound on T_N − T*: on an interval containing a kink of x*, the chord x_lin lies below x* by at
// most D (the gap at the kink), and 1/√a − 1/√b <= (b − a)/(2a^1.5) for 0 < a <= b, so the
// interval takes at most Δs·D/(2 m^1.5) longer (m = min(x_k, x_{k+1}) <= x_lin). Elsewhere x* is
// linear and the chord exact. Infinite when a kink falls into an interval that touches x = 0.
inline double LineErrorBound(const LineCase& c, int N) {
  std::vector<double> kinks;
  const double x_peak = 0.5 * (c.x0 + c.x1 + 2.0 * c.U);
  if (x_peak <= c.X) {
    kinks.push_back((c.x1 - c.x0 + 2.0 * c.U) / (4.0 * c.U));
  } else {
    kinks.push_back((c.X - c.x0) / (2.0 * c.U));
    kinks.push_back(1.0 - (c.X - c.x1) / (2.0 * c.U));
  }
  double bound = 0.0;
  for (double kink : kinks) {
    const int k = std::min(N - 1, static_cast<int>(std::floor(kink * N)));
    const double sa = static_cast<double>(k) / N, sb = static_cast<double>(k + 1) / N;
    const double xa = LineX(c, sa), xb = LineX(c, sb);
    const double chord = xa + (xb - xa) * (kink - sa) * N;
    const double gap = LineX(c, kink) - chord;
    const double m = std::min(xa, xb);
    if (gap <= 0.0) continue;
    if (!(m > 0.0)) return std::numeric_limits<double>::infinity();
    bound += gap / N / (2.0 * std::pow(m, 1.5));
  }
  return bound;
}

inline KinematicLimits SevenJointLimits() {
  return Limits(Vec({1.5, 1.2, 1.8, 1.0, 2.0, 1.6, 1.3}), Vec({4.0, 3.0, 5.0, 2.5, 6.0, 4.5, 3.5}),
                Vec({30.0, 25.0, 40.0, 20.0, 50.0, 35.0, 30.0}));
}

inline KinematicLimits WithoutJerk(KinematicLimits l) {
  l.max_jerk.resize(0);
  return l;
}

/// Least-squares slope of log(error) against log(1/N): the observed order of convergence.
inline double FitOrder(const std::vector<int>& sizes, const std::vector<double>& errors) {
  const int m = static_cast<int>(sizes.size());
  double mh = 0, me = 0;
  for (int i = 0; i < m; ++i) {
    mh += std::log(1.0 / sizes[i]) / m;
    me += std::log(errors[i]) / m;
  }
  double num = 0, den = 0;
  for (int i = 0; i < m; ++i) {
    const double dh = std::log(1.0 / sizes[i]) - mh;
    num += dh * (std::log(errors[i]) - me);
    den += dh * dh;
  }
  return num / den;
}

}  // namespace geodesic::testing
