#pragma once
// Reusable checks for core tests: seeded random configurations, finite-difference derivatives
// of a Metric, finite-difference Christoffel symbols, simple reference metrics and matchers.
//
// Header-only so every test executable (including the two-point solver's) can include it.

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "geodesic/metric.h"
#include "geodesic/status.h"

namespace geodesic::testing {

/// A std::mt19937_64 whose seed is printed and recorded in the test XML, so any failure can be
/// replayed.
/// A VectorXd from a brace list: Vec({1.0, 2.0}).
inline VectorXd Vec(std::initializer_list<double> v) {
  VectorXd out(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

inline std::mt19937_64 SeededRng(std::uint64_t seed) {
  std::cout << "[ seed     ] " << seed << std::endl;
  ::testing::Test::RecordProperty("seed", std::to_string(seed));
  return std::mt19937_64(seed);
}

/// Uniform random vector in [lo, hi]^n.
inline VectorXd RandomVector(std::mt19937_64& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

/// g(q) at order 0.
inline MatrixXd EvalG(const Metric& metric, const VectorRef& q) {
  MetricEval e;
  e.Resize(metric.dim(), 0);
  metric.Evaluate(q, 0, &e);
  return e.g;
}

/// Full evaluation at `order`.
inline MetricEval EvalMetric(const Metric& metric, const VectorRef& q, int order) {
  MetricEval e;
  e.Resize(metric.dim(), order);
  metric.Evaluate(q, order, &e);
  return e;
}

/// Central difference of g along q_k: (g(q + h e_k) − g(q − h e_k)) / 2h. O(h²) accurate.
inline MatrixXd FiniteDifferenceDg(const Metric& metric, const VectorRef& q, int k,
                                   double h = 1e-6) {
  VectorXd qp = q, qm = q;
  qp[k] += h;
  qm[k] -= h;
  return (EvalG(metric, qp) - EvalG(metric, qm)) / (2.0 * h);
}

/// Central difference of the exact ∂g/∂q_l along q_k: an independent check of d2g[k*n+l].
inline MatrixXd FiniteDifferenceD2g(const Metric& metric, const VectorRef& q, int k, int l,
                                    double h = 1e-6) {
  VectorXd qp = q, qm = q;
  qp[k] += h;
  qm[k] -= h;
  return (EvalMetric(metric, qp, 1).dg[l] - EvalMetric(metric, qm, 1).dg[l]) / (2.0 * h);
}

/// Christoffel symbols of the second kind from finite-difference ∂g, with the textbook formula
/// Γ^i_jk = ½ g^{im}(∂_j g_km + ∂_k g_jm − ∂_m g_jk) and an explicit inverse.
inline std::vector<MatrixXd> FiniteDifferenceChristoffel(const Metric& metric, const VectorRef& q,
                                                         double h = 1e-6) {
  const int n = metric.dim();
  std::vector<MatrixXd> dg(n);
  for (int k = 0; k < n; ++k) dg[k] = FiniteDifferenceDg(metric, q, k, h);
  const MatrixXd ginv = EvalG(metric, q).inverse();
  std::vector<MatrixXd> gamma(n, MatrixXd::Zero(n, n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int m = 0; m < n; ++m)
          gamma[i](j, k) += 0.5 * ginv(i, m) * (dg[j](k, m) + dg[k](j, m) - dg[m](j, k));
  return gamma;
}

/// Max-abs difference of two matrices relative to max(1, |b|_max).
inline double RelativeMaxDiff(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

/// g = A (constant SPD matrix): the Euclidean metric in skewed coordinates. Geodesics are
/// straight lines at constant speed; the distance is √(ΔqᵀAΔq).
class ConstantMetric final : public Metric {
 public:
  explicit ConstantMetric(MatrixXd a) : a_(std::move(a)) {}
  int dim() const override { return static_cast<int>(a_.rows()); }
  std::string Describe() const override { return "constant test metric"; }
  void Evaluate(const VectorRef&, int order, MetricEval* out) const override {
    out->Resize(dim(), order);
    out->g = a_;
    if (order >= 1)
      for (auto& m : out->dg) m.setZero();
    if (order >= 2)
      for (auto& m : out->d2g) m.setZero();
  }

 private:
  MatrixXd a_;
};

/// g = diag(1, 1, -1) style indefinite or otherwise arbitrary metric at every q: for testing
/// the definiteness checks.
class FixedMatrixMetric final : public Metric {
 public:
  explicit FixedMatrixMetric(MatrixXd g) : g_(std::move(g)) {}
  int dim() const override { return static_cast<int>(g_.rows()); }
  std::string Describe() const override { return "fixed test matrix"; }
  void Evaluate(const VectorRef&, int order, MetricEval* out) const override {
    out->Resize(dim(), order);
    out->g = g_;
    if (order >= 1)
      for (auto& m : out->dg) m.setZero();
    if (order >= 2)
      for (auto& m : out->d2g) m.setZero();
  }

 private:
  MatrixXd g_;
};

/// Matches a Status (or StatusOr) with the given code and field.
MATCHER_P2(IsErrorWithField, code, field,
           std::string("is an error ") + StatusCodeName(code) + " on field \"" + field + "\"") {
  const Status& s = [&]() -> const Status& {
    if constexpr (std::is_same_v<std::decay_t<arg_type>, Status>) {
      return arg;
    } else {
      return arg.status();
    }
  }();
  *result_listener << "status is " << s.ToString();
  return !s.ok() && s.code() == code && s.field() == field;
}

/// Matches a Status (or StatusOr) that is OK.
MATCHER(IsOk, "is OK") {
  const Status& s = [&]() -> const Status& {
    if constexpr (std::is_same_v<std::decay_t<arg_type>, Status>) {
      return arg;
    } else {
      return arg.status();
    }
  }();
  *result_listener << "status is " << s.ToString();
  return s.ok();
}

}  // namespace geodesic::testing
