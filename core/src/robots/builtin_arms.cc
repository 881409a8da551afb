// The built-in real arms: URDF texts embedded at build time (core/robots/, see SOURCES.md there),
// each parsed once on first use.

#include <array>
#include <limits>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "geodesic/spatial_arm.h"
#include "robots/embedded_files_internal.h"

namespace geodesic {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A built-in arm and the acceleration and jerk limits of its chain joints, base first (rad/s²,
// rad/s³); rate_count 0: none that we can cite (JointInfo keeps +infinity).
struct BuiltinSpec {
  const char* name;
  const char* end_effector;
  std::array<const char*, 7> joints;
  std::array<double, 7> max_acceleration;
  std::array<double, 7> max_jerk;
  int rate_count;  ///< joints with rate limits (0: none)
};

// Panda: libfranka's kMaxJointAcceleration and kMaxJointJerk (frankaemika/libfranka,
// include/franka/rate_limiting.h, in the releases for the Panda; later releases carry the
// FR3's constants): the ceilings of libfranka's rate limiter for joint commands at 1 kHz.
// iiwa14: the drake:acceleration attributes of the embedded URDF's <limit> elements (Drake's
// iiwa14_no_collision.urdf, RobotLocomotion/models; see core/robots/SOURCES.md), which urdfdom
// does not read; Drake publishes no jerk limits for it.

// iiwa14: the URDF's <transmission> blocks carry drake:rotor_inertia and drake:gear_ratio. Drake
// adds the reflected rotor inertia rotor_inertia·gear_ratio² to M's diagonal (3.382 kg·m² for
// joints 1–4, 1.321 for joint 5, 1.162 for joints 6–7: as large as the link terms). It is left
// out here (M is the links' alone, like MuJoCo and KDL); the lead adds armature as an optional
// request field.
constexpr BuiltinSpec kBuiltins[] = {
    {"ur5e", "tool0", {}, {}, {}, 0},
    {"ur5", "tool0", {}, {}, {}, 0},
    {"panda",
     "panda_hand_tcp",
     {"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4", "panda_joint5",
      "panda_joint6", "panda_joint7"},
     {15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0},
     {7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0},
     7},
    {"iiwa14",
     "iiwa_link_ee",
     {"iiwa_joint_1", "iiwa_joint_2", "iiwa_joint_3", "iiwa_joint_4", "iiwa_joint_5",
      "iiwa_joint_6", "iiwa_joint_7"},
     {8.57, 8.57, 8.74, 11.36, 12.23, 15.72, 15.72},
     {kInf, kInf, kInf, kInf, kInf, kInf, kInf},
     7},
};
constexpr int kBuiltinCount = static_cast<int>(sizeof(kBuiltins) / sizeof(kBuiltins[0]));

// The built-in arms' allowed self-collision pairs besides adjacent bodies, by the child links
// that name the bodies: what DeriveAllowedBodyPairs (collision.h) gives for the arm's sphere set
// with its default options (core/robots/collision/SOURCES.md says how; a test re-derives it).
struct BuiltinAllowedPair {
  const char* robot;
  const char* a;
  const char* b;
};
constexpr BuiltinAllowedPair kBuiltinAllowedPairs[] = {
    {"panda", "panda_link0", "panda_link2"},  {"panda", "panda_link0", "panda_link3"},
    {"panda", "panda_link0", "panda_link4"},  {"panda", "panda_link1", "panda_link3"},
    {"panda", "panda_link1", "panda_link4"},  {"panda", "panda_link2", "panda_link4"},
    {"panda", "panda_link3", "panda_link5"},  {"panda", "panda_link3", "panda_link6"},
    {"panda", "panda_link3", "panda_link7"},  {"panda", "panda_link4", "panda_link6"},
    {"panda", "panda_link4", "panda_link7"},  {"ur5", "wrist_1_link", "wrist_3_link"},
    {"iiwa14", "base", "iiwa_link_2"},        {"iiwa14", "base", "iiwa_link_3"},
    {"iiwa14", "base", "iiwa_link_4"},        {"iiwa14", "iiwa_link_1", "iiwa_link_3"},
    {"iiwa14", "iiwa_link_1", "iiwa_link_4"}, {"iiwa14", "iiwa_link_1", "iiwa_link_5"},
    {"iiwa14", "iiwa_link_1", "iiwa_link_6"}, {"iiwa14", "iiwa_link_1", "iiwa_link_7"},
    {"iiwa14", "iiwa_link_2", "iiwa_link_4"}, {"iiwa14", "iiwa_link_2", "iiwa_link_5"},
    {"iiwa14", "iiwa_link_2", "iiwa_link_6"}, {"iiwa14", "iiwa_link_2", "iiwa_link_7"},
    {"iiwa14", "iiwa_link_3", "iiwa_link_5"}, {"iiwa14", "iiwa_link_3", "iiwa_link_6"},
    {"iiwa14", "iiwa_link_3", "iiwa_link_7"}, {"iiwa14", "iiwa_link_4", "iiwa_link_6"},
    {"iiwa14", "iiwa_link_4", "iiwa_link_7"},
};

struct Slot {
  std::once_flag once;
  StatusOr<std::shared_ptr<const SpatialArm>> arm = InternalError("not parsed");
};

Slot* Slots() {
  static Slot slots[kBuiltinCount];
  return slots;
}

std::string_view EmbeddedText(std::string_view name) {
  for (int i = 0; i < internal::kEmbeddedFileCount; ++i) {
    if (name == internal::kEmbeddedFiles[i].name) return internal::kEmbeddedFiles[i].text();
  }
  return {};
}

}  // namespace

std::vector<CollisionSphere> BuiltinCollisionSpheres(std::string_view name) {
  std::vector<CollisionSphere> spheres;
  for (int i = 0; i < internal::kEmbeddedSphereCount; ++i) {
    const internal::EmbeddedSphere& e = internal::kEmbeddedSpheres[i];
    if (name != e.robot) continue;
    spheres.push_back({e.link, Eigen::Vector3d(e.x, e.y, e.z), e.radius});
  }
  return spheres;
}

std::vector<std::pair<std::string, std::string>> BuiltinAllowedLinks(std::string_view name) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const BuiltinAllowedPair& p : kBuiltinAllowedPairs) {
    if (name == p.robot) pairs.emplace_back(p.a, p.b);
  }
  return pairs;
}

std::vector<std::string> BuiltinSpatialArmNames() {
  std::vector<std::string> names;
  for (const BuiltinSpec& b : kBuiltins) names.emplace_back(b.name);
  return names;
}

std::string_view BuiltinSpatialArmUrdf(const std::string& name) {
  for (const BuiltinSpec& b : kBuiltins) {
    if (name == b.name) return EmbeddedText(b.name);
  }
  return {};
}

StatusOr<std::shared_ptr<const SpatialArm>> BuiltinSpatialArm(const std::string& name) {
  for (int i = 0; i < kBuiltinCount; ++i) {
    if (name != kBuiltins[i].name) continue;
    Slot& slot = Slots()[i];
    std::call_once(slot.once, [&] {
      const std::string_view text = EmbeddedText(kBuiltins[i].name);
      if (text.empty()) {
        slot.arm = InternalError("built-in URDF '" + name + "' is not embedded");
        return;
      }
      UrdfOptions options;
      options.end_effector_link = kBuiltins[i].end_effector;
      options.name = kBuiltins[i].name;
      for (int j = 0; j < kBuiltins[i].rate_count; ++j) {
        options.rate_limits.push_back(
            {kBuiltins[i].joints[j], kBuiltins[i].max_acceleration[j], kBuiltins[i].max_jerk[j]});
      }
      options.collision_spheres = BuiltinCollisionSpheres(kBuiltins[i].name);
      options.allowed_collision_links = BuiltinAllowedLinks(kBuiltins[i].name);
      StatusOr<std::shared_ptr<const SpatialArm>> arm =
          SpatialArm::FromUrdf(std::string(text), options);
      // The embedded texts are tested; a failure here is a bug in core, not bad input.
      slot.arm = arm.ok() ? std::move(arm)
                          : StatusOr<std::shared_ptr<const SpatialArm>>(InternalError(
                                "built-in arm '" + name + "': " + arm.status().ToString()));
    });
    return slot.arm;
  }
  std::string known;
  for (const BuiltinSpec& b : kBuiltins) known += (known.empty() ? "" : ", ") + std::string(b.name);
  return InvalidArgumentError("name", "unknown built-in arm '" + name + "'; known: " + known);
}

}  // namespace geodesic
