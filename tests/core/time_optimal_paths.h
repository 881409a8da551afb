#pragma once
// Analytic geometric paths for the time-optimal scaling tests: a joint-space line plus sums of
// sines, q_i(s) = c_i + d_i·s + Σ_h (A_ih sin(ω_h s) + B_ih cos(ω_h s)), with exact derivatives of
// every order (the tests use up to the fourth to bound the error between grid points).

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <random>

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

}  // namespace geodesic::testing
