// Scene::Validate and the precomputed obstacle geometry.

#include <cmath>
#include <limits>
#include <string>
#include <unordered_set>

#include "common/format.h"
#include "geodesic/scene.h"
#include "geodesic/signed_distance.h"

namespace geodesic {

namespace {

using internal::FormatDouble;

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

Status CheckPoint(const Eigen::Vector3d& v, const std::string& field) {
  if (!Finite(v)) {
    return InvalidArgumentError(field, "must be finite, got (" + FormatDouble(v.x()) + ", " +
                                           FormatDouble(v.y()) + ", " + FormatDouble(v.z()) + ")");
  }
  return OkStatus();
}

Status CheckPositive(double x, const std::string& field) {
  if (!std::isfinite(x) || !(x > 0.0)) {
    return InvalidArgumentError(field, "must be finite and > 0, got " + FormatDouble(x));
  }
  return OkStatus();
}

Status ValidateShape(const SphereShape& s, const std::string& field) {
  GEODESIC_RETURN_IF_ERROR(CheckPoint(s.center, field + ".center"));
  return CheckPositive(s.radius, field + ".radius");
}

Status ValidateShape(const BoxShape& b, const std::string& field) {
  GEODESIC_RETURN_IF_ERROR(CheckPoint(b.center, field + ".center"));
  const Eigen::Vector4d q = b.orientation.coeffs();
  if (!q.allFinite()) return InvalidArgumentError(field + ".orientation", "must be finite");
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kQuaternionUnitTolerance)) {
    return InvalidArgumentError(
        field + ".orientation",
        "must be a unit quaternion (norm within 1e-6 of 1), norm is " + FormatDouble(norm, 12));
  }
  for (int k = 0; k < 3; ++k) {
    GEODESIC_RETURN_IF_ERROR(
        CheckPositive(b.half_extents[k], field + ".half_extents[" + std::to_string(k) + "]"));
  }
  return OkStatus();
}

Status ValidateShape(const CapsuleShape& c, const std::string& field) {
  GEODESIC_RETURN_IF_ERROR(CheckPoint(c.a, field + ".a"));
  GEODESIC_RETURN_IF_ERROR(CheckPoint(c.b, field + ".b"));
  return CheckPositive(c.radius, field + ".radius");
}

Status ValidateShape(const HalfSpaceShape& h, const std::string& field) {
  GEODESIC_RETURN_IF_ERROR(CheckPoint(h.point, field + ".point"));
  GEODESIC_RETURN_IF_ERROR(CheckPoint(h.normal, field + ".normal"));
  if (!(h.normal.norm() > kMinHalfSpaceNormal)) {
    return InvalidArgumentError(field + ".normal", "must not be zero (length > 1e-9), length is " +
                                                       FormatDouble(h.normal.norm()));
  }
  return OkStatus();
}

Status ValidateObstacles(const std::vector<Obstacle>& obstacles, const SceneLimits& limits) {
  if (obstacles.size() > static_cast<size_t>(limits.max_obstacles)) {
    return InvalidArgumentError("scene.obstacles",
                                std::to_string(obstacles.size()) + " obstacles; at most " +
                                    std::to_string(limits.max_obstacles) + " are accepted");
  }
  std::unordered_set<std::string> ids;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    const std::string field = "scene.obstacles[" + std::to_string(i) + "]";
    if (o.id.empty()) return InvalidArgumentError(field + ".id", "must not be empty");
    if (o.id.size() > kMaxObstacleIdBytes) {
      return InvalidArgumentError(
          field + ".id", "is " + std::to_string(o.id.size()) + " bytes; at most 128 are accepted");
    }
    if (!ids.insert(o.id).second) {
      return InvalidArgumentError(field + ".id", "'" + o.id + "' is the id of an earlier obstacle");
    }
    const std::string shape_field = field + "." + ObstacleShapeField(o.shape);
    GEODESIC_RETURN_IF_ERROR(
        std::visit([&](const auto& s) { return ValidateShape(s, shape_field); }, o.shape));
  }
  return OkStatus();
}

Status ValidateRobotGeometry(const RobotGeometry& g, const SceneLimits& limits) {
  const std::string field = "scene.robot_geometry";
  if (!g.spheres.empty() && !g.planar_link_radii.empty()) {
    return InvalidArgumentError(field, "give spheres or planar_link_radii, not both");
  }
  if (g.spheres.size() > static_cast<size_t>(limits.max_robot_spheres)) {
    return InvalidArgumentError(field + ".spheres",
                                std::to_string(g.spheres.size()) + " spheres; at most " +
                                    std::to_string(limits.max_robot_spheres) + " are accepted");
  }
  for (size_t i = 0; i < g.spheres.size(); ++i) {
    const CollisionSphere& s = g.spheres[i];
    const std::string f = field + ".spheres[" + std::to_string(i) + "]";
    if (s.link.empty()) return InvalidArgumentError(f + ".link", "must name a link");
    GEODESIC_RETURN_IF_ERROR(CheckPoint(s.center, f + ".center"));
    GEODESIC_RETURN_IF_ERROR(CheckPositive(s.radius, f + ".radius"));
  }
  for (size_t i = 0; i < g.planar_link_radii.size(); ++i) {
    const double r = g.planar_link_radii[i];
    if (!std::isfinite(r) || r < 0.0) {
      return InvalidArgumentError(field + ".planar_link_radii[" + std::to_string(i) + "]",
                                  "must be finite and >= 0, got " + FormatDouble(r));
    }
  }
  return OkStatus();
}

Status ValidateAllowed(const Scene& scene, const SceneLimits& limits) {
  if (scene.allowed.size() > static_cast<size_t>(limits.max_allowed_contacts)) {
    return InvalidArgumentError(
        "scene.allowed", std::to_string(scene.allowed.size()) + " allowed contacts; at most " +
                             std::to_string(limits.max_allowed_contacts) + " are accepted");
  }
  std::unordered_set<std::string> ids;
  for (const Obstacle& o : scene.obstacles) ids.insert(o.id);
  for (size_t i = 0; i < scene.allowed.size(); ++i) {
    const AllowedContact& a = scene.allowed[i];
    const std::string field = "scene.allowed[" + std::to_string(i) + "]";
    if (a.link.empty()) return InvalidArgumentError(field + ".link", "must name a link");
    if (a.obstacle_id.empty() == a.other_link.empty()) {
      return InvalidArgumentError(field, "give exactly one of obstacle_id and other_link");
    }
    if (!a.obstacle_id.empty() && !ids.count(a.obstacle_id)) {
      return InvalidArgumentError(field + ".obstacle_id",
                                  "'" + a.obstacle_id + "' is not the id of an obstacle");
    }
  }
  return OkStatus();
}

}  // namespace

const char* ObstacleShapeField(const ObstacleShape& shape) {
  switch (shape.index()) {
    case 0:
      return "sphere";
    case 1:
      return "box";
    case 2:
      return "capsule";
    default:
      return "half_space";
  }
}

Status Scene::Validate(const SceneLimits& limits) const {
  GEODESIC_RETURN_IF_ERROR(ValidateObstacles(obstacles, limits));
  if (!std::isfinite(margin) || margin < 0.0) {
    return InvalidArgumentError("scene.margin",
                                "must be finite and >= 0, got " + FormatDouble(margin));
  }
  GEODESIC_RETURN_IF_ERROR(ValidateRobotGeometry(robot_geometry, limits));
  return ValidateAllowed(*this, limits);
}

ObstacleGeometry ObstacleGeometry::From(const ObstacleShape& shape) {
  ObstacleGeometry o;
  if (const auto* s = std::get_if<SphereShape>(&shape)) {
    o.kind = Kind::kSphere;
    o.center = s->center;
    o.radius = s->radius;
    o.bound_center = s->center;
    o.bound_radius = s->radius;
  } else if (const auto* b = std::get_if<BoxShape>(&shape)) {
    o.kind = Kind::kBox;
    o.center = b->center;
    o.rotation = b->orientation.normalized().toRotationMatrix();
    o.half_extents = b->half_extents;
    o.bound_center = b->center;
    o.bound_radius = b->half_extents.norm();
  } else if (const auto* c = std::get_if<CapsuleShape>(&shape)) {
    o.kind = Kind::kCapsule;
    o.center = c->a;
    o.axis = c->b - c->a;
    o.axis_squared_norm = o.axis.squaredNorm();
    o.radius = c->radius;
    o.bound_center = 0.5 * (c->a + c->b);
    o.bound_radius = 0.5 * o.axis.norm() + c->radius;
  } else {
    const auto& h = std::get<HalfSpaceShape>(shape);
    o.kind = Kind::kHalfSpace;
    o.center = h.point;
    o.axis = h.normal.normalized();
    o.bound_center = h.point;
    o.bound_radius = std::numeric_limits<double>::infinity();
  }
  return o;
}

}  // namespace geodesic
