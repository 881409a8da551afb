#pragma once
// Reads a scene file in the proto's JSON form (examples/scenes/*.json: proto Scene as protobuf's
// JSON printer writes it, lowerCamelCase names; snake_case accepted too) into core's Scene, for
// tests and benchmarks. Throws std::runtime_error on what it does not understand.

#include <stdexcept>
#include <string>

#include "core/json_reader.h"
#include "geodesic/scene.h"

namespace geodesic::testing {

inline const Json& Field(const Json& j, const std::string& camel, const std::string& snake) {
  return j.Has(camel) ? j[camel] : j[snake];
}
inline bool HasField(const Json& j, const std::string& camel, const std::string& snake) {
  return j.Has(camel) || j.Has(snake);
}

inline Eigen::Vector3d Point3FromJson(const Json& j) {
  const auto get = [&](const char* k) { return j.Has(k) ? j[k].number : 0.0; };
  return Eigen::Vector3d(get("x"), get("y"), get("z"));
}

inline Obstacle ObstacleFromJson(const Json& j) {
  Obstacle o;
  o.id = j["id"].string;
  if (j.Has("sphere")) {
    const Json& s = j["sphere"];
    o.shape = SphereShape{Point3FromJson(s["center"]), s["radius"].number};
  } else if (j.Has("box")) {
    const Json& b = j["box"];
    BoxShape box;
    box.center = Point3FromJson(b["center"]);
    const Json& h = Field(b, "halfExtents", "half_extents");
    box.half_extents = Eigen::Vector3d(h[0].number, h[1].number, h[2].number);
    if (b.Has("orientation")) {
      const Json& q = b["orientation"];
      const auto get = [&](const char* k) { return q.Has(k) ? q[k].number : 0.0; };
      box.orientation = Eigen::Quaterniond(get("w"), get("x"), get("y"), get("z"));
    }
    o.shape = box;
  } else if (j.Has("capsule")) {
    const Json& c = j["capsule"];
    o.shape = CapsuleShape{Point3FromJson(c["a"]), Point3FromJson(c["b"]), c["radius"].number};
  } else if (HasField(j, "halfSpace", "half_space")) {
    const Json& h = Field(j, "halfSpace", "half_space");
    o.shape = HalfSpaceShape{Point3FromJson(h["point"]), Point3FromJson(h["normal"])};
  } else {
    throw std::runtime_error("obstacle '" + o.id + "' has no shape");
  }
  return o;
}

inline Scene SceneFromJson(const Json& j) {
  Scene scene;
  if (j.Has("obstacles")) {
    for (const Json& o : j["obstacles"].array) scene.obstacles.push_back(ObstacleFromJson(o));
  }
  if (j.Has("margin")) scene.margin = j["margin"].number;
  if (HasField(j, "disableSelfCollision", "disable_self_collision")) {
    scene.disable_self_collision =
        Field(j, "disableSelfCollision", "disable_self_collision").boolean;
  }
  if (j.Has("allowed")) {
    for (const Json& a : j["allowed"].array) {
      AllowedContact c;
      c.link = a["link"].string;
      if (HasField(a, "obstacleId", "obstacle_id")) {
        c.obstacle_id = Field(a, "obstacleId", "obstacle_id").string;
      }
      if (HasField(a, "otherLink", "other_link")) {
        c.other_link = Field(a, "otherLink", "other_link").string;
      }
      scene.allowed.push_back(c);
    }
  }
  if (HasField(j, "robotGeometry", "robot_geometry")) {
    const Json& g = Field(j, "robotGeometry", "robot_geometry");
    if (g.Has("spheres")) {
      for (const Json& s : g["spheres"].array) {
        scene.robot_geometry.spheres.push_back(
            {s["link"].string, Point3FromJson(s["center"]), s["radius"].number});
      }
    }
    if (HasField(g, "planarLinkRadii", "planar_link_radii")) {
      for (const Json& r : Field(g, "planarLinkRadii", "planar_link_radii").array) {
        scene.robot_geometry.planar_link_radii.push_back(r.number);
      }
    }
  }
  return scene;
}

/// The repository's example scene for the Panda (examples/scenes/panda_shelf.json).
inline Scene PandaShelfScene() {
  return SceneFromJson(
      ReadJsonFile(std::string(GEODESIC_SOURCE_DIR) + "/examples/scenes/panda_shelf.json"));
}

}  // namespace geodesic::testing
