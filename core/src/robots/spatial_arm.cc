// SpatialArm's evaluations: forward kinematics, Jacobians, M(q) by the composite-rigid-body
// algorithm in world coordinates, the exact derivatives of the weighted metric, and the
// recursive geodesic force.
//
// Notation (0-based joints): S_j is joint j's axis twist in world coordinates, I^c_k the
// composite inertia of bodies k..n−1, F_l = I^c_l S_l, and "×" the motion cross product. Two
// rules give every derivative (shared/notes/spatial-metric-derivatives.md):
//   ∂S_j/∂q_k = S_k × S_j (k < j, else 0),   ∂I^c_m/∂q_k = S_k×*·I^c_p − I^c_p·S_k×  (p =
//   max(m,k)).
// With T_jk = S_j × S_k (= ∂S_k/∂q_j for j < k), P_kl = I^c_k S_l (l < k), and for j ≤ l:
//   M_jl = S_j·F_l,
//   ∂_k M_jl = 0 (k ≤ j);  T_jk·F_l (j < k ≤ l);  T_jk·P_kl + T_lk·P_kj (k > l).
// Differentiating once more with the same rules (a ≤ b the sorted pair (k, r), U_jab = T_ja × S_b,
// Q_bja = I^c_b T_ja), for j < a (else 0):
//   b ≤ l:      U_jab·F_l
//   a ≤ l < b:  U_jab·P_bl + T_lb·Q_bja
//   l < a:      U_jab·P_bl + U_lab·P_bj + T_lb·Q_bja + T_jb·Q_bla.
// For the end-effector point p: J_v,j = v_j + ω_j × p, ∂²p/∂q_j∂q_k = ω_min × J_v,max and
// ∂³p/∂q_a∂q_b∂q_c = ω_a × (ω_b × J_v,c) for a ≤ b ≤ c. For J_ω: ∂ω_j/∂q_k = ω_k × ω_j (k < j)
// and ∂²ω_j/∂q_a∂q_b = ω_a × (ω_b × ω_j) (a ≤ b < j). J_vᵀJ_v and J_ωᵀJ_ω follow by the product
// rule. All of it is checked against finite differences and KDL in tests/core.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "geodesic/spatial_arm.h"
#include "robots/spatial_algebra_internal.h"

namespace geodesic {

namespace internal {

// Per-thread scratch. Grows on first use (and when a bigger arm or a higher order comes along);
// never shrinks, so steady-state evaluations do not allocate.
struct SpatialArmWorkspace {
  std::vector<Eigen::Matrix3d> rot;  // world rotation of body i
  Eigen::Matrix3Xd pos;              // world origin of body i (a point on joint i's axis)
  Matrix6Xd S;                       // S_j
  std::vector<SpatialInertia> body;  // world inertia of body i
  std::vector<SpatialInertia> comp;  // composite I^c_i
  Matrix6Xd F;                       // F_l = I^c_l S_l
  Matrix6Xd T;                       // T(j,k) at column j*n+k, j < k
  Matrix6Xd P;                       // P(k,l) at column k*n+l, l < k
  Matrix6Xd U;                       // U(j,a,b) at column (j*n+a)*n+b, j < a <= b
  Matrix6Xd Q;                       // Q(b,j,a) at column (b*n+j)*n+a, j < a <= b
  Eigen::Matrix3Xd jv, jw;           // J_v, J_ω
  Eigen::Matrix3Xd H;                // H(j,k) = ∂²p/∂q_j∂q_k at column j*n+k
  Eigen::Matrix3Xd Tv;               // ∂³p at column (a*n+b)*n+c, a <= b <= c
  Eigen::Matrix3Xd W;                // W(j,k) = ∂ω_j/∂q_k at column j*n+k, k < j
  Eigen::Matrix3Xd W2;               // ∂²ω_j/∂q_a∂q_b at column (j*n+a)*n+b, a <= b < j
  Eigen::Vector3d pe = Eigen::Vector3d::Zero();  // end-effector position
  // GeodesicForce scratch.
  Matrix6Xd vel, acc;
  Eigen::VectorXd tau;

  template <typename M>
  static void Grow(M* m, Eigen::Index rows, Eigen::Index cols) {
    if (m->cols() < cols) m->resize(rows, cols);
  }

  void Reserve(int n, int order, bool need_m, bool need_v, bool need_w) {
    const Eigen::Index m1 = n, m2 = m1 * m1, m3 = m2 * m1;
    if (static_cast<int>(rot.size()) < n) rot.resize(n);
    Grow(&pos, 3, m1);
    Grow(&S, 6, m1);
    Grow(&jv, 3, m1);
    Grow(&jw, 3, m1);
    if (need_m) {
      if (static_cast<int>(body.size()) < n) body.resize(n);
      if (static_cast<int>(comp.size()) < n) comp.resize(n);
      Grow(&F, 6, m1);
    }
    if (order >= 1 && need_m) {
      Grow(&T, 6, m2);
      Grow(&P, 6, m2);
    }
    if (order >= 1 && need_v) Grow(&H, 3, m2);
    if (order >= 1 && need_w) Grow(&W, 3, m2);
    if (order >= 2 && need_m) {
      Grow(&U, 6, m3);
      Grow(&Q, 6, m3);
    }
    if (order >= 2 && need_v) Grow(&Tv, 3, m3);
    if (order >= 2 && need_w) Grow(&W2, 3, m3);
  }
};

}  // namespace internal

using internal::AxisRotation;
using internal::CrossForce;
using internal::CrossMotion;
using internal::InertiaAtOrigin;
using internal::Matrix6Xd;
using internal::SpatialArmWorkspace;
using internal::SpatialInertia;
using internal::Vector6d;

namespace {

SpatialArmWorkspace& ThreadWorkspace() {
  thread_local SpatialArmWorkspace ws;
  return ws;
}

inline void Sort3(int& a, int& b, int& c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
}

// Copies the upper triangle of the leading n × n block into the lower one.
inline void MirrorUpper(int n, MatrixXd* m) {
  MatrixXd& a = *m;
  for (int l = 0; l < n; ++l) {
    for (int j = 0; j < l; ++j) a(l, j) = a(j, l);
  }
}

// H(j,k) = ∂J_v,j/∂q_k = ω_min(j,k) × J_v,max(j,k) (order >= 1) and
// Tv(a,b,c) = ∂³p/∂q_a∂q_b∂q_c = ω_a × (ω_b × J_v,c) for a <= b <= c (order 2).
void JvDerivatives(int n, int order, SpatialArmWorkspace* ws) {
  const Eigen::Index nn = n;
  if (order >= 1) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d wj = ws->jw.col(j);
      for (int k = j; k < n; ++k) {
        const Eigen::Vector3d h = wj.cross(ws->jv.col(k));
        ws->H.col(j * nn + k) = h;
        ws->H.col(k * nn + j) = h;
      }
    }
  }
  if (order >= 2) {
    for (int a = 0; a < n; ++a) {
      const Eigen::Vector3d wa = ws->jw.col(a);
      for (int b = a; b < n; ++b) {
        const Eigen::Vector3d wb = ws->jw.col(b);
        for (int e = b; e < n; ++e) {
          ws->Tv.col((a * nn + b) * nn + e) = wa.cross(wb.cross(ws->jv.col(e)));
        }
      }
    }
  }
}

// W(j,k) = ∂ω_j/∂q_k = ω_k × ω_j for k < j, else 0 (order >= 1), and
// W2(j,a,b) = ∂²ω_j/∂q_a∂q_b = ω_a × (ω_b × ω_j) for a <= b < j (order 2).
void JwDerivatives(int n, int order, SpatialArmWorkspace* ws) {
  const Eigen::Index nn = n;
  const Eigen::Matrix3Xd& jw = ws->jw;
  if (order >= 1) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        if (k < j) {
          ws->W.col(j * nn + k) = jw.col(k).cross(jw.col(j));
        } else {
          ws->W.col(j * nn + k).setZero();
        }
      }
    }
  }
  if (order >= 2) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d wj = jw.col(j);
      for (int a = 0; a < j; ++a) {
        for (int b = a; b < j; ++b) {
          ws->W2.col((j * nn + a) * nn + b) = jw.col(a).cross(jw.col(b).cross(wj));
        }
      }
    }
  }
}

// The terms of WeightedMetric. Each adds c times its term into the upper triangles (j <= l) of g,
// dg[k] and, for order 2, d2g[k*n+r] (k <= r); WeightedMetric zeroes them first and mirrors the
// rest at the end.

// Zeroes the upper triangles' storage of g, dg[k] and d2g[k*n+r] (k <= r).
void ZeroTerms(int n, int order, MetricEval* out) {
  out->g.setZero();
  if (order >= 1) {
    for (int k = 0; k < n; ++k) out->dg[k].setZero();
  }
  if (order >= 2) {
    for (int k = 0; k < n; ++k) {
      for (int r = k; r < n; ++r) out->d2g[k * n + r].setZero();
    }
  }
}

// Copies every upper triangle into its lower one, and d2g[k*n+r] into d2g[r*n+k].
void MirrorTerms(int n, int order, MetricEval* out) {
  MirrorUpper(n, &out->g);
  if (order >= 1) {
    for (int k = 0; k < n; ++k) MirrorUpper(n, &out->dg[k]);
  }
  if (order >= 2) {
    for (int k = 0; k < n; ++k) {
      for (int r = k; r < n; ++r) {
        MirrorUpper(n, &out->d2g[k * n + r]);
        if (r != k) out->d2g[r * n + k] = out->d2g[k * n + r];
      }
    }
  }
}

// c·M: M_jl = S_j·F_l, and ∂_k M_jl = T_jk·F_l (j < k ≤ l), T_jk·P_kl + T_lk·P_kj (k > l) (see
// the file comment). Fills ws->F, ws->T, ws->P.
void AddKineticFirst(int n, int order, double c, SpatialArmWorkspace* ws, MetricEval* out) {
  const Eigen::Index nn = n;
  for (int l = 0; l < n; ++l) ws->F.col(l) = ws->comp[l].Apply(ws->S.col(l));
  for (int l = 0; l < n; ++l) {
    for (int j = 0; j <= l; ++j) out->g(j, l) += c * ws->S.col(j).dot(ws->F.col(l));
  }
  if (order < 1) return;
  for (int j = 0; j < n; ++j) {
    for (int k = j + 1; k < n; ++k) ws->T.col(j * nn + k) = CrossMotion(ws->S.col(j), ws->S.col(k));
  }
  for (int k = 1; k < n; ++k) {
    for (int l = 0; l < k; ++l) ws->P.col(k * nn + l) = ws->comp[k].Apply(ws->S.col(l));
  }
  for (int k = 1; k < n; ++k) {
    MatrixXd& d = out->dg[k];
    for (int l = 0; l < n; ++l) {
      if (k <= l) {
        const Vector6d f = ws->F.col(l);
        for (int j = 0; j < k; ++j) d(j, l) += c * ws->T.col(j * nn + k).dot(f);
      } else {
        const Vector6d tlk = ws->T.col(l * nn + k);
        const Vector6d pkl = ws->P.col(k * nn + l);
        for (int j = 0; j <= l; ++j) {
          d(j, l) += c * (ws->T.col(j * nn + k).dot(pkl) + tlk.dot(ws->P.col(k * nn + j)));
        }
      }
    }
  }
}

// c·∂²M, by the three cases of the file comment (b ≤ l; a ≤ l < b; l < a). Needs
// AddKineticFirst's F, T and P; fills ws->U and ws->Q.
void AddKineticSecond(int n, double c, SpatialArmWorkspace* ws, MetricEval* out) {
  const Eigen::Index nn = n;
  for (int b = 1; b < n; ++b) {
    for (int a = 1; a <= b; ++a) {
      for (int j = 0; j < a; ++j) {
        const Eigen::Index iu = (j * nn + a) * nn + b;
        ws->U.col(iu) = CrossMotion(ws->T.col(j * nn + a), ws->S.col(b));
        ws->Q.col((b * nn + j) * nn + a) = ws->comp[b].Apply(ws->T.col(j * nn + a));
      }
    }
  }
  for (int a = 1; a < n; ++a) {
    for (int b = a; b < n; ++b) {
      MatrixXd& d = out->d2g[a * n + b];
      for (int l = 0; l < n; ++l) {
        const int jmax = std::min(l, a - 1);
        if (b <= l) {
          const Vector6d f = ws->F.col(l);
          for (int j = 0; j <= jmax; ++j) d(j, l) += c * ws->U.col((j * nn + a) * nn + b).dot(f);
        } else if (a <= l) {
          const Vector6d pbl = ws->P.col(b * nn + l);
          const Vector6d tlb = ws->T.col(l * nn + b);
          for (int j = 0; j <= jmax; ++j) {
            d(j, l) += c * (ws->U.col((j * nn + a) * nn + b).dot(pbl) +
                            tlb.dot(ws->Q.col((b * nn + j) * nn + a)));
          }
        } else {
          const Vector6d pbl = ws->P.col(b * nn + l);
          const Vector6d tlb = ws->T.col(l * nn + b);
          const Vector6d ul = ws->U.col((l * nn + a) * nn + b);
          const Vector6d ql = ws->Q.col((b * nn + l) * nn + a);
          for (int j = 0; j <= jmax; ++j) {
            d(j, l) +=
                c * (ws->U.col((j * nn + a) * nn + b).dot(pbl) + ul.dot(ws->P.col(b * nn + j)) +
                     tlb.dot(ws->Q.col((b * nn + j) * nn + a)) + ws->T.col(j * nn + b).dot(ql));
          }
        }
      }
    }
  }
}

// c·J_vᵀJ_v and its derivatives by the product rule on H = ∂J_v and Tv = ∂²J_v.
void AddArcLengthTerm(int n, int order, double c, SpatialArmWorkspace* ws, MetricEval* out) {
  const Eigen::Index nn = n;
  const Eigen::Matrix3Xd& jv = ws->jv;
  for (int l = 0; l < n; ++l) {
    for (int j = 0; j <= l; ++j) out->g(j, l) += c * jv.col(j).dot(jv.col(l));
  }
  JvDerivatives(n, order, ws);
  if (order >= 1) {
    for (int k = 0; k < n; ++k) {
      MatrixXd& d = out->dg[k];
      for (int l = 0; l < n; ++l) {
        for (int j = 0; j <= l; ++j) {
          d(j, l) +=
              c * (ws->H.col(j * nn + k).dot(jv.col(l)) + jv.col(j).dot(ws->H.col(l * nn + k)));
        }
      }
    }
  }
  if (order >= 2) {
    for (int k = 0; k < n; ++k) {
      for (int r = k; r < n; ++r) {
        MatrixXd& d = out->d2g[k * n + r];
        for (int l = 0; l < n; ++l) {
          int x = l, y = k, z = r;
          Sort3(x, y, z);
          const Eigen::Vector3d tl = ws->Tv.col((x * nn + y) * nn + z);
          for (int j = 0; j <= l; ++j) {
            int u = j, v = k, s = r;
            Sort3(u, v, s);
            d(j, l) += c * (ws->Tv.col((u * nn + v) * nn + s).dot(jv.col(l)) +
                            ws->H.col(j * nn + k).dot(ws->H.col(l * nn + r)) +
                            ws->H.col(j * nn + r).dot(ws->H.col(l * nn + k)) + jv.col(j).dot(tl));
          }
        }
      }
    }
  }
}

// c·J_ωᵀJ_ω and its derivatives by the product rule on W = ∂J_ω and W2 = ∂²J_ω.
void AddRotationTerm(int n, int order, double c, SpatialArmWorkspace* ws, MetricEval* out) {
  const Eigen::Index nn = n;
  const Eigen::Matrix3Xd& jw = ws->jw;
  for (int l = 0; l < n; ++l) {
    for (int j = 0; j <= l; ++j) out->g(j, l) += c * jw.col(j).dot(jw.col(l));
  }
  JwDerivatives(n, order, ws);
  if (order >= 1) {
    for (int k = 0; k < n; ++k) {
      MatrixXd& d = out->dg[k];
      for (int l = k + 1; l < n; ++l) {
        // W(j,k) = 0 unless k < j: only columns l > k get anything.
        for (int j = 0; j <= l; ++j) {
          d(j, l) +=
              c * (ws->W.col(j * nn + k).dot(jw.col(l)) + jw.col(j).dot(ws->W.col(l * nn + k)));
        }
      }
    }
  }
  if (order >= 2) {
    for (int k = 0; k < n; ++k) {
      for (int r = k; r < n; ++r) {
        MatrixXd& d = out->d2g[k * n + r];
        for (int l = k + 1; l < n; ++l) {
          for (int j = 0; j <= l; ++j) {
            double v = ws->W.col(j * nn + k).dot(ws->W.col(l * nn + r)) +
                       ws->W.col(j * nn + r).dot(ws->W.col(l * nn + k));
            if (r < j) v += ws->W2.col((j * nn + k) * nn + r).dot(jw.col(l));
            if (r < l) v += jw.col(j).dot(ws->W2.col((l * nn + k) * nn + r));
            d(j, l) += c * v;
          }
        }
      }
    }
  }
}

}  // namespace

void SpatialArm::Forward(const VectorRef& q, bool inertias, SpatialArmWorkspace* ws) const {
  const int n = dof();
  Eigen::Matrix3d r_parent = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_parent = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Body& b = bodies_[i];
    // Joint frame at q_i = 0, then the joint's own motion.
    const Eigen::Matrix3d r_joint = r_parent * b.rot_fixed;
    Eigen::Vector3d p = p_parent + r_parent * b.pos_fixed;
    const Eigen::Vector3d a = r_joint * b.axis;
    Eigen::Matrix3d& r = ws->rot[i];
    if (b.prismatic) {
      r = r_joint;
      p += a * q[i];
      ws->S.col(i).head<3>().setZero();
      ws->S.col(i).tail<3>() = a;
    } else {
      r.noalias() = r_joint * AxisRotation(b.axis, std::sin(q[i]), std::cos(q[i]));
      ws->S.col(i).head<3>() = a;
      ws->S.col(i).tail<3>() = p.cross(a);
    }
    ws->pos.col(i) = p;
    if (inertias) {
      if (b.mass > 0.0) {
        const Eigen::Vector3d c = p + r * b.com;
        Eigen::Matrix3d ic;
        ic.noalias() = r * b.inertia * r.transpose();
        ws->body[i] = InertiaAtOrigin(b.mass, c, ic);
      } else {
        ws->body[i].SetZero();
      }
    }
    r_parent = r;
    p_parent = p;
  }
  ws->pe = p_parent + r_parent * ee_in_last_;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d w = ws->S.col(j).head<3>();
    ws->jw.col(j) = w;
    ws->jv.col(j) = ws->S.col(j).tail<3>() + w.cross(ws->pe);
  }
  if (inertias) {
    ws->comp[n - 1] = ws->body[n - 1];
    for (int i = n - 2; i >= 0; --i) {
      ws->comp[i] = ws->comp[i + 1];
      ws->comp[i].Add(ws->body[i]);
    }
  }
}

double SpatialArm::moving_mass() const {
  double m = 0.0;
  for (const Body& b : bodies_) m += b.mass;
  return m;
}

SpatialArm::BodyInertia SpatialArm::body_inertia(int i) const {
  BodyInertia out;
  if (i < 0 || i >= dof()) return out;
  out.mass = bodies_[i].mass;
  out.com = bodies_[i].com;
  out.inertia = bodies_[i].inertia;
  return out;
}

std::optional<LinkFrame> SpatialArm::FindLink(std::string_view link) const {
  const auto it = std::lower_bound(link_frames_.begin(), link_frames_.end(), link,
                                   [](const std::pair<std::string, LinkFrame>& e,
                                      std::string_view name) { return e.first < name; });
  if (it == link_frames_.end() || it->first != link) return std::nullopt;
  return it->second;
}

void SpatialArm::ComputeBodyKinematics(const VectorRef& q, BodyKinematics* out) const {
  const int n = dof();
  out->Resize(n + 1, n);
  out->rotation[0].setIdentity();
  out->position.col(0).setZero();
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Body& b = bodies_[i];
    p += r * b.pos_fixed;
    const Eigen::Matrix3d r_joint = r * b.rot_fixed;
    out->axis.col(i) = r_joint * b.axis;
    if (b.prismatic) {
      p += out->axis.col(i) * q[i];
      r = r_joint;
    } else {
      r = r_joint * AxisRotation(b.axis, std::sin(q[i]), std::cos(q[i]));
    }
    out->rotation[static_cast<size_t>(i) + 1] = r;
    out->position.col(i + 1) = p;
  }
}

Eigen::Vector3d SpatialArm::EndEffectorPosition(const VectorRef& q) const {
  Eigen::Matrix3d r;
  return EndEffectorPose(q, &r);
}

Eigen::Matrix3d SpatialArm::EndEffectorRotation(const VectorRef& q) const {
  Eigen::Matrix3d r;
  EndEffectorPose(q, &r);
  return r;
}

Eigen::Vector3d SpatialArm::EndEffectorPose(const VectorRef& q, Eigen::Matrix3d* rotation) const {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < dof(); ++i) {
    const Body& b = bodies_[i];
    p += r * b.pos_fixed;
    const Eigen::Matrix3d r_joint = r * b.rot_fixed;
    if (b.prismatic) {
      p += r_joint * b.axis * q[i];
      r = r_joint;
    } else {
      r = r_joint * AxisRotation(b.axis, std::sin(q[i]), std::cos(q[i]));
    }
  }
  *rotation = r * ee_rot_in_last_;
  return p + r * ee_in_last_;
}

std::vector<Eigen::Vector3d> SpatialArm::ChainPoints(const VectorRef& q) const {
  SpatialArmWorkspace& ws = ThreadWorkspace();
  ws.Reserve(dof(), 0, false, false, false);
  Forward(q, false, &ws);
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<size_t>(dof()) + 2);
  points.emplace_back(Eigen::Vector3d::Zero());
  for (int i = 0; i < dof(); ++i) points.emplace_back(ws.pos.col(i));
  points.push_back(ws.pe);
  return points;
}

void SpatialArm::EndEffectorJacobian(const VectorRef& q, Eigen::Matrix3Xd* jv,
                                     Eigen::Matrix3Xd* jw) const {
  const int n = dof();
  SpatialArmWorkspace& ws = ThreadWorkspace();
  ws.Reserve(n, 0, false, false, false);
  Forward(q, false, &ws);
  if (jv != nullptr) *jv = ws.jv.leftCols(n);
  if (jw != nullptr) *jw = ws.jw.leftCols(n);
}

void SpatialArm::EndEffectorJacobianDerivatives(const VectorRef& q,
                                                std::vector<Eigen::Matrix3Xd>* djv,
                                                std::vector<Eigen::Matrix3Xd>* djw,
                                                std::vector<Eigen::Matrix3Xd>* d2jv,
                                                std::vector<Eigen::Matrix3Xd>* d2jw) const {
  const int n = dof();
  const Eigen::Index nn = n;
  const int order = (d2jv != nullptr || d2jw != nullptr) ? 2 : 1;
  SpatialArmWorkspace& ws = ThreadWorkspace();
  ws.Reserve(n, order, false, true, true);
  Forward(q, false, &ws);
  JvDerivatives(n, order, &ws);
  JwDerivatives(n, order, &ws);
  const auto fill = [n](std::vector<Eigen::Matrix3Xd>* out, size_t count) {
    out->resize(count);
    for (Eigen::Matrix3Xd& m : *out) m.resize(3, n);
  };
  if (djv != nullptr) fill(djv, n);
  if (djw != nullptr) fill(djw, n);
  if (d2jv != nullptr) fill(d2jv, static_cast<size_t>(n) * n);
  if (d2jw != nullptr) fill(d2jw, static_cast<size_t>(n) * n);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      if (djv != nullptr) (*djv)[k].col(j) = ws.H.col(j * nn + k);
      if (djw != nullptr) (*djw)[k].col(j) = ws.W.col(j * nn + k);
      for (int l = 0; l < n; ++l) {
        int a = j, b = k, c = l;
        Sort3(a, b, c);
        if (d2jv != nullptr) (*d2jv)[k * n + l].col(j) = ws.Tv.col((a * nn + b) * nn + c);
        if (d2jw != nullptr) {
          const int lo = std::min(k, l), hi = std::max(k, l);
          if (hi < j) {
            (*d2jw)[k * n + l].col(j) = ws.W2.col((j * nn + lo) * nn + hi);
          } else {
            (*d2jw)[k * n + l].col(j).setZero();
          }
        }
      }
    }
  }
}

void SpatialArm::WeightedMetric(const VectorRef& q, const MetricWeights& w, int order,
                                MetricEval* out) const {
  const int n = dof();
  const bool need_m = w.kinetic != 0.0, need_v = w.arc_length != 0.0, need_w = w.rotation != 0.0;
  out->Resize(n, order);
  SpatialArmWorkspace& ws = ThreadWorkspace();
  ws.Reserve(n, order, need_m, need_v, need_w);
  Forward(q, need_m, &ws);
  ZeroTerms(n, order, out);
  if (need_m) {
    AddKineticFirst(n, order, w.kinetic, &ws, out);
    if (order >= 2) AddKineticSecond(n, w.kinetic, &ws, out);
  }
  if (need_v) AddArcLengthTerm(n, order, w.arc_length, &ws, out);
  if (need_w) AddRotationTerm(n, order, w.rotation, &ws, out);
  MirrorTerms(n, order, out);
}

bool SpatialArm::GeodesicForce(const VectorRef& q, const VectorRef& qd, const MetricWeights& w,
                               Eigen::MatrixXd* g, Eigen::VectorXd* r) const {
  const int n = dof();
  const bool need_m = w.kinetic != 0.0, need_v = w.arc_length != 0.0, need_w = w.rotation != 0.0;
  SpatialArmWorkspace& ws = ThreadWorkspace();
  ws.Reserve(n, 0, need_m, need_v, need_w);
  SpatialArmWorkspace::Grow(&ws.vel, 6, n);
  SpatialArmWorkspace::Grow(&ws.acc, 6, n);
  Forward(q, need_m, &ws);
  if (g->rows() != n || g->cols() != n) g->resize(n, n);
  if (r->size() != n) r->resize(n);
  g->setZero();
  r->setZero();

  if (need_m) {
    const double c = w.kinetic;
    for (int l = 0; l < n; ++l) ws.F.col(l) = ws.comp[l].Apply(ws.S.col(l));
    for (int l = 0; l < n; ++l) {
      for (int j = 0; j <= l; ++j) (*g)(j, l) += c * ws.S.col(j).dot(ws.F.col(l));
    }
    // RNEA with q̈ = 0 and no gravity: v_i = v_{i−1} + S_i q̇_i, a_i = a_{i−1} + v_i × S_i q̇_i,
    // f_i = I_i a_i + v_i ×* (I_i v_i), τ_i = S_i · Σ_{k≥i} f_k; then r = −τ = −C(q, q̇) q̇.
    Vector6d v = Vector6d::Zero(), a = Vector6d::Zero(), fsum = Vector6d::Zero();
    for (int i = 0; i < n; ++i) {
      v += ws.S.col(i) * qd[i];
      a += CrossMotion(v, ws.S.col(i)) * qd[i];
      ws.vel.col(i) = v;
      ws.acc.col(i) = a;
    }
    for (int i = n - 1; i >= 0; --i) {
      const SpatialInertia& in = ws.body[i];
      fsum += in.Apply(ws.acc.col(i)) + CrossForce(ws.vel.col(i), in.Apply(ws.vel.col(i)));
      (*r)[i] -= c * ws.S.col(i).dot(fsum);
    }
  }
  if (need_v) {
    // J̇_v q̇ = Σ_{j,k} ω_min(j,k) × J_v,max(j,k) q̇_j q̇_k = Σ_a q̇_a ω_a × (2 V_{≥a} − J_v,a q̇_a),
    // with the suffix sums V_{≥a} = Σ_{b≥a} J_v,b q̇_b; then r = −J_vᵀ (J̇_v q̇).
    const double c = w.arc_length;
    for (int l = 0; l < n; ++l) {
      for (int j = 0; j <= l; ++j) (*g)(j, l) += c * ws.jv.col(j).dot(ws.jv.col(l));
    }
    Eigen::Vector3d suffix = Eigen::Vector3d::Zero(), bias = Eigen::Vector3d::Zero();
    for (int a = n - 1; a >= 0; --a) {
      const Eigen::Vector3d va = ws.jv.col(a) * qd[a];
      suffix += va;
      bias += qd[a] * Eigen::Vector3d(ws.jw.col(a)).cross(2.0 * suffix - va);
    }
    r->noalias() -= c * (ws.jv.leftCols(n).transpose() * bias);
  }
  if (need_w) {
    // J̇_ω q̇ = Σ_j q̇_j Ω_{<j} × ω_j with Ω_{<j} = Σ_{k<j} ω_k q̇_k (the angular velocity of body
    // j−1); the gyroscopic terms of ½|ω|² cancel, so r = −J_ωᵀ (J̇_ω q̇).
    const double c = w.rotation;
    for (int l = 0; l < n; ++l) {
      for (int j = 0; j <= l; ++j) (*g)(j, l) += c * ws.jw.col(j).dot(ws.jw.col(l));
    }
    Eigen::Vector3d omega = Eigen::Vector3d::Zero(), bias = Eigen::Vector3d::Zero();
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d wj = ws.jw.col(j);
      bias += qd[j] * omega.cross(wj);
      omega += wj * qd[j];
    }
    r->noalias() -= c * (ws.jw.leftCols(n).transpose() * bias);
  }
  MirrorUpper(n, g);
  return true;
}

}  // namespace geodesic
