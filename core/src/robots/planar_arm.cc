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
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "geodesic/planar_arm.h"

#include "common/format.h"

namespace geodesic {

using internal::FormatDouble;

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

StatusOr<std::shared_ptr<const PlanarArm>> PlanarArm::Create(std::string name,
                                                             std::vector<double> link_lengths,
                                                             std::vector<double> tip_masses) {
  const int n = static_cast<int>(link_lengths.size());
  return Create(std::move(name), std::move(link_lengths), std::move(tip_masses),
                JointLimits::Unbounded(n, /*periodic=*/true));
}

StatusOr<std::shared_ptr<const PlanarArm>> PlanarArm::Create(std::string name,
                                                             std::vector<double> link_lengths,
                                                             std::vector<double> tip_masses,
                                                             JointLimits limits) {
  if (link_lengths.empty()) return InvalidArgumentError("link_lengths", "need at least one link");
  if (link_lengths.size() > static_cast<size_t>(kMaxJoints)) {
    return InvalidArgumentError("link_lengths", "at most " + std::to_string(kMaxJoints) +
                                                    " links are supported, got " +
                                                    std::to_string(link_lengths.size()));
  }
  if (tip_masses.size() != link_lengths.size()) {
    return InvalidArgumentError("tip_masses", "expected " + std::to_string(link_lengths.size()) +
                                                  " entries (one per link), got " +
                                                  std::to_string(tip_masses.size()));
  }
  const auto check = [](const std::vector<double>& v, const char* field) -> Status {
    for (size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i]) || v[i] <= 0.0) {
        return InvalidArgumentError(std::string(field) + "[" + std::to_string(i) + "]",
                                    "must be finite and > 0, got " + FormatDouble(v[i]));
      }
    }
    return OkStatus();
  };
  GEODESIC_RETURN_IF_ERROR(check(link_lengths, "link_lengths"));
  GEODESIC_RETURN_IF_ERROR(check(tip_masses, "tip_masses"));
  GEODESIC_RETURN_IF_ERROR(
      limits.Validate(static_cast<int>(link_lengths.size())).WithFieldPrefix("limits"));
  return std::shared_ptr<const PlanarArm>(new PlanarArm(std::move(name), std::move(link_lengths),
                                                        std::move(tip_masses), std::move(limits)));
}

PlanarArm::PlanarArm(std::string name, std::vector<double> lengths, std::vector<double> masses,
                     JointLimits limits)
    : name_(std::move(name)),
      lengths_(std::move(lengths)),
      masses_(std::move(masses)),
      limits_(std::move(limits)) {
  for (int i = 0; i < dof(); ++i) {
    JointInfo joint;
    joint.name = "joint" + std::to_string(i + 1);
    joint.lower = limits_.lower[i];
    joint.upper = limits_.upper[i];
    joint.type = limits_.IsPeriodic(i) ? JointType::kContinuous : JointType::kRevolute;
    joints_.push_back(std::move(joint));
  }
  body_names_.emplace_back("base");
  for (int i = 0; i < dof(); ++i) body_names_.push_back("link" + std::to_string(i + 1));
}

std::optional<LinkFrame> PlanarArm::FindLink(std::string_view link) const {
  for (size_t b = 0; b < body_names_.size(); ++b) {
    if (link == body_names_[b]) {
      LinkFrame frame;
      frame.body = static_cast<int>(b);
      return frame;
    }
  }
  return std::nullopt;
}

void PlanarArm::ComputeBodyKinematics(const VectorRef& q, BodyKinematics* out) const {
  const int n = dof();
  out->Resize(n + 1, n);
  out->rotation[0].setIdentity();
  out->position.col(0).setZero();
  double phi = 0.0;
  Eigen::Vector2d joint = Eigen::Vector2d::Zero();  // joint i's position
  for (int i = 0; i < n; ++i) {
    phi += q[i];
    const double c = std::cos(phi), s = std::sin(phi);
    Eigen::Matrix3d& r = out->rotation[static_cast<size_t>(i) + 1];
    r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
    out->position.col(i + 1) << joint.x(), joint.y(), 0.0;
    out->axis.col(i) = Eigen::Vector3d::UnitZ();
    joint += lengths_[i] * Eigen::Vector2d(c, s);
  }
}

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

std::vector<Eigen::Vector3d> PlanarArm::ChainPoints(const VectorRef& q) const {
  std::vector<Eigen::Vector3d> points(static_cast<size_t>(dof()) + 1, Eigen::Vector3d::Zero());
  double phi = 0.0;
  for (int j = 0; j < dof(); ++j) {
    phi += q[j];
    points[static_cast<size_t>(j) + 1] =
        points[static_cast<size_t>(j)] +
        lengths_[j] * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
  }
  return points;
}

void PlanarArm::EndEffectorJacobian(const VectorRef& q, Eigen::Matrix3Xd* jv,
                                    Eigen::Matrix3Xd* jw) const {
  // Column a of J_v: Σ_{j>=a} l_j u_j with u_j = (−sin φ_j, cos φ_j); J_ω = e_z for every joint.
  const int n = dof();
  const std::vector<Eigen::Vector3d> points = ChainPoints(q);
  const Eigen::Vector3d& tip = points.back();
  jv->setZero(3, n);
  jw->setZero(3, n);
  for (int a = 0; a < n; ++a) {
    const Eigen::Vector3d r = tip - points[static_cast<size_t>(a)];
    jv->col(a) << -r.y(), r.x(), 0.0;
    (*jw)(2, a) = 1.0;
  }
}

void PlanarArm::TipWeightedMetric(const VectorRef& q, const double* weights, int order,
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

void PlanarArm::WeightedMetric(const VectorRef& q, const MetricWeights& w, int order,
                               MetricEval* out) const {
  // G = J_vᵀJ_v is the family with all weight on the last tip, M the one with the tip masses.
  std::array<double, kMaxJoints> tip_weights;
  const int n = dof();
  for (int i = 0; i < n; ++i) tip_weights[i] = w.kinetic * masses_[i];
  tip_weights[n - 1] += w.arc_length;
  TipWeightedMetric(q, tip_weights.data(), order, out);
  // J_ω = (1, …, 1): a constant term, no derivatives.
  if (w.rotation != 0.0) out->g.array() += w.rotation;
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
