// SpatialArm::FromUrdf: cheap caps on the raw text, urdfdom behind a console capture and a
// try/catch, validation of every number, then the chain model (fixed bodies merged exactly).

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "common/format.h"
#include "geodesic/spatial_arm.h"
#include "robots/urdf_text_internal.h"

namespace geodesic {

namespace internal {

long CountLinkTags(const std::string& s) {
  long count = 0;
  for (size_t pos = s.find("<link"); pos != std::string::npos; pos = s.find("<link", pos + 5)) {
    const size_t next = pos + 5;
    if (next >= s.size()) break;
    const char c = s[next];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '>' || c == '/') ++count;
  }
  return count;
}

int MaxXmlDepth(const std::string& s) {
  int depth = 0, max_depth = 0;
  const size_t n = s.size();
  size_t i = 0;
  auto skip_past = [&](const char* end) {
    const size_t e = s.find(end, i);
    i = e == std::string::npos ? n : e + std::char_traits<char>::length(end);
  };
  while (i < n) {
    if (s[i] != '<') {
      ++i;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (s.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (s.compare(i, 2, "<?") == 0) {
      skip_past("?>");
    } else if (s.compare(i, 2, "<!") == 0) {
      skip_past(">");
    } else if (s.compare(i, 2, "</") == 0) {
      --depth;
      skip_past(">");
    } else {
      // An opening tag: find its '>' outside quoted attribute values.
      char quote = 0;
      size_t j = i + 1;
      for (; j < n; ++j) {
        const char c = s[j];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      if (j >= n) break;
      if (s[j - 1] != '/') max_depth = std::max(max_depth, ++depth);
      i = j + 1;
    }
  }
  return max_depth;
}

}  // namespace internal

namespace {

using internal::CountLinkTags;
using internal::MaxXmlDepth;

using internal::FormatDouble;

constexpr const char* kField = "urdf_xml";
// Deeper XML than this is refused before TinyXML (which recurses once per level) sees it. A URDF
// needs about 5 levels; Gazebo/transmission extensions a few more.
constexpr int kMaxXmlDepth = 100;

Status UrdfError(const std::string& message) { return InvalidArgumentError(kField, message); }

// ---------------------------------------------------------------------------------------------
// urdfdom's console output. urdfdom reports through console_bridge, which prints to the
// terminal. A process-wide handler, installed once, sends messages from a thread that is inside
// FromUrdf to that thread's buffer (quoted in the error) and forwards everything else to the
// handler that was there before, so other users of console_bridge are unaffected.

// What urdfdom said during one parse on this thread.
struct Captured {
  std::string messages;  // warnings and errors, "; "-separated, at most ~8 KiB
  int errors = 0;        // messages at level ERROR
};

thread_local Captured* t_capture = nullptr;

class CaptureHandler final : public console_bridge::OutputHandler {
 public:
  explicit CaptureHandler(console_bridge::OutputHandler* previous) : previous_(previous) {}
  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override {
    if (t_capture != nullptr) {
      if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) ++t_capture->errors;
        std::string& m = t_capture->messages;
        if (m.size() < 8192) {
          if (!m.empty()) m += "; ";
          m += text;
        }
      }
      return;
    }
    if (previous_ != nullptr) previous_->log(text, level, filename, line);
  }

 private:
  console_bridge::OutputHandler* previous_;
};

class ScopedCapture {
 public:
  explicit ScopedCapture(Captured* buffer) {
    static std::once_flag once;
    std::call_once(once, [] {
      // Leaked on purpose: console_bridge keeps the pointer for the life of the process.
      static CaptureHandler* handler = new CaptureHandler(console_bridge::getOutputHandler());
      console_bridge::useOutputHandler(handler);
      // Errors must reach the handler: some urdfdom errors are visible nowhere else (see
      // FromUrdf). console_bridge's default level (WARN) passes them; a stricter one is relaxed.
      if (console_bridge::getLogLevel() > console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
        console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
      }
    });
    saved_ = t_capture;
    t_capture = buffer;
  }
  ~ScopedCapture() { t_capture = saved_; }
  ScopedCapture(const ScopedCapture&) = delete;
  ScopedCapture& operator=(const ScopedCapture&) = delete;

 private:
  Captured* saved_;
};

// ---------------------------------------------------------------------------------------------
// Validation of urdfdom's numbers.

struct Pose {
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
};

Pose Compose(const Pose& a, const Pose& b) {
  Pose out;
  out.rot = a.rot * b.rot;
  out.pos = a.pos + a.rot * b.pos;
  return out;
}

bool Finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool Finite(const urdf::Pose& p) {
  return Finite(p.position) && std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) &&
         std::isfinite(p.rotation.z) && std::isfinite(p.rotation.w);
}

Pose ToPose(const urdf::Pose& p) {
  Pose out;
  const Eigen::Quaterniond quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  out.rot = quat.normalized().toRotationMatrix();
  out.pos = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return out;
}

bool IsMovable(int type) {
  return type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS ||
         type == urdf::Joint::PRISMATIC || type == urdf::Joint::PLANAR ||
         type == urdf::Joint::FLOATING;
}

const char* TypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

Eigen::Matrix3d InertiaTensor(const urdf::Inertial& in) {
  Eigen::Matrix3d i;
  i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return i;
}

Status ValidateJoint(const urdf::Joint& j) {
  const std::string who = "joint '" + j.name + "'";
  if (!Finite(j.parent_to_joint_origin_transform)) {
    return UrdfError(who + ": <origin> has a non-finite value");
  }
  if (j.type == urdf::Joint::UNKNOWN) return UrdfError(who + ": unknown joint type");
  const bool has_axis = j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS ||
                        j.type == urdf::Joint::PRISMATIC || j.type == urdf::Joint::PLANAR;
  if (has_axis) {
    if (!Finite(j.axis)) return UrdfError(who + ": <axis> has a non-finite value");
    const double norm = std::sqrt(j.axis.x * j.axis.x + j.axis.y * j.axis.y + j.axis.z * j.axis.z);
    if (!(norm > 1e-12)) return UrdfError(who + ": <axis> has zero length");
  }
  if (j.limits) {
    const urdf::JointLimits& l = *j.limits;
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || !std::isfinite(l.velocity) ||
        !std::isfinite(l.effort)) {
      return UrdfError(who + ": <limit> has a non-finite value");
    }
    if ((j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::PRISMATIC) &&
        l.lower > l.upper) {
      return UrdfError(who + ": <limit> lower " + FormatDouble(l.lower) + " exceeds upper " +
                       FormatDouble(l.upper));
    }
  }
  if (j.mimic) {
    if (!std::isfinite(j.mimic->multiplier) || !std::isfinite(j.mimic->offset)) {
      return UrdfError(who + ": <mimic> has a non-finite value");
    }
  }
  return OkStatus();
}

Status ValidateInertial(const urdf::Link& link) {
  if (!link.inertial) return OkStatus();
  const urdf::Inertial& in = *link.inertial;
  const std::string who = "link '" + link.name + "'";
  if (!Finite(in.origin)) return UrdfError(who + ": <inertial><origin> has a non-finite value");
  if (std::isnan(in.mass)) return UrdfError(who + ": mass is NaN");
  if (!std::isfinite(in.mass)) return UrdfError(who + ": mass is infinite");
  if (in.mass < 0.0) return UrdfError(who + ": mass " + FormatDouble(in.mass) + " is negative");
  const Eigen::Matrix3d i = InertiaTensor(in);
  if (!i.allFinite()) return UrdfError(who + ": <inertia> has a non-finite value");
  if (in.mass == 0.0) {
    if (i.cwiseAbs().maxCoeff() != 0.0) {
      return UrdfError(who + ": mass is 0 but the inertia tensor is not (a massless frame needs " +
                       "a zero tensor)");
    }
    return OkStatus();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(i, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d& ev = eig.eigenvalues();  // ascending
  const double tol = 1e-9 * std::max(ev.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  if (ev[0] < -tol) {
    return UrdfError(who + ": inertia tensor is not positive semidefinite (principal moments " +
                     FormatDouble(ev[0]) + ", " + FormatDouble(ev[1]) + ", " + FormatDouble(ev[2]) +
                     ")");
  }
  if (ev[0] + ev[1] < ev[2] - tol) {
    return UrdfError(who + ": principal moments " + FormatDouble(ev[0]) + ", " +
                     FormatDouble(ev[1]) + ", " + FormatDouble(ev[2]) +
                     " violate the triangle inequality (the two smaller must add up to at least "
                     "the largest)");
  }
  return OkStatus();
}

struct Contribution {
  double mass;
  Eigen::Vector3d com;      // in the body frame
  Eigen::Matrix3d inertia;  // about com, body axes
};

// What a URDF's <collision> elements gave: spheres in link frames, and what was ignored.
struct UrdfCollision {
  std::vector<CollisionSphere> spheres;
  int ignored_boxes = 0, ignored_meshes = 0, ignored_other = 0;
  std::vector<std::string> ignored_links;  // first few, for the note
};

// Cap on the spheres that cover one <cylinder> (longer ones get wider spacing).
constexpr int kMaxCylinderSpheres = 64;

// A cylinder of radius r and length `length` along z of `frame`, centred at its origin, as a
// chain of spheres on its axis (see UrdfOptions::collision_spheres for the covering argument).
void CoverCylinder(const std::string& link, const Pose& frame, double r, double length,
                   std::vector<CollisionSphere>* out) {
  int m = std::max(2, static_cast<int>(std::ceil(length / r)) + 1);
  m = std::min(m, kMaxCylinderSpheres);
  const double h = length / (m - 1);
  const double radius = std::sqrt(r * r + 0.25 * h * h);
  for (int k = 0; k < m; ++k) {
    const double z = -0.5 * length + h * k;
    out->push_back({link, frame.pos + frame.rot.col(2) * z, radius});
  }
}

// The sphere and cylinder primitives of one link's <collision> elements, in the link's frame.
Status ReadCollision(const urdf::Link& l, UrdfCollision* out) {
  for (const urdf::CollisionSharedPtr& c : l.collision_array) {
    if (!c || !c->geometry) continue;
    const std::string who = "link '" + l.name + "': <collision>";
    if (!Finite(c->origin)) return UrdfError(who + " <origin> has a non-finite value");
    const Pose frame = ToPose(c->origin);
    const urdf::Geometry& g = *c->geometry;
    if (g.type == urdf::Geometry::SPHERE) {
      const double r = static_cast<const urdf::Sphere&>(g).radius;
      if (!std::isfinite(r) || !(r > 0.0)) {
        return UrdfError(who + " <sphere> radius must be finite and > 0, got " + FormatDouble(r));
      }
      out->spheres.push_back({l.name, frame.pos, r});
    } else if (g.type == urdf::Geometry::CYLINDER) {
      const auto& cyl = static_cast<const urdf::Cylinder&>(g);
      if (!std::isfinite(cyl.radius) || !(cyl.radius > 0.0) || !std::isfinite(cyl.length) ||
          cyl.length < 0.0) {
        return UrdfError(who + " <cylinder> needs a finite radius > 0 and length >= 0, got " +
                         FormatDouble(cyl.radius) + " and " + FormatDouble(cyl.length));
      }
      CoverCylinder(l.name, frame, cyl.radius, cyl.length, &out->spheres);
    } else {
      if (g.type == urdf::Geometry::BOX) {
        ++out->ignored_boxes;
      } else if (g.type == urdf::Geometry::MESH) {
        ++out->ignored_meshes;
      } else {
        ++out->ignored_other;
      }
      if (out->ignored_links.size() < 4 &&
          std::find(out->ignored_links.begin(), out->ignored_links.end(), l.name) ==
              out->ignored_links.end()) {
        out->ignored_links.push_back(l.name);
      }
    }
  }
  return OkStatus();
}

std::string CollisionNote(const UrdfCollision& c) {
  const int ignored = c.ignored_boxes + c.ignored_meshes + c.ignored_other;
  if (ignored == 0) return {};
  std::string links;
  for (const std::string& l : c.ignored_links) links += (links.empty() ? "'" : ", '") + l + "'";
  return "ignored " + std::to_string(ignored) + " <collision> element(s) that are not spheres or " +
         "cylinders (" + std::to_string(c.ignored_boxes) + " box, " +
         std::to_string(c.ignored_meshes) + " mesh, " + std::to_string(c.ignored_other) +
         " other; on links " + links +
         (ignored > static_cast<int>(c.ignored_links.size()) ? ", ..." : "") + ")";
}

}  // namespace

// Builds the model; friend of SpatialArm. Build() runs the steps below in order, each on the
// model urdfdom parsed and the arm under construction.
class SpatialArmBuilder {
 public:
  static StatusOr<std::shared_ptr<const SpatialArm>> Build(const urdf::ModelInterface& model,
                                                           const UrdfOptions& options);

 private:
  using ChainIndex = std::unordered_map<std::string, int>;

  // Every joint's and link's numbers, and that no link has two parent joints.
  static Status ValidateModel(const urdf::ModelInterface& model);
  // The joints from base_link down to the end effector, base first.
  static StatusOr<std::vector<urdf::JointConstSharedPtr>> ChainPath(
      const urdf::ModelInterface& model, const std::string& base_name, const UrdfOptions& options);
  // The path's movable joints into arm->joints_ and arm->limits_, with their chain indices.
  static Status AddChainJoints(const std::vector<urdf::JointConstSharedPtr>& path,
                               const std::string& base_name, const UrdfOptions& options,
                               SpatialArm* arm, ChainIndex* chain_index);
  // options.rate_limits into the chain joints' JointInfo.
  static Status ApplyRateLimits(const UrdfOptions& options, const ChainIndex& chain_index,
                                SpatialArm* arm);
  // Every movable joint off the chain, locked at 0, in depth-first order from the root; one that
  // mimics a chain joint would move with q, which a locked joint cannot.
  static Status LockOffChainJoints(const urdf::LinkConstSharedPtr& root,
                                   const ChainIndex& chain_index, SpatialArm* arm);
  // Walks base_link's subtree, giving each link its body (−1: fixed to the base) and its pose in
  // that body's frame: the chain bodies' joint frames and axes, the end effector's pose in the
  // last body, and each body's inertial parts (in the body frame).
  static Status WalkBodies(const urdf::ModelInterface& model, const urdf::LinkConstSharedPtr& base,
                           const UrdfOptions& options, const ChainIndex& chain_index,
                           SpatialArm* arm, std::vector<std::vector<Contribution>>* parts,
                           UrdfCollision* collision);
  // Merges each body's parts about their common centre of mass (exact: parallel-axis theorem).
  static void MergeInertias(const std::vector<std::vector<Contribution>>& parts, SpatialArm* arm);
  // The collision model: options.collision_spheres or the URDF's, and the allowed body pairs.
  static Status SetCollisionModel(const UrdfOptions& options, UrdfCollision urdf, SpatialArm* arm);
};

Status SpatialArmBuilder::ValidateModel(const urdf::ModelInterface& model) {
  for (const auto& [name, joint] : model.joints_) {
    if (joint) GEODESIC_RETURN_IF_ERROR(ValidateJoint(*joint));
  }
  for (const auto& [name, link] : model.links_) {
    if (link) GEODESIC_RETURN_IF_ERROR(ValidateInertial(*link));
  }
  // urdfdom accepts a link that is the child of two joints (the later one overwrites its parent
  // joint); a URDF is a tree, so such a graph is refused here, naming both joints.
  std::unordered_map<std::string, std::string> parent_joint;
  for (const auto& [name, joint] : model.joints_) {
    if (!joint) continue;
    const auto [it, inserted] = parent_joint.emplace(joint->child_link_name, name);
    if (!inserted) {
      return UrdfError("link '" + joint->child_link_name + "' has two parent joints, '" +
                       it->second + "' and '" + name + "'; a URDF must be a tree");
    }
  }
  return OkStatus();
}

StatusOr<std::vector<urdf::JointConstSharedPtr>> SpatialArmBuilder::ChainPath(
    const urdf::ModelInterface& model, const std::string& base_name, const UrdfOptions& options) {
  const urdf::LinkConstSharedPtr ee = model.getLink(options.end_effector_link);
  if (!ee) {
    return InvalidArgumentError("end_effector_link", "unknown link '" + options.end_effector_link +
                                                         "' in robot '" + model.getName() + "'");
  }
  // The path from the end effector up to base_link (urdfdom guarantees a tree; the step bound
  // guards anyway).
  std::vector<urdf::JointConstSharedPtr> path;
  urdf::LinkConstSharedPtr link = ee;
  const size_t max_steps = model.links_.size() + 1;
  while (link && link->name != base_name && path.size() <= max_steps) {
    if (!link->parent_joint) {
      link = nullptr;
      break;
    }
    path.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
  }
  if (!link || link->name != base_name) {
    return InvalidArgumentError("end_effector_link", "no path from base_link '" + base_name +
                                                         "' down to '" + options.end_effector_link +
                                                         "': it is not below it");
  }
  std::reverse(path.begin(), path.end());
  return path;
}

Status SpatialArmBuilder::AddChainJoints(const std::vector<urdf::JointConstSharedPtr>& path,
                                         const std::string& base_name, const UrdfOptions& options,
                                         SpatialArm* arm, ChainIndex* chain_index) {
  for (const urdf::JointConstSharedPtr& j : path) {
    const std::string who = "joint '" + j->name + "' on the chain from '" + base_name + "' to '" +
                            options.end_effector_link + "'";
    if (j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR) {
      return UrdfError(who + " is " + TypeName(j->type) +
                       "; only revolute, continuous, prismatic and fixed joints are supported");
    }
    if (j->type == urdf::Joint::FIXED) continue;
    if (j->mimic) {
      return UrdfError(who + " mimics joint '" + j->mimic->joint_name +
                       "'; mimic joints are not supported on the chain");
    }
    JointInfo info;
    info.name = j->name;
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (j->type == urdf::Joint::CONTINUOUS) {
      info.type = JointType::kContinuous;
      info.lower = -inf;
      info.upper = inf;
    } else {
      info.type = j->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
      if (!j->limits) return UrdfError("joint '" + j->name + "' has no <limit>");
      info.lower = j->limits->lower;
      info.upper = j->limits->upper;
    }
    if (j->limits) {
      info.max_velocity = j->limits->velocity > 0.0 ? j->limits->velocity : inf;
      info.max_effort = j->limits->effort > 0.0 ? j->limits->effort : inf;
    }
    (*chain_index)[j->name] = static_cast<int>(arm->joints_.size());
    arm->joints_.push_back(std::move(info));
  }
  const int n = static_cast<int>(arm->joints_.size());
  arm->limits_ = JointLimits::Unbounded(n, /*periodic=*/false);
  for (int i = 0; i < n; ++i) {
    arm->limits_.lower[i] = arm->joints_[i].lower;
    arm->limits_.upper[i] = arm->joints_[i].upper;
    arm->limits_.periodic[i] = arm->joints_[i].type == JointType::kContinuous;
  }
  if (n == 0) {
    return InvalidArgumentError("end_effector_link", "no movable joint between base_link '" +
                                                         base_name + "' and '" +
                                                         options.end_effector_link + "'");
  }
  return OkStatus();
}

Status SpatialArmBuilder::ApplyRateLimits(const UrdfOptions& options, const ChainIndex& chain_index,
                                          SpatialArm* arm) {
  for (size_t r = 0; r < options.rate_limits.size(); ++r) {
    const UrdfOptions::RateLimits& rl = options.rate_limits[r];
    const std::string field = "rate_limits[" + std::to_string(r) + "]";
    const auto it = chain_index.find(rl.joint);
    if (it == chain_index.end()) {
      return InvalidArgumentError(field + ".joint",
                                  "'" + rl.joint + "' is not a joint of the chain");
    }
    if (!(rl.max_acceleration > 0.0)) {
      return InvalidArgumentError(field + ".max_acceleration",
                                  "must be > 0, got " + FormatDouble(rl.max_acceleration));
    }
    if (!(rl.max_jerk > 0.0)) {
      return InvalidArgumentError(field + ".max_jerk",
                                  "must be > 0, got " + FormatDouble(rl.max_jerk));
    }
    arm->joints_[it->second].max_acceleration = rl.max_acceleration;
    arm->joints_[it->second].max_jerk = rl.max_jerk;
  }
  return OkStatus();
}

Status SpatialArmBuilder::LockOffChainJoints(const urdf::LinkConstSharedPtr& root,
                                             const ChainIndex& chain_index, SpatialArm* arm) {
  std::vector<urdf::LinkConstSharedPtr> stack{root};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr l = stack.back();
    stack.pop_back();
    for (auto it = l->child_joints.rbegin(); it != l->child_joints.rend(); ++it) {
      const urdf::JointSharedPtr& j = *it;
      if (!chain_index.count(j->name) && IsMovable(j->type)) {
        if (j->mimic && chain_index.count(j->mimic->joint_name)) {
          return UrdfError("joint '" + j->name + "' (off the chain) mimics chain joint '" +
                           j->mimic->joint_name + "'; that is not supported");
        }
        arm->locked_joints_.push_back(j->name);
      }
    }
    for (auto it = l->child_links.rbegin(); it != l->child_links.rend(); ++it) {
      stack.push_back(*it);
    }
  }
  return OkStatus();
}

Status SpatialArmBuilder::WalkBodies(const urdf::ModelInterface& model,
                                     const urdf::LinkConstSharedPtr& base,
                                     const UrdfOptions& options, const ChainIndex& chain_index,
                                     SpatialArm* arm, std::vector<std::vector<Contribution>>* parts,
                                     UrdfCollision* collision) {
  const int n = arm->dof();
  arm->bodies_.resize(n);
  parts->assign(n, {});
  arm->body_names_.assign(static_cast<size_t>(n) + 1, "base");
  std::vector<std::string>* body_names = &arm->body_names_;
  bool ee_seen = false;
  struct Item {
    urdf::LinkConstSharedPtr link;
    int body;
    Pose in_body;
  };
  std::vector<Item> stack{{base, -1, Pose{}}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const urdf::Link& l = *item.link;
    LinkFrame frame;
    frame.body = item.body + 1;
    frame.rotation = item.in_body.rot;
    frame.position = item.in_body.pos;
    arm->link_frames_.emplace_back(l.name, frame);
    if (options.collision_spheres.empty()) GEODESIC_RETURN_IF_ERROR(ReadCollision(l, collision));
    if (item.body >= 0 && l.inertial && l.inertial->mass > 0.0) {
      const Pose inertial = Compose(item.in_body, ToPose(l.inertial->origin));
      const Eigen::Matrix3d local = InertiaTensor(*l.inertial);
      (*parts)[item.body].push_back(
          {l.inertial->mass, inertial.pos, inertial.rot * local * inertial.rot.transpose()});
    }
    if (l.name == options.end_effector_link) {
      if (item.body != n - 1) return InternalError("end effector is not on the last chain body");
      arm->ee_in_last_ = item.in_body.pos;
      arm->ee_rot_in_last_ = item.in_body.rot;
      ee_seen = true;
    }
    for (const urdf::JointSharedPtr& j : l.child_joints) {
      const urdf::LinkConstSharedPtr child = model.getLink(j->child_link_name);
      if (!child) continue;
      const Pose origin = Compose(item.in_body, ToPose(j->parent_to_joint_origin_transform));
      const auto it = chain_index.find(j->name);
      if (it == chain_index.end()) {
        stack.push_back({child, item.body, origin});  // fixed, or locked at q = 0
        continue;
      }
      const int i = it->second;
      if (item.body != i - 1) return InternalError("chain joints out of order");
      SpatialArm::Body& b = arm->bodies_[i];
      b.rot_fixed = origin.rot;
      b.pos_fixed = origin.pos;
      b.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z).normalized();
      b.prismatic = j->type == urdf::Joint::PRISMATIC;
      (*body_names)[static_cast<size_t>(i) + 1] = child->name;
      stack.push_back({child, i, Pose{}});
    }
  }
  if (!ee_seen) return InternalError("end effector not reached");
  std::sort(arm->link_frames_.begin(), arm->link_frames_.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  return OkStatus();
}

Status SpatialArmBuilder::SetCollisionModel(const UrdfOptions& options, UrdfCollision urdf,
                                            SpatialArm* arm) {
  if (options.collision_spheres.empty()) {
    arm->collision_spheres_ = std::move(urdf.spheres);
    arm->collision_note_ = CollisionNote(urdf);
  } else {
    for (size_t i = 0; i < options.collision_spheres.size(); ++i) {
      const CollisionSphere& c = options.collision_spheres[i];
      const std::string field = "collision_spheres[" + std::to_string(i) + "]";
      if (!arm->FindLink(c.link)) {
        return InvalidArgumentError(field + ".link", "'" + c.link + "' is not a link of the arm");
      }
      if (!c.center.allFinite() || !std::isfinite(c.radius) || !(c.radius > 0.0)) {
        return InvalidArgumentError(field, "needs a finite centre and a finite radius > 0");
      }
    }
    arm->collision_spheres_ = options.collision_spheres;
  }
  for (size_t i = 0; i < options.allowed_collision_links.size(); ++i) {
    const auto& [a, b] = options.allowed_collision_links[i];
    const std::optional<LinkFrame> fa = arm->FindLink(a), fb = arm->FindLink(b);
    if (!fa || !fb) {
      return InvalidArgumentError("allowed_collision_links[" + std::to_string(i) + "]",
                                  "'" + (fa ? b : a) + "' is not a link of the arm");
    }
    if (fa->body == fb->body) continue;
    arm->allowed_body_pairs_.emplace_back(std::min(fa->body, fb->body),
                                          std::max(fa->body, fb->body));
  }
  std::sort(arm->allowed_body_pairs_.begin(), arm->allowed_body_pairs_.end());
  arm->allowed_body_pairs_.erase(
      std::unique(arm->allowed_body_pairs_.begin(), arm->allowed_body_pairs_.end()),
      arm->allowed_body_pairs_.end());
  return OkStatus();
}

void SpatialArmBuilder::MergeInertias(const std::vector<std::vector<Contribution>>& parts,
                                      SpatialArm* arm) {
  for (int i = 0; i < arm->dof(); ++i) {
    SpatialArm::Body& b = arm->bodies_[i];
    b.mass = 0.0;
    b.com.setZero();
    b.inertia.setZero();
    for (const Contribution& c : parts[i]) {
      b.mass += c.mass;
      b.com += c.mass * c.com;
    }
    if (b.mass == 0.0) continue;
    b.com /= b.mass;
    for (const Contribution& c : parts[i]) {
      const Eigen::Vector3d d = c.com - b.com;
      b.inertia += c.inertia;
      b.inertia.noalias() -= c.mass * d * d.transpose();
      b.inertia.diagonal().array() += c.mass * d.squaredNorm();
    }
  }
}

StatusOr<std::shared_ptr<const SpatialArm>> SpatialArmBuilder::Build(
    const urdf::ModelInterface& model, const UrdfOptions& options) {
  GEODESIC_RETURN_IF_ERROR(ValidateModel(model));
  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) return UrdfError("URDF has no root link");
  const std::string base_name = options.base_link.empty() ? root->name : options.base_link;
  const urdf::LinkConstSharedPtr base = model.getLink(base_name);
  if (!base) {
    return InvalidArgumentError(
        "base_link", "unknown link '" + base_name + "' in robot '" + model.getName() + "'");
  }
  StatusOr<std::vector<urdf::JointConstSharedPtr>> path = ChainPath(model, base_name, options);
  if (!path.ok()) return path.status();

  auto arm = std::shared_ptr<SpatialArm>(new SpatialArm());
  arm->name_ = options.name.empty() ? model.getName() : options.name;
  arm->base_link_ = base_name;
  arm->end_effector_link_ = options.end_effector_link;
  ChainIndex chain_index;
  GEODESIC_RETURN_IF_ERROR(AddChainJoints(*path, base_name, options, arm.get(), &chain_index));
  GEODESIC_RETURN_IF_ERROR(ApplyRateLimits(options, chain_index, arm.get()));
  GEODESIC_RETURN_IF_ERROR(LockOffChainJoints(root, chain_index, arm.get()));
  std::vector<std::vector<Contribution>> parts;
  UrdfCollision collision;
  GEODESIC_RETURN_IF_ERROR(
      WalkBodies(model, base, options, chain_index, arm.get(), &parts, &collision));
  MergeInertias(parts, arm.get());
  GEODESIC_RETURN_IF_ERROR(SetCollisionModel(options, std::move(collision), arm.get()));
  return std::shared_ptr<const SpatialArm>(std::move(arm));
}

StatusOr<std::shared_ptr<const SpatialArm>> SpatialArm::FromUrdf(const std::string& urdf_xml,
                                                                 const UrdfOptions& options) {
  if (options.end_effector_link.empty()) {
    return InvalidArgumentError("end_effector_link", "is required (the end-effector link name)");
  }
  if (urdf_xml.size() > options.max_bytes) {
    return UrdfError("URDF text is " + std::to_string(urdf_xml.size()) + " bytes; the cap is " +
                     std::to_string(options.max_bytes) + " bytes");
  }
  const long links = CountLinkTags(urdf_xml);
  if (links > options.max_links) {
    return UrdfError("URDF has " + std::to_string(links) + " <link> elements; the cap is " +
                     std::to_string(options.max_links));
  }
  const int depth = MaxXmlDepth(urdf_xml);
  if (depth > kMaxXmlDepth) {
    return UrdfError("XML elements are nested " + std::to_string(depth) + " deep; at most " +
                     std::to_string(kMaxXmlDepth) + " levels are accepted");
  }

  Captured captured;
  const std::string& messages = captured.messages;
  urdf::ModelInterfaceSharedPtr model;
  try {
    ScopedCapture capture(&captured);
    model = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    return UrdfError(std::string("urdfdom failed: ") + e.what() +
                     (messages.empty() ? "" : " (" + messages + ")"));
  } catch (...) {
    return UrdfError("urdfdom failed with an unknown exception" +
                     (messages.empty() ? std::string() : " (" + messages + ")"));
  }
  if (!model) {
    return UrdfError("not a valid URDF: " +
                     (messages.empty() ? std::string("urdfdom rejected it") : messages));
  }
  // urdfdom logs some errors and carries on: an unparsable <inertial> leaves the link with
  // mass 0, for example. Any error it reports rejects the URDF.
  if (captured.errors > 0) return UrdfError("not a valid URDF: " + messages);
  try {
    return SpatialArmBuilder::Build(*model, options);
  } catch (const std::exception& e) {
    return UrdfError(std::string("could not build the arm: ") + e.what());
  }
}

}  // namespace geodesic
