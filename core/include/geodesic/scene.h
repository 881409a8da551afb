#pragma once
// What the robot must not touch: obstacles in the robot's base frame, the required clearance, the
// robot's collision model and the pairs left out of the check. These mirror the proto messages
// Scene, Obstacle, SphereShape, BoxShape, CapsuleShape, HalfSpaceShape, RobotGeometry and
// AllowedContact field for field (core knows no protobuf; the server copies them over), and the
// errors name the proto's fields, so the server passes them through unchanged:
// "scene.obstacles[3].box.half_extents[1]", "scene.allowed[0].obstacle_id", "scene.margin".
//
// Units: metres. Frames: the robot's base frame (the frame of Robot::EndEffectorPosition).

#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geodesic/robot.h"
#include "geodesic/status.h"

namespace geodesic {

/// A solid ball.
struct SphereShape {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;  ///< finite, > 0
};

/// A solid box: the points p with |(Rᵀ(p − center))_i| <= half_extents[i].
struct BoxShape {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  /// R: rotation from the box's frame to the base frame (w, x, y, z); unit within 1e-6 (the
  /// checker normalizes it).
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< finite, > 0
};

/// A solid capsule: the points within `radius` of the segment from a to b (a == b: a ball).
struct CapsuleShape {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;  ///< finite, > 0
};

/// A solid half-space: the points p with n̂·(p − point) <= 0, n̂ = normal/|normal| pointing out
/// of the solid (a table top at height h: point (0, 0, h), normal (0, 0, 1)).
struct HalfSpaceShape {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< finite, |normal| > 1e-9
};

using ObstacleShape = std::variant<SphereShape, BoxShape, CapsuleShape, HalfSpaceShape>;

/// An obstacle: a shape with an id that errors and reports name.
struct Obstacle {
  std::string id;  ///< non-empty, at most kMaxObstacleIdBytes bytes, unique in the scene
  ObstacleShape shape;
};

/// The proto's name of a shape's oneof field: "sphere", "box", "capsule", "half_space".
const char* ObstacleShapeField(const ObstacleShape& shape);

/// The robot's collision model sent with a request (proto RobotGeometry): spheres that replace
/// the robot's own, or for planar arms a radius per link.
struct RobotGeometry {
  /// By link name (see Robot::FindLink), centre in the link's frame. Non-empty: replaces the
  /// robot's own spheres.
  std::vector<CollisionSphere> spheres;
  /// Planar arms only, with `spheres` empty: dof() radii >= 0 (0: no geometry on that link).
  /// Link i gets m_i = ceil(2·l_i/r_i) + 1 spheres of radius r_i centred evenly from joint i to
  /// its tip, at most r_i/2 apart, so their union contains the capsule of radius
  /// r_i·√(1 − 1/16) = 0.968·r_i around the link.
  std::vector<double> planar_link_radii;
};

/// A pair left out of the check: (link, obstacle) or (link, other link); exactly one of
/// obstacle_id and other_link is non-empty.
struct AllowedContact {
  std::string link;
  std::string obstacle_id;
  std::string other_link;
};

/// Caps on a scene (the server's flags).
struct SceneLimits {
  int max_obstacles = 256;       ///< --max-obstacles
  int max_robot_spheres = 4096;  ///< robot_geometry.spheres, and the spheres of planar radii
  int max_allowed_contacts = 4096;
};

inline constexpr size_t kMaxObstacleIdBytes = 128;
/// A quaternion whose norm differs from 1 by more than this is refused (within it: normalized).
inline constexpr double kQuaternionUnitTolerance = 1e-6;
/// A half-space normal shorter than this is refused as zero.
inline constexpr double kMinHalfSpaceNormal = 1e-9;

struct Scene {
  std::vector<Obstacle> obstacles;
  /// Required clearance, metres, finite and >= 0 (0: touching allowed, overlapping not).
  double margin = 0.0;
  /// Empty: the robot's own collision model.
  RobotGeometry robot_geometry;
  /// Turns self-collision off (checked by default).
  bool disable_self_collision = false;
  std::vector<AllowedContact> allowed;

  /// Checks everything that does not need the robot (the checker, collision.h, checks links and
  /// planar radii counts against it). Errors, kInvalidArgument with the proto's field names
  /// relative to the request ("scene." prefixed):
  ///  - "scene.obstacles": more than limits.max_obstacles;
  ///  - "scene.obstacles[i].id": empty, over kMaxObstacleIdBytes, or the same as an earlier one;
  ///  - "scene.obstacles[i].sphere.center", ".radius", ".box.center", ".box.orientation",
  ///    ".box.half_extents[k]", ".capsule.a", ".capsule.b", ".capsule.radius",
  ///    ".half_space.point", ".half_space.normal": NaN or Inf, a size <= 0, a quaternion whose
  ///    norm is off 1 by more than kQuaternionUnitTolerance, a normal shorter than
  ///    kMinHalfSpaceNormal;
  ///  - "scene.margin": NaN, Inf or negative;
  ///  - "scene.robot_geometry.spheres": more than limits.max_robot_spheres;
  ///    "scene.robot_geometry.spheres[i].link" empty, ".center" non-finite, ".radius" <= 0 or
  ///    non-finite; "scene.robot_geometry.planar_link_radii[i]": NaN, Inf or negative; both
  ///    spheres and planar_link_radii given ("scene.robot_geometry");
  ///  - "scene.allowed": more than limits.max_allowed_contacts; "scene.allowed[i].link" empty;
  ///    "scene.allowed[i]" with both or neither of obstacle_id and other_link;
  ///    "scene.allowed[i].obstacle_id" naming no obstacle of the scene.
  Status Validate(const SceneLimits& limits = {}) const;
};

}  // namespace geodesic
