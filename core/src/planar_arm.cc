// The paper's planar serial arm: n revolute joints, point masses at the link tips.
//
// With φ_j = θ_1 + … + θ_j and u_j = (−sin φ_j, cos φ_j), column a of the Jacobian of tip i is
// Σ_{a<=j<=i} l_j u_j. Since u_j·u_k = cos(φ_j − φ_k), every metric of the family
//   g = Σ_i w_i J_iᵀ J_i  (G: w = e_n, M: w = m, c·G + d·M: w = c e_n + d m)
// reduces to g_ab = Σ_{j>=a, k>=b} W_max(j,k) l_j l_k cos(φ_j − φ_k), W_p = Σ_{i>=p} w_i,
// a 2D suffix sum of a pair matrix. ∂(φ_j − φ_k)/∂θ_c = [c<=j] − [c<=k], so each derivative
// order only swaps cos for −sin / −cos and multiplies by that ±1 factor: exact and closed form.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "geodesic/robot.h"

namespace geodesic {

namespace {

// In-place 2D suffix sum: m(a, b) <- Σ_{j>=a, k>=b} m(j, k).
void SuffixSum2D(int n, MatrixXd* m) {
  MatrixXd& s = *m;
  for (int a = n - 1; a >= 0; --a) {
    for (int b = n - 1; b >= 0; --b) {
      double v = s(a, b);
      if (a + 1 < n) v += s(a + 1, b);
      if (b + 1 < n) v += s(a, b + 1);
      if (a + 1 < n && b + 1 < n) v -= s(a + 1, b + 1);
      s(a, b) = v;
    }
  }
}

// [c <= j] − [c <= k] ∈ {−1, 0, 1}.
inline int AngleSign(int c, int j, int k) { return (c <= j ? 1 : 0) - (c <= k ? 1 : 0); }

}  // namespace

JointLimits JointLimits::Unbounded(int n, bool periodic) {
  JointLimits limits;
  limits.lower = VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  limits.upper = VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  limits.periodic.assign(n, periodic);
  return limits;
}

bool JointLimits::IsBounded(int joint) const {
  return std::isfinite(lower[joint]) || std::isfinite(upper[joint]);
}

Status JointLimits::Validate(int n, const std::string& prefix) const {
  const auto size_error = [&](const char* name, size_t got) {
    return InvalidArgumentError(prefix + "." + name, "expected " + std::to_string(n) +
                                                         " entries, got " + std::to_string(got));
  };
  if (lower.size() != n) return size_error("lower", lower.size());
  if (upper.size() != n) return size_error("upper", upper.size());
  if (periodic.size() != static_cast<size_t>(n)) return size_error("periodic", periodic.size());
  for (int i = 0; i < n; ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    if (std::isnan(lower[i])) return InvalidArgumentError(prefix + ".lower" + idx, "is NaN");
    if (std::isnan(upper[i])) return InvalidArgumentError(prefix + ".upper" + idx, "is NaN");
    if (lower[i] > upper[i]) {
      return InvalidArgumentError(prefix + ".lower" + idx,
                                  "lower bound " + std::to_string(lower[i]) +
                                      " exceeds upper bound " + std::to_string(upper[i]));
    }
  }
  return OkStatus();
}

Status JointLimits::Contains(const VectorRef& q, const std::string& field) const {
  if (q.size() != lower.size()) {
    return InvalidArgumentError(field, "expected " + std::to_string(lower.size()) +
                                           " entries, got " + std::to_string(q.size()));
  }
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!(q[i] >= lower[i] && q[i] <= upper[i])) {
      return OutOfRangeError(field + "[" + std::to_string(i) + "]",
                             std::to_string(q[i]) + " is outside the joint limits [" +
                                 std::to_string(lower[i]) + ", " + std::to_string(upper[i]) + "]");
    }
  }
  return OkStatus();
}

void Robot::CombinedMetric(const VectorRef& q, double c, double d, int order,
                           MetricEval* out) const {
  thread_local MetricEval kinetic;
  const int n = dof();
  out->Resize(n, order);
  kinetic.Resize(n, order);
  ArcLengthMetric(q, order, out);
  KineticMetric(q, order, &kinetic);
  out->g = c * out->g + d * kinetic.g;
  if (order >= 1) {
    for (int k = 0; k < n; ++k) out->dg[k] = c * out->dg[k] + d * kinetic.dg[k];
  }
  if (order >= 2) {
    for (size_t k = 0; k < out->d2g.size(); ++k) {
      out->d2g[k] = c * out->d2g[k] + d * kinetic.d2g[k];
    }
  }
}

StatusOr<std::shared_ptr<const PlanarArm>> PlanarArm::Create(std::string name,
                                                             std::vector<double> lengths,
                                                             std::vector<double> masses) {
  const int n = static_cast<int>(lengths.size());
  return Create(std::move(name), std::move(lengths), std::move(masses),
                JointLimits::Unbounded(n, /*periodic=*/true));
}

StatusOr<std::shared_ptr<const PlanarArm>> PlanarArm::Create(std::string name,
                                                             std::vector<double> lengths,
                                                             std::vector<double> masses,
                                                             JointLimits limits) {
  if (lengths.empty()) return InvalidArgumentError("lengths", "need at least one link");
  if (lengths.size() > static_cast<size_t>(kMaxJoints)) {
    return InvalidArgumentError("lengths", "at most " + std::to_string(kMaxJoints) +
                                               " links are supported, got " +
                                               std::to_string(lengths.size()));
  }
  if (masses.size() != lengths.size()) {
    return InvalidArgumentError("masses", "expected " + std::to_string(lengths.size()) +
                                              " entries (one per link), got " +
                                              std::to_string(masses.size()));
  }
  const auto check = [](const std::vector<double>& v, const char* field) -> Status {
    for (size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i]) || v[i] <= 0.0) {
        return InvalidArgumentError(std::string(field) + "[" + std::to_string(i) + "]",
                                    "must be finite and > 0, got " + std::to_string(v[i]));
      }
    }
    return OkStatus();
  };
  GEODESIC_RETURN_IF_ERROR(check(lengths, "lengths"));
  GEODESIC_RETURN_IF_ERROR(check(masses, "masses"));
  GEODESIC_RETURN_IF_ERROR(limits.Validate(static_cast<int>(lengths.size()), "limits"));
  return std::shared_ptr<const PlanarArm>(
      new PlanarArm(std::move(name), std::move(lengths), std::move(masses), std::move(limits)));
}

PlanarArm::PlanarArm(std::string name, std::vector<double> lengths, std::vector<double> masses,
                     JointLimits limits)
    : name_(std::move(name)),
      lengths_(std::move(lengths)),
      masses_(std::move(masses)),
      limits_(std::move(limits)) {}

Eigen::Vector3d PlanarArm::TipPosition(const VectorRef& q, int link) const {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  double phi = 0.0;
  for (int j = 0; j <= link; ++j) {
    phi += q[j];
    x.x() += lengths_[j] * std::cos(phi);
    x.y() += lengths_[j] * std::sin(phi);
  }
  return x;
}

Eigen::Vector3d PlanarArm::EndEffectorPosition(const VectorRef& q) const {
  return TipPosition(q, dof() - 1);
}

void PlanarArm::WeightedMetric(const VectorRef& q, const double* weights, int order,
                               MetricEval* out) const {
  const int n = dof();
  out->Resize(n, order);
  // Uninitialised on purpose: only the first n entries are used (zeroing 64 would cost more
  // than the whole evaluation of a 2R arm).
  std::array<double, kMaxJoints> cs, sn, tail;
  // g depends on angle differences only, so θ_1 drops out: use ψ_j = φ_j − θ_1 (ψ_1 = 0) and
  // save one sincos per evaluation.
  double psi = 0.0;
  cs[0] = 1.0;
  sn[0] = 0.0;
  for (int j = 1; j < n; ++j) {
    psi += q[j];
    cs[j] = std::cos(psi);
    sn[j] = std::sin(psi);
  }
  double acc = 0.0;
  for (int p = n - 1; p >= 0; --p) tail[p] = (acc += weights[p]);

  // Pair coefficients W_max(j,k) l_j l_k; cos and sin of φ_j − φ_k from the addition formulas.
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < n; ++k) {
      const double w = tail[std::max(j, k)] * lengths_[j] * lengths_[k];
      const double cjk = cs[j] * cs[k] + sn[j] * sn[k];
      out->g(j, k) = w * cjk;
      if (order >= 1) {
        const double sjk = sn[j] * cs[k] - cs[j] * sn[k];
        for (int c = 0; c < n; ++c) out->dg[c](j, k) = -w * sjk * AngleSign(c, j, k);
      }
      if (order >= 2) {
        for (int c = 0; c < n; ++c) {
          const int sc = AngleSign(c, j, k);
          for (int e = 0; e < n; ++e) {
            out->d2g[c * n + e](j, k) = -w * cjk * sc * AngleSign(e, j, k);
          }
        }
      }
    }
  }
  SuffixSum2D(n, &out->g);
  if (order >= 1) {
    for (int c = 0; c < n; ++c) SuffixSum2D(n, &out->dg[c]);
  }
  if (order >= 2) {
    for (int k = 0; k < n * n; ++k) SuffixSum2D(n, &out->d2g[k]);
  }
}

void PlanarArm::ArcLengthMetric(const VectorRef& q, int order, MetricEval* out) const {
  std::array<double, kMaxJoints> w;
  std::fill_n(w.begin(), dof(), 0.0);
  w[dof() - 1] = 1.0;
  WeightedMetric(q, w.data(), order, out);
}

void PlanarArm::KineticMetric(const VectorRef& q, int order, MetricEval* out) const {
  WeightedMetric(q, masses_.data(), order, out);
}

void PlanarArm::CombinedMetric(const VectorRef& q, double c, double d, int order,
                               MetricEval* out) const {
  std::array<double, kMaxJoints> w;
  const int n = dof();
  for (int i = 0; i < n; ++i) w[i] = d * masses_[i];
  w[n - 1] += c;
  WeightedMetric(q, w.data(), order, out);
}

std::shared_ptr<const PlanarArm> PaperPlanar2R() {
  static const std::shared_ptr<const PlanarArm> arm =
      *PlanarArm::Create("planar2r", {1.0, 1.0}, {1.0, 1.0});
  return arm;
}

std::shared_ptr<const PlanarArm> PaperPlanar3R() {
  static const std::shared_ptr<const PlanarArm> arm =
      *PlanarArm::Create("planar3r", {1.0, 1.0, 1.0}, {1.0, 1.0, 1.0});
  return arm;
}

}  // namespace geodesic
