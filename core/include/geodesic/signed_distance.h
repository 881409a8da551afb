#pragma once
// Exact signed distances from a point or a sphere to the obstacle shapes of scene.h, with the
// gradient with respect to the point and the nearest surface points. Header-only and inline:
// the collision checker calls these in its innermost loop. Allocation-free, a handful of branches.
//
// Conventions (every function):
//  - the signed distance d is the Euclidean distance between the two solids when they are
//    apart, and minus the penetration depth (the smallest translation that separates them) when
//    they overlap; for a sphere of radius r at c, d = sdf(c) − r with sdf the obstacle's signed
//    distance function (positive outside, negative inside);
//  - `normal` is ∂d/∂c, a unit vector pointing from the obstacle towards the sphere's centre;
//  - the nearest points are c − r·normal on the sphere and c − (d + r)·normal on the obstacle
//    (SpherePoint, ObstaclePoint); when overlapping, these are the deepest points of each in
//    the other, d = −|their distance|;
//  - where sdf is not differentiable (the centre exactly on a capsule's axis or at a sphere's
//    centre, at a box's centre plane of symmetry when inside, on a box's edges and corners
//    from outside is fine), `normal` is one valid subgradient, chosen deterministically.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geodesic/scene.h"

namespace geodesic {

/// An obstacle in the form the distance functions take, precomputed once from its shape (the
/// quaternion made a rotation matrix, the normal made unit, the capsule's axis).
struct ObstacleGeometry {
  enum class Kind { kSphere, kBox, kCapsule, kHalfSpace };
  Kind kind = Kind::kSphere;
  /// Sphere centre, box centre, capsule end a, or a point on the half-space's plane.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  /// Box: rotation from the box's frame to the base frame.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box
  /// Capsule: b − a; half-space: the unit outward normal.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double axis_squared_norm = 0.0;  ///< capsule |b − a|²
  double radius = 0.0;             ///< sphere, capsule
  /// A ball containing the obstacle (broad phase); radius +∞ for a half-space.
  Eigen::Vector3d bound_center = Eigen::Vector3d::Zero();
  double bound_radius = 0.0;

  /// From a shape that passed Scene::Validate (quaternion and normal normalized here).
  static ObstacleGeometry From(const ObstacleShape& shape);
};

namespace internal {

// A unit vector perpendicular to v (v != 0), or e_z for v = 0: the deterministic normal where the
// distance is not differentiable.
inline Eigen::Vector3d Perpendicular(const Eigen::Vector3d& v) {
  if (v.squaredNorm() == 0.0) return Eigen::Vector3d::UnitZ();
  return v.unitOrthogonal();
}

// Distance from p to the point (or segment) nearest to it, with the unit direction from there
// to p (`fallback` when p is on it).
inline double RadialDistance(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback,
                             Eigen::Vector3d* normal) {
  const double norm = v.norm();
  if (norm > 0.0) {
    *normal = v / norm;
  } else {
    *normal = fallback;
  }
  return norm;
}

}  // namespace internal

/// Signed distance from point p to the obstacle's surface (negative inside), and its gradient
/// ∂sdf/∂p (unit) in *normal.
inline double PointSignedDistance(const ObstacleGeometry& o, const Eigen::Vector3d& p,
                                  Eigen::Vector3d* normal) {
  switch (o.kind) {
    case ObstacleGeometry::Kind::kHalfSpace:
      *normal = o.axis;
      return o.axis.dot(p - o.center);
    case ObstacleGeometry::Kind::kSphere:
      return internal::RadialDistance(p - o.center, Eigen::Vector3d::UnitZ(), normal) - o.radius;
    case ObstacleGeometry::Kind::kCapsule: {
      const Eigen::Vector3d ap = p - o.center;
      double t = o.axis_squared_norm > 0.0 ? ap.dot(o.axis) / o.axis_squared_norm : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      return internal::RadialDistance(ap - t * o.axis, internal::Perpendicular(o.axis), normal) -
             o.radius;
    }
    case ObstacleGeometry::Kind::kBox: {
      const Eigen::Vector3d local = o.rotation.transpose() * (p - o.center);
      const Eigen::Vector3d sign = local.unaryExpr([](double x) { return x < 0.0 ? -1.0 : 1.0; });
      const Eigen::Vector3d excess = local.cwiseAbs() - o.half_extents;
      const Eigen::Vector3d outside = excess.cwiseMax(0.0);
      const double out = outside.norm();
      if (out > 0.0) {
        *normal = o.rotation * (sign.cwiseProduct(outside) / out);
        return out;
      }
      // Inside or on the surface: the nearest face is the one with the largest (least negative)
      // excess; ties go to the lowest axis.
      Eigen::Index k = 0;
      const double d = excess.maxCoeff(&k);
      *normal = o.rotation.col(k) * sign[k];
      return d;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// Signed distance between the sphere (centre c, radius r) and the obstacle: sdf(c) − r, with
/// ∂d/∂c in *normal.
inline double SphereObstacleDistance(const Eigen::Vector3d& c, double r, const ObstacleGeometry& o,
                                     Eigen::Vector3d* normal) {
  return PointSignedDistance(o, c, normal) - r;
}

/// Signed distance between two spheres, |c1 − c2| − r1 − r2, with ∂d/∂c1 in *normal (∂d/∂c2 is
/// its negative; e_z for concentric spheres).
inline double SphereSphereDistance(const Eigen::Vector3d& c1, double r1, const Eigen::Vector3d& c2,
                                   double r2, Eigen::Vector3d* normal) {
  return internal::RadialDistance(c1 - c2, Eigen::Vector3d::UnitZ(), normal) - r1 - r2;
}

/// A lower bound on the signed distance between a ball (centre c, radius r) and the obstacle's
/// bounding ball; +∞-safe for half-spaces (their exact distance is returned).
inline double BoundDistance(const Eigen::Vector3d& c, double r, const ObstacleGeometry& o) {
  if (o.kind == ObstacleGeometry::Kind::kHalfSpace) return o.axis.dot(c - o.center) - r;
  return (c - o.bound_center).norm() - r - o.bound_radius;
}

/// The nearest (or deepest) point on the sphere: c − r·normal.
inline Eigen::Vector3d SpherePoint(const Eigen::Vector3d& c, double r,
                                   const Eigen::Vector3d& normal) {
  return c - r * normal;
}

/// The nearest (or deepest) point on the other solid: c − (d + r)·normal.
inline Eigen::Vector3d ObstaclePoint(const Eigen::Vector3d& c, double r, double d,
                                     const Eigen::Vector3d& normal) {
  return c - (d + r) * normal;
}

}  // namespace geodesic
