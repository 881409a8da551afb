// Geometry written once for every Metric: validation, definiteness, Christoffel symbols and the
// geodesic acceleration.

#include "geodesic/metric.h"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "common/format.h"

namespace geodesic {

using internal::FormatDouble;
using internal::FormatPoint;

void MetricEval::Resize(int n, int order) {
  if (g.rows() != n || g.cols() != n) g.resize(n, n);
  // Lower orders leave the higher-order arrays allocated (and stale) so that alternating
  // order-0 and order-1 evaluations through one workspace never reallocate.
  if (order >= 1) {
    if (dg.size() != static_cast<size_t>(n)) dg.resize(n);
    for (MatrixXd& m : dg) {
      if (m.rows() != n || m.cols() != n) m.resize(n, n);
    }
  }
  if (order >= 2) {
    if (d2g.size() != static_cast<size_t>(n) * n) d2g.resize(static_cast<size_t>(n) * n);
    for (MatrixXd& m : d2g) {
      if (m.rows() != n || m.cols() != n) m.resize(n, n);
    }
  }
}

Status ValidateFiniteVector(const VectorRef& v, int expected_size, const std::string& field) {
  if (v.size() != expected_size) {
    return InvalidArgumentError(field, "expected " + std::to_string(expected_size) +
                                           " entries, got " + std::to_string(v.size()));
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return InvalidArgumentError(field + "[" + std::to_string(i) + "]",
                                  internal::NonFiniteReason(v[i]));
    }
  }
  return OkStatus();
}

Status ValidateConfiguration(const Metric& metric, const VectorRef& q, const std::string& field) {
  return ValidateCoordinates(q, metric.dim(), field);
}

Status ValidateCoordinates(const VectorRef& q, int expected_size, const std::string& field) {
  GEODESIC_RETURN_IF_ERROR(ValidateFiniteVector(q, expected_size, field));
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (std::abs(q[i]) > kMaxCoordinate) {
      return InvalidArgumentError(field + "[" + std::to_string(i) + "]",
                                  "must be within ±1e15 (joint coordinates this solver accepts), "
                                  "got " +
                                      FormatDouble(q[i]));
    }
  }
  return OkStatus();
}

double CholeskyRcond(const Eigen::LLT<MatrixXd>& llt) {
  const auto diag = llt.matrixLLT().diagonal();
  if (diag.size() == 0) return 0.0;
  const double lo = diag.cwiseAbs().minCoeff();
  const double hi = diag.cwiseAbs().maxCoeff();
  if (!(hi > 0.0) || !std::isfinite(hi)) return 0.0;
  const double r = lo / hi;
  return r * r;
}

Status CheckPositiveDefinite(const Metric& metric, const VectorRef& q, const std::string& field,
                             GeometryWorkspace* ws, double min_rcond) {
  GEODESIC_RETURN_IF_ERROR(ValidateConfiguration(metric, q, field));
  const std::string where = " (at " + field + " = " + FormatPoint(q) + ")";
  if (std::optional<std::string> why = metric.StructuralRankDeficiency()) {
    return FailedPreconditionError(field, *why + where);
  }
  const int n = metric.dim();
  ws->eval.Resize(n, 0);
  metric.Evaluate(q, 0, &ws->eval);
  ++ws->metric_evaluations;
  const MatrixXd& g = ws->eval.g;
  if (!g.allFinite()) {
    return FailedPreconditionError(
        field, metric.Describe() + " has non-finite entries at q = " + FormatPoint(q));
  }
  const double scale = g.cwiseAbs().maxCoeff();
  if ((g - g.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    return FailedPreconditionError(
        field, metric.Describe() + " is not symmetric at q = " + FormatPoint(q));
  }
  ws->llt.compute(g);
  if (ws->llt.info() != Eigen::Success) {
    // Error path only: the eigenvalues tell an indefinite metric from a singular one.
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(g, Eigen::EigenvaluesOnly);
    const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().cwiseAbs().maxCoeff();
    if (lo < -1e-12 * hi) {
      return FailedPreconditionError(
          field, metric.Describe() + " is not positive definite at q = " + FormatPoint(q) +
                     ": smallest eigenvalue " + FormatDouble(lo) + " (largest |eigenvalue| " +
                     FormatDouble(hi) + ")");
    }
    return FailedPreconditionError(
        field, metric.Describe() + " is singular at q = " + FormatPoint(q) +
                   ": smallest eigenvalue " + FormatDouble(lo) + " of " + FormatDouble(hi));
  }
  const double rcond = CholeskyRcond(ws->llt);
  if (!(rcond >= min_rcond)) {
    return FailedPreconditionError(
        field, metric.Describe() + " is singular at q = " + FormatPoint(q) + ": rcond " +
                   FormatDouble(rcond) + " < " + FormatDouble(min_rcond));
  }
  return OkStatus();
}

StatusOr<std::vector<MatrixXd>> ChristoffelSymbols(const Metric& metric, const VectorRef& q) {
  GeometryWorkspace ws;
  GEODESIC_RETURN_IF_ERROR(CheckPositiveDefinite(metric, q, "q", &ws));
  const int n = metric.dim();
  ws.eval.Resize(n, 1);
  metric.Evaluate(q, 1, &ws.eval);
  const std::vector<MatrixXd>& dg = ws.eval.dg;
  // First kind: Γ_mjk = ½(∂_j g_km + ∂_k g_jm − ∂_m g_jk); second kind: Γ^i_jk = g^{im} Γ_mjk.
  std::vector<MatrixXd> gamma(n, MatrixXd::Zero(n, n));
  VectorXd first(n);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < n; ++k) {
      for (int m = 0; m < n; ++m) {
        first[m] = 0.5 * (dg[j](k, m) + dg[k](j, m) - dg[m](j, k));
      }
      const VectorXd second = ws.llt.solve(first);
      for (int i = 0; i < n; ++i) gamma[i](j, k) = second[i];
    }
  }
  return gamma;
}

bool GeodesicAcceleration(const Metric& metric, const VectorRef& q, const VectorRef& qd,
                          GeometryWorkspace* ws, VectorXd* acc, double* rcond) {
  const int n = metric.dim();
  if (ws->tmp.size() != n) ws->tmp.resize(n);
  ++ws->metric_evaluations;
  const bool fast = metric.GeodesicForce(q, qd, &ws->eval.g, &ws->tmp);
  if (!fast) {
    ws->eval.Resize(n, 1);
    metric.Evaluate(q, 1, &ws->eval);
  }
  ws->llt.compute(ws->eval.g);
  const double rc = ws->llt.info() == Eigen::Success ? CholeskyRcond(ws->llt) : 0.0;
  if (rcond != nullptr) *rcond = rc;
  if (!(rc > 0.0) || !std::isfinite(rc)) return false;
  if (fast) {
    if (acc->size() != n) acc->resize(n);
    *acc = ws->llt.solve(ws->tmp);
    return acc->allFinite();
  }

  // rhs_i = −Σ_m (∂_m g q̇)_i q̇_m + ½ q̇ᵀ ∂_i g q̇, accumulated in one pass over each ∂_m g.
  double* rhs = ws->tmp.data();
  for (int i = 0; i < n; ++i) rhs[i] = 0.0;
  for (int m = 0; m < n; ++m) {
    const MatrixXd& d = ws->eval.dg[m];
    double quad = 0.0;
    for (int i = 0; i < n; ++i) {
      double w = 0.0;
      for (int k = 0; k < n; ++k) w += d(i, k) * qd[k];
      rhs[i] -= w * qd[m];
      quad += qd[i] * w;
    }
    rhs[m] += 0.5 * quad;
  }
  if (acc->size() != n) acc->resize(n);
  *acc = ws->tmp;
  ws->llt.solveInPlace(*acc);
  return acc->allFinite();
}

double MetricSpeedSquared(const Metric& metric, const VectorRef& q, const VectorRef& qd,
                          GeometryWorkspace* ws) {
  const int n = metric.dim();
  ws->eval.Resize(n, 0);
  metric.Evaluate(q, 0, &ws->eval);
  ++ws->metric_evaluations;
  const MatrixXd& g = ws->eval.g;
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    double w = 0.0;
    for (int k = 0; k < n; ++k) w += g(i, k) * qd[k];
    s += qd[i] * w;
  }
  return s;
}

}  // namespace geodesic
