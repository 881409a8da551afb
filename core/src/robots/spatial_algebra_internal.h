#pragma once
// Spatial vector algebra in world coordinates at the world origin (Featherstone 2008, ch. 2):
// motion vectors ν = (ω, v_O), force vectors f = (n_O, f), and rigid-body inertias in the
// 10-parameter form (m, h = m·c, I_O = rotational inertia about the origin). Internal to core.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace geodesic::internal {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// a ×ₘ b = (a_ω × b_ω, a_ω × b_v + a_v × b_ω).
template <typename A, typename B>
inline Vector6d CrossMotion(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  Vector6d out;
  const Eigen::Vector3d aw = a.template head<3>(), av = a.template tail<3>();
  const Eigen::Vector3d bw = b.template head<3>(), bv = b.template tail<3>();
  out.head<3>() = aw.cross(bw);
  out.tail<3>() = aw.cross(bv) + av.cross(bw);
  return out;
}

/// a ×* f = (a_ω × f_n + a_v × f_f, a_ω × f_f).
template <typename A, typename F>
inline Vector6d CrossForce(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<F>& f) {
  Vector6d out;
  const Eigen::Vector3d aw = a.template head<3>(), av = a.template tail<3>();
  const Eigen::Vector3d fn = f.template head<3>(), ff = f.template tail<3>();
  out.head<3>() = aw.cross(fn) + av.cross(ff);
  out.tail<3>() = aw.cross(ff);
  return out;
}

/// Rigid-body inertia about the world origin: [[I_O, [h]×], [[h]×ᵀ, m·1]].
struct SpatialInertia {
  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();

  void SetZero() {
    m = 0.0;
    h.setZero();
    I.setZero();
  }
  void Add(const SpatialInertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
  }
  /// I·ν = (I_O ω + h × v, m v − h × ω).
  template <typename V>
  Vector6d Apply(const Eigen::MatrixBase<V>& nu) const {
    Vector6d f;
    const Eigen::Vector3d w = nu.template head<3>(), v = nu.template tail<3>();
    f.head<3>() = I * w + h.cross(v);
    f.tail<3>() = m * v - h.cross(w);
    return f;
  }
};

/// Inertia of mass m with centre of mass c and rotational inertia ic about c (all world).
inline SpatialInertia InertiaAtOrigin(double m, const Eigen::Vector3d& c,
                                      const Eigen::Matrix3d& ic) {
  SpatialInertia out;
  out.m = m;
  out.h = m * c;
  out.I = ic;
  // Parallel-axis term m([c]×ᵀ[c]×) = m(|c|²1 − c cᵀ).
  out.I.noalias() -= m * c * c.transpose();
  out.I.diagonal().array() += m * c.squaredNorm();
  return out;
}

/// Rotation by angle q about the unit axis a (Rodrigues).
inline Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& a, double s, double c) {
  Eigen::Matrix3d r;
  const double t = 1.0 - c;
  r(0, 0) = c + t * a.x() * a.x();
  r(1, 1) = c + t * a.y() * a.y();
  r(2, 2) = c + t * a.z() * a.z();
  const double xy = t * a.x() * a.y(), xz = t * a.x() * a.z(), yz = t * a.y() * a.z();
  r(0, 1) = xy - s * a.z();
  r(1, 0) = xy + s * a.z();
  r(0, 2) = xz + s * a.y();
  r(2, 0) = xz - s * a.y();
  r(1, 2) = yz - s * a.x();
  r(2, 1) = yz + s * a.x();
  return r;
}

}  // namespace geodesic::internal
