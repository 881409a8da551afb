#include "scene_file.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "output_format.h"

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;

// Collects the first violation: "field = value: what it must be".
class Checker {
 public:
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  void Fail(const std::string& field, const std::string& what) {
    if (ok()) error_ = field + ": " + what;
  }
  void Finite(const std::string& field, double v) {
    if (!std::isfinite(v)) Fail(field + " = " + FormatNumber(v, 6), "must be finite");
  }
  void Positive(const std::string& field, double v) {
    if (!(std::isfinite(v) && v > 0.0)) {
      Fail(field + " = " + FormatNumber(v, 6), "must be finite and > 0");
    }
  }
  void Point(const std::string& field, const v1::Point3& p) {
    Finite(field + ".x", p.x());
    Finite(field + ".y", p.y());
    Finite(field + ".z", p.z());
  }
  void Orientation(const std::string& field, const v1::Quaternion& q) {
    const double norm = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
    if (!(std::abs(norm - 1.0) <= 1e-6)) {
      Fail(field, "norm " + FormatNumber(norm, 10) + " must be within 1e-6 of 1");
    }
  }

 private:
  std::string error_;
};

void CheckShape(const v1::Obstacle& o, const std::string& at, Checker* c) {
  switch (o.shape_case()) {
    case v1::Obstacle::kSphere:
      c->Point(at + ".sphere.center", o.sphere().center());
      c->Positive(at + ".sphere.radius", o.sphere().radius());
      return;
    case v1::Obstacle::kBox: {
      const v1::BoxShape& b = o.box();
      c->Point(at + ".box.center", b.center());
      if (b.has_orientation()) c->Orientation(at + ".box.orientation", b.orientation());
      if (b.half_extents_size() != 3) {
        c->Fail(at + ".box.half_extents",
                "expected 3 entries, got " + std::to_string(b.half_extents_size()));
      }
      for (int i = 0; i < b.half_extents_size(); ++i) {
        c->Positive(at + ".box.half_extents[" + std::to_string(i) + "]", b.half_extents(i));
      }
      return;
    }
    case v1::Obstacle::kCapsule:
      c->Point(at + ".capsule.a", o.capsule().a());
      c->Point(at + ".capsule.b", o.capsule().b());
      c->Positive(at + ".capsule.radius", o.capsule().radius());
      return;
    case v1::Obstacle::kHalfSpace: {
      const v1::Point3& n = o.half_space().normal();
      c->Point(at + ".half_space.point", o.half_space().point());
      c->Point(at + ".half_space.normal", n);
      if (!(std::hypot(n.x(), n.y(), n.z()) > 1e-9)) {
        c->Fail(at + ".half_space.normal", "must be longer than 1e-9");
      }
      return;
    }
    case v1::Obstacle::SHAPE_NOT_SET:
      c->Fail(at, "needs a shape: sphere, box, capsule or half_space");
      return;
  }
}

}  // namespace

bool CheckSceneForDrawing(const v1::Scene& scene, std::string* error) {
  Checker c;
  if (!(std::isfinite(scene.margin()) && scene.margin() >= 0.0)) {
    c.Fail("margin = " + FormatNumber(scene.margin(), 6), "must be finite and >= 0");
  }
  if (scene.obstacles_size() > kMaxSceneFileObstacles) {
    c.Fail("obstacles", std::to_string(scene.obstacles_size()) + " obstacles, at most " +
                            std::to_string(kMaxSceneFileObstacles));
  }
  std::set<std::string> ids;
  for (int i = 0; i < scene.obstacles_size() && c.ok(); ++i) {
    const v1::Obstacle& o = scene.obstacles(i);
    const std::string at = "obstacles[" + std::to_string(i) + "]";
    if (o.id().empty() || o.id().size() > 128) {
      c.Fail(at + ".id", "must be 1 to 128 bytes long");
    } else if (!ids.insert(o.id()).second) {
      c.Fail(at + ".id", "'" + o.id() + "' is not unique in the scene");
    }
    CheckShape(o, at, &c);
  }
  if (!c.ok()) *error = c.error();
  return c.ok();
}

bool ReadSceneFile(const std::string& path, v1::Scene* scene, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "--scene: cannot read " + path;
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  const auto status = google::protobuf::util::JsonStringToMessage(text.str(), scene);
  if (!status.ok()) {
    *error = path + ": not a geodesic.v1.Scene in JSON: " + std::string(status.message());
    return false;
  }
  if (!CheckSceneForDrawing(*scene, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace geodesic::cli
