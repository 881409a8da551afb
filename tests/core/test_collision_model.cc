// The robot collision model and the checker: the shipped sphere sets (numbers and frames), sphere
// forward kinematics against KDL, the sphere Jacobians and pair gradients against finite
// differences, the broad phase against brute force, self-collision pairs and their derivation,
// URDF <collision> elements, planar link radii, scene validation and the start/goal status.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/json_reader.h"
#include "core/scene_json.h"
#include "core/spatial_test_util.h"
#include "core/test_util.h"
#include "geodesic/collision.h"
#include "geodesic/planar_arm.h"
#include "geodesic/spatial_arm.h"

namespace geodesic {
namespace {

using ::testing::HasSubstr;
using testing::IsErrorWithField;
using testing::IsOk;
using testing::Json;
using testing::KdlChain;
using testing::RandomConfiguration;
using testing::ReadJsonFile;
using testing::SeededRng;

const char* const kArms[] = {"panda", "ur5", "iiwa14"};

std::string SourcePath(const std::string& relative) {
  return std::string(GEODESIC_SOURCE_DIR) + "/" + relative;
}

std::shared_ptr<const SpatialArm> Arm(const std::string& name) {
  StatusOr<std::shared_ptr<const SpatialArm>> arm = BuiltinSpatialArm(name);
  EXPECT_THAT(arm, IsOk());
  return *arm;
}

std::shared_ptr<const CollisionChecker> Checker(RobotPtr robot, const Scene& scene) {
  StatusOr<std::shared_ptr<const CollisionChecker>> c = CollisionChecker::Create(robot, scene);
  EXPECT_THAT(c, IsOk());
  return c.ok() ? *c : nullptr;
}

using SphereKey = std::tuple<std::string, double, double, double, double>;

std::multiset<SphereKey> Keys(const std::vector<CollisionSphere>& spheres) {
  std::multiset<SphereKey> keys;
  for (const CollisionSphere& s : spheres) {
    keys.emplace(s.link, s.center.x(), s.center.y(), s.center.z(), s.radius);
  }
  return keys;
}

std::vector<CollisionSphere> SpheresFromJson(const Json& j) {
  std::vector<CollisionSphere> out;
  for (const auto& [link, spheres] : j["links"].object) {
    for (const Json& s : spheres.array) {
      out.push_back(
          {link,
           Eigen::Vector3d(s["center"][0].number, s["center"][1].number, s["center"][2].number),
           s["radius"].number});
    }
  }
  return out;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// The shipped sphere sets.

TEST(BuiltinSpheres, EmbeddedNumbersEqualTheShippedJson) {
  const std::vector<size_t> counts = {66, 23, 46};
  for (size_t a = 0; a < 3; ++a) {
    const std::string name = kArms[a];
    const Json j = ReadJsonFile(SourcePath("core/robots/collision/" + name + "_spheres.json"));
    EXPECT_EQ(j["robot"].string, name);
    const std::vector<CollisionSphere> shipped = SpheresFromJson(j);
    EXPECT_EQ(shipped.size(), counts[a]) << name;
    // Bit for bit: the CMake-generated table holds the doubles the JSON text denotes.
    EXPECT_EQ(Keys(BuiltinCollisionSpheres(name)), Keys(shipped)) << name;
    EXPECT_EQ(Keys(Arm(name)->collision_spheres()), Keys(shipped)) << name;
  }
  EXPECT_TRUE(BuiltinCollisionSpheres("ur5e").empty());
}

TEST(BuiltinSpheres, ShippedFilesAreTheTeamsCopies) {
  // The team's originals sit in shared/robots/collision beside the repository (CI and the
  // developers' machines); the copies must be byte for byte the same.
  const std::vector<std::string> roots = {SourcePath("../shared/robots/collision"),
                                          "/work/shared/robots/collision"};
  std::string root;
  for (const std::string& r : roots) {
    if (std::filesystem::exists(r + "/panda_spheres.json")) root = r;
  }
  if (root.empty()) GTEST_SKIP() << "shared/robots/collision not found";
  for (const char* name : kArms) {
    const std::string file = std::string(name) + "_spheres.json";
    EXPECT_EQ(ReadText(SourcePath("core/robots/collision/" + file)), ReadText(root + "/" + file))
        << file;
  }
}

// The frame checks of core/robots/collision/SOURCES.md, re-run on the embedded model.
TEST(BuiltinSpheres, FramesAreAsSourcesSays) {
  // The base spheres reach below the mounting plane z = 0 by these depths (m).
  const std::vector<double> below = {0.02, 0.08, 0.09};
  for (size_t a = 0; a < 3; ++a) {
    const auto arm = Arm(kArms[a]);
    Scene scene;
    scene.disable_self_collision = true;
    const auto checker = Checker(arm, scene);
    ASSERT_NE(checker, nullptr);
    CollisionWorkspace ws;
    const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(arm->dof());
    const Eigen::Matrix3Xd centers = checker->SphereCenters(q0, &ws);
    double lowest = 1e9;
    const std::vector<Eigen::Vector3d> chain = arm->ChainPoints(q0);
    for (size_t s = 0; s < checker->spheres().size(); ++s) {
      const RobotSphere& sp = checker->spheres()[s];
      if (sp.body == 0) lowest = std::min(lowest, centers(2, s) - sp.radius);
      // Every centre is near the arm's stick figure (0.15 m, plus the Panda's link1 and link5
      // bodies, which lie between the parent joint and the link origin: within 0.25 m).
      double near = 1e9;
      for (size_t k = 0; k + 1 < chain.size(); ++k) {
        const Eigen::Vector3d ab = chain[k + 1] - chain[k];
        const double t =
            ab.squaredNorm() > 0
                ? std::clamp((centers.col(s) - chain[k]).dot(ab) / ab.squaredNorm(), 0.0, 1.0)
                : 0.0;
        near = std::min(near, (centers.col(s) - chain[k] - t * ab).norm());
      }
      EXPECT_LT(near, 0.25) << kArms[a] << " sphere " << s << " on " << sp.link;
    }
    EXPECT_NEAR(lowest, -below[a], 0.005) << kArms[a];
  }
  // At q = 0 the Panda's panda_link5 and panda_hand spheres overlap: 14 pairs (SOURCES.md).
  const auto panda = Arm("panda");
  const std::vector<CollisionSphere> spheres = BuiltinCollisionSpheres("panda");
  BodyKinematics kin;
  panda->ComputeBodyKinematics(Eigen::VectorXd::Zero(7), &kin);
  const auto world = [&](const CollisionSphere& s) {
    const LinkFrame f = *panda->FindLink(s.link);
    return Eigen::Vector3d(kin.rotation[f.body] * (f.rotation * s.center + f.position) +
                           kin.position.col(f.body));
  };
  int overlaps = 0;
  for (const CollisionSphere& a : spheres) {
    if (a.link != "panda_link5") continue;
    for (const CollisionSphere& b : spheres) {
      if (b.link != "panda_hand") continue;
      overlaps += (world(a) - world(b)).norm() < a.radius + b.radius;
    }
  }
  EXPECT_EQ(overlaps, 14);
}

// ---------------------------------------------------------------------------------------------
// Bodies, forward kinematics and gradients.

TEST(CollisionModel, BodiesAreBaseThenTheChainJointsChildLinks) {
  const auto panda = Arm("panda");
  EXPECT_THAT(panda->body_names(),
              ::testing::ElementsAre("base", "panda_link1", "panda_link2", "panda_link3",
                                     "panda_link4", "panda_link5", "panda_link6", "panda_link7"));
  EXPECT_EQ(panda->FindLink("panda_link0")->body, 0);
  EXPECT_EQ(panda->FindLink("panda_hand")->body, 7);  // fixed to link7 through link8
  EXPECT_EQ(panda->FindLink("panda_leftfinger")->body, 7);
  EXPECT_FALSE(panda->FindLink("no_such_link").has_value());
  const auto planar = PaperPlanar3R();
  EXPECT_THAT(planar->body_names(), ::testing::ElementsAre("base", "link1", "link2", "link3"));
  EXPECT_EQ(planar->FindLink("link2")->body, 2);
  EXPECT_FALSE(planar->FindLink("link4").has_value());
}

TEST(CollisionModel, SphereCentresMatchKdl) {
  std::mt19937_64 rng = SeededRng(201);
  for (const char* name : kArms) {
    const auto arm = Arm(name);
    const std::string urdf(BuiltinSpatialArmUrdf(name));
    Scene scene;
    const auto checker = Checker(arm, scene);
    ASSERT_NE(checker, nullptr);
    CollisionWorkspace ws;
    std::map<std::string, KDL::Chain> chains;
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = RandomConfiguration(rng, *arm);
      const Eigen::Matrix3Xd centers = checker->SphereCenters(q, &ws);
      for (size_t s = 0; s < checker->spheres().size(); ++s) {
        const std::string& link = checker->spheres()[s].link;
        // The sphere's centre in its link frame (the shipped set, same order within a link).
        Eigen::Vector3d in_link = Eigen::Vector3d::Zero();
        int seen = 0;
        for (size_t t = 0; t <= s; ++t) seen += checker->spheres()[t].link == link;
        for (const CollisionSphere& c : arm->collision_spheres()) {
          if (c.link == link && --seen == 0) in_link = c.center;
        }
        if (!chains.count(link)) chains[link] = KdlChain(urdf, arm->base_link(), link, false);
        const KDL::Chain& chain = chains[link];
        KDL::ChainFkSolverPos_recursive fk(chain);
        KDL::JntArray qk(chain.getNrOfJoints());
        for (unsigned j = 0; j < chain.getNrOfJoints(); ++j) qk(j) = q[j];
        KDL::Frame f;
        ASSERT_GE(fk.JntToCart(qk, f), 0);
        const KDL::Vector p = f * KDL::Vector(in_link.x(), in_link.y(), in_link.z());
        EXPECT_LT((centers.col(s) - Eigen::Vector3d(p.x(), p.y(), p.z())).norm(), 1e-12)
            << name << " sphere " << s << " on " << link;
      }
    }
  }
}

// ∂d/∂q of every proximity pair against central differences of the same pair's distance.
void ExpectExactGradients(RobotPtr robot, const Scene& scene, std::mt19937_64& rng,
                          const std::function<Eigen::VectorXd()>& sample, int* compared) {
  const auto checker = Checker(robot, scene);
  ASSERT_NE(checker, nullptr);
  CollisionWorkspace ws;
  ProximityResult at, plus, minus;
  const double h = 1e-6;
  const auto find = [](const ProximityResult& r, const ProximityPair& p) {
    for (size_t k = 0; k < r.pairs.size(); ++k) {
      const ProximityPair& o = r.pairs[k];
      if (o.sphere == p.sphere && o.obstacle == p.obstacle && o.other_sphere == p.other_sphere) {
        return o.distance;
      }
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  (void)rng;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = sample();
    checker->Proximity(q, 0.3, &ws, &at);
    for (int j = 0; j < robot->dof(); ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      checker->Proximity(qp, 0.5, &ws, &plus);
      checker->Proximity(qm, 0.5, &ws, &minus);
      for (size_t k = 0; k < at.pairs.size(); ++k) {
        const double dp = find(plus, at.pairs[k]), dm = find(minus, at.pairs[k]);
        ASSERT_FALSE(std::isnan(dp) || std::isnan(dm));
        const double fwd = (dp - at.pairs[k].distance) / h, bwd = (at.pairs[k].distance - dm) / h;
        if (std::abs(fwd - bwd) > 1e-4) continue;  // a kink of the distance (inside a box)
        EXPECT_NEAR(at.gradient(j, static_cast<Eigen::Index>(k)), (dp - dm) / (2 * h), 1e-7)
            << robot->name() << " pair " << k << " joint " << j;
        ++*compared;
      }
    }
  }
}

Scene MixedScene() {
  Scene scene;
  BoxShape box;
  box.center = Eigen::Vector3d(0.4, 0.1, 0.4);
  box.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  box.half_extents = Eigen::Vector3d(0.1, 0.2, 0.15);
  scene.obstacles.push_back({"box", box});
  scene.obstacles.push_back({"ball", SphereShape{Eigen::Vector3d(-0.3, 0.3, 0.5), 0.15}});
  scene.obstacles.push_back({"pole", CapsuleShape{Eigen::Vector3d(0.2, -0.4, 0.0),
                                                  Eigen::Vector3d(0.3, -0.3, 0.9), 0.05}});
  scene.obstacles.push_back(
      {"floor", HalfSpaceShape{Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0.1, 0, 1)}});
  return scene;
}

TEST(CollisionModel, PairGradientsMatchFiniteDifferencesOnSpatialArms) {
  std::mt19937_64 rng = SeededRng(202);
  for (const char* name : kArms) {
    const auto arm = Arm(name);
    int compared = 0;
    ExpectExactGradients(
        arm, MixedScene(), rng, [&] { return RandomConfiguration(rng, *arm); }, &compared);
    std::cout << "[ compared ] " << name << ": " << compared << " pair derivatives" << std::endl;
    EXPECT_GT(compared, 200) << name;
  }
}

TEST(CollisionModel, PairGradientsMatchFiniteDifferencesOnPlanarArms) {
  std::mt19937_64 rng = SeededRng(203);
  for (const auto& arm : {PaperPlanar2R(), PaperPlanar3R()}) {
    Scene scene;
    scene.obstacles.push_back({"disc", SphereShape{Eigen::Vector3d(1.0, 0.8, 0.0), 0.3}});
    scene.obstacles.push_back(
        {"wall", BoxShape{Eigen::Vector3d(-1.2, 0, 0), Eigen::Quaterniond::Identity(),
                          Eigen::Vector3d(0.2, 1.0, 0.5)}});
    scene.robot_geometry.planar_link_radii.assign(arm->dof(), 0.1);
    int compared = 0;
    ExpectExactGradients(
        arm, scene, rng, [&] { return testing::RandomVector(rng, arm->dof(), -3.0, 3.0); },
        &compared);
    std::cout << "[ compared ] " << arm->name() << ": " << compared << " pair derivatives"
              << std::endl;
    EXPECT_GT(compared, 50) << arm->name();
  }
}

bool Rigid(const CollisionChecker& c, size_t s, size_t t) {
  const auto& r = c.rigid_sphere_pairs();
  return std::find(r.begin(), r.end(), std::make_pair(static_cast<int>(s), static_cast<int>(t))) !=
         r.end();
}

// Brute force over every checked pair, without the broad phase.
Contact BruteForce(const CollisionChecker& c, const Eigen::VectorXd& q, CollisionWorkspace* ws) {
  const Eigen::Matrix3Xd centers = c.SphereCenters(q, ws);
  Contact best;
  Eigen::Vector3d n;
  const auto& sp = c.spheres();
  for (size_t s = 0; s < sp.size(); ++s) {
    for (size_t o = 0; o < c.obstacles().size(); ++o) {
      const double d =
          SphereObstacleDistance(centers.col(s), sp[s].radius, c.obstacle_geometry()[o], &n);
      bool excluded = false;
      if (d < best.distance && !excluded) {
        best.distance = d;
        best.sphere = static_cast<int>(s);
        best.obstacle = static_cast<int>(o);
        best.other_sphere = -1;
      }
    }
  }
  for (const auto& [a, b] : c.checked_body_pairs()) {
    for (size_t s = 0; s < sp.size(); ++s) {
      for (size_t t = 0; t < sp.size(); ++t) {
        if (sp[s].body != a || sp[t].body != b || Rigid(c, s, t)) continue;
        const double d =
            SphereSphereDistance(centers.col(s), sp[s].radius, centers.col(t), sp[t].radius, &n);
        if (d < best.distance) {
          best.distance = d;
          best.sphere = static_cast<int>(s);
          best.obstacle = -1;
          best.other_sphere = static_cast<int>(t);
        }
      }
    }
  }
  return best;
}

TEST(CollisionModel, BroadPhaseGivesTheBruteForceMinimum) {
  std::mt19937_64 rng = SeededRng(204);
  for (const char* name : kArms) {
    const auto arm = Arm(name);
    const auto checker = Checker(arm, MixedScene());
    ASSERT_NE(checker, nullptr);
    CollisionWorkspace ws;
    for (int trial = 0; trial < 300; ++trial) {
      const Eigen::VectorXd q = RandomConfiguration(rng, *arm);
      const Contact fast = checker->Clearance(q, &ws);
      const Contact slow = BruteForce(*checker, q, &ws);
      ASSERT_EQ(fast.distance, slow.distance) << name << " trial " << trial;
      EXPECT_EQ(fast.sphere, slow.sphere);
      EXPECT_EQ(fast.obstacle, slow.obstacle);
      // The points are the sphere's and the other solid's, d apart (signed).
      const double gap = (fast.point - fast.other_point).norm();
      EXPECT_NEAR(gap, std::abs(fast.distance), 1e-12);
    }
  }
}

TEST(CollisionModel, ProximityListsExactlyThePairsBelowTheThreshold) {
  std::mt19937_64 rng = SeededRng(205);
  const auto arm = Arm("panda");
  const auto checker = Checker(arm, MixedScene());
  CollisionWorkspace ws;
  ProximityResult out;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(rng, *arm);
    checker->Proximity(q, 0.05, &ws, &out);
    const Eigen::Matrix3Xd centers = checker->SphereCenters(q, &ws);
    size_t expected = 0;
    Eigen::Vector3d n;
    const auto& sp = checker->spheres();
    for (size_t s = 0; s < sp.size(); ++s) {
      for (size_t o = 0; o < checker->obstacles().size(); ++o) {
        expected += SphereObstacleDistance(centers.col(s), sp[s].radius,
                                           checker->obstacle_geometry()[o], &n) < 0.05;
      }
    }
    for (const auto& [a, b] : checker->checked_body_pairs()) {
      for (size_t s = 0; s < sp.size(); ++s) {
        for (size_t t = 0; t < sp.size(); ++t) {
          if (sp[s].body == a && sp[t].body == b && !Rigid(*checker, s, t)) {
            expected += SphereSphereDistance(centers.col(s), sp[s].radius, centers.col(t),
                                             sp[t].radius, &n) < 0.05;
          }
        }
      }
    }
    EXPECT_EQ(out.pairs.size(), expected) << trial;
  }
}

// ---------------------------------------------------------------------------------------------
// Self-collision.

TEST(SelfCollision, ShippedAllowedPairsAreTheSeededDerivation) {
  for (const char* name : kArms) {
    const auto arm = Arm(name);
    std::vector<BodyPairOverlap> report;
    const StatusOr<std::vector<std::pair<int, int>>> derived =
        DeriveAllowedBodyPairs(*arm, BuiltinCollisionSpheres(name), {}, &report);
    ASSERT_THAT(derived, IsOk());
    EXPECT_EQ(*derived, arm->allowed_body_pairs()) << name;
    for (const BodyPairOverlap& p : report) {
      std::cout << "[ pair     ] " << name << " " << arm->body_names()[p.a] << " - "
                << arm->body_names()[p.b] << ": overlapping in " << p.overlapping
                << " of 10000 samples" << (p.at_zero ? ", at q = 0" : "") << std::endl;
    }
  }
}

TEST(SelfCollision, PandaLink5AndHandStayCheckedAndCollideAtZero) {
  // panda_link5 and panda_hand (body panda_link7) overlap at q = 0 but not at every sample, so
  // neither MoveIt rule allows them: they stay checked, and q = 0 is in self-collision.
  const auto panda = Arm("panda");
  const std::pair<int, int> pair(5, 7);
  EXPECT_FALSE(std::binary_search(panda->allowed_body_pairs().begin(),
                                  panda->allowed_body_pairs().end(), pair));
  const auto checker = Checker(panda, Scene{});
  CollisionWorkspace ws;
  const Status s = checker->CheckConfiguration(Eigen::VectorXd::Zero(7), "q0", &ws);
  EXPECT_THAT(s, IsErrorWithField(StatusCode::kFailedPrecondition, "q0"));
  EXPECT_THAT(s.message(), HasSubstr("panda_link5"));
  std::cout << "[ message  ] " << s.ToString() << std::endl;
  // The Panda's usual ready pose is free of it.
  const Eigen::VectorXd ready = testing::Vec({0, -0.785, 0, -2.356, 0, 1.571, 0.785});
  EXPECT_THAT(checker->CheckConfiguration(ready, "q0", &ws), IsOk());
}

TEST(SelfCollision, RigidSpherePairsAreLeftOut) {
  // Two of the Panda's link5–link7 sphere pairs are 2.9 and 7.5 mm apart at every q (their
  // centres on joint 6's and joint 7's axes): with a margin of 1 cm they would rule out every
  // configuration. Every pair found rigid keeps its distance over random configurations.
  std::mt19937_64 rng = SeededRng(208);
  for (const char* name : kArms) {
    const auto arm = Arm(name);
    const auto checker = Checker(arm, Scene{});
    CollisionWorkspace ws;
    const auto& sp = checker->spheres();
    double closest = 1e9;
    for (const auto& [s, t] : checker->rigid_sphere_pairs()) {
      double lo = 1e9, hi = -1e9;
      for (int k = 0; k < 100; ++k) {
        const Eigen::Matrix3Xd c = checker->SphereCenters(RandomConfiguration(rng, *arm), &ws);
        const double d = (c.col(s) - c.col(t)).norm() - sp[s].radius - sp[t].radius;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      EXPECT_LT(hi - lo, 1e-12) << name << " " << s << " " << t;
      closest = std::min(closest, lo);
      std::cout << "[ rigid    ] " << name << " spheres " << s << " (" << sp[s].link << ") and "
                << t << " (" << sp[t].link << "): " << lo << " m apart" << std::endl;
    }
    if (std::string(name) == "panda") {
      EXPECT_NEAR(closest, 0.00289, 1e-5);
    }
  }
}

TEST(SelfCollision, AdjacentRobotAndRequestPairsAreNotChecked) {
  const auto panda = Arm("panda");
  Scene scene;
  scene.allowed.push_back({"panda_link5", "", "panda_hand"});
  const auto checker = Checker(panda, scene);
  for (const auto& [a, b] : checker->checked_body_pairs()) {
    EXPECT_GT(b, a + 1);
    EXPECT_FALSE(a == 5 && b == 7);
  }
  const auto& allowed = checker->allowed_body_pairs();
  EXPECT_TRUE(std::binary_search(allowed.begin(), allowed.end(), std::make_pair(5, 7)));
  EXPECT_TRUE(std::binary_search(allowed.begin(), allowed.end(), std::make_pair(0, 1)));
  // 8 bodies: 28 pairs = 7 adjacent + 11 derived + 1 requested + the 9 checked.
  EXPECT_EQ(allowed.size() + checker->checked_body_pairs().size(), 28u);
  CollisionWorkspace ws;
  EXPECT_THAT(checker->CheckConfiguration(Eigen::VectorXd::Zero(7), "q0", &ws), IsOk());
  Scene off;
  off.disable_self_collision = true;
  const auto none = Checker(panda, off);
  EXPECT_TRUE(none->allowed_body_pairs().empty());
  EXPECT_TRUE(none->checked_body_pairs().empty());
  EXPECT_FALSE(none->has_pairs());
  EXPECT_FALSE(none->Clearance(Eigen::VectorXd::Zero(7), &ws).found());
}

// ---------------------------------------------------------------------------------------------
// Geometry sources.

TEST(GeometrySources, Ur5eHasNoModelAndRequestSpheresReplaceTheRobots) {
  const auto ur5e = Arm("ur5e");
  const StatusOr<std::shared_ptr<const CollisionChecker>> none =
      CollisionChecker::Create(ur5e, Scene{});
  EXPECT_THAT(none, IsErrorWithField(StatusCode::kFailedPrecondition, "scene.robot_geometry"));
  EXPECT_THAT(none.status().message(),
              HasSubstr("ur5e has no collision model; send one in the request"));
  Scene scene;
  scene.robot_geometry.spheres = {{"wrist_3_link", Eigen::Vector3d(0, 0, 0.05), 0.05},
                                  {"no_such_link", Eigen::Vector3d::Zero(), 0.1}};
  EXPECT_THAT(
      CollisionChecker::Create(ur5e, scene),
      IsErrorWithField(StatusCode::kInvalidArgument, "scene.robot_geometry.spheres[1].link"));
  scene.robot_geometry.spheres.pop_back();
  const auto one = Checker(ur5e, scene);
  ASSERT_NE(one, nullptr);
  EXPECT_EQ(one->spheres().size(), 1u);
  EXPECT_EQ(one->spheres()[0].body, 6);
  // On a built-in arm with its own model, the request's spheres replace it.
  Scene hand;
  hand.robot_geometry.spheres = {{"panda_hand", Eigen::Vector3d::Zero(), 0.1}};
  const auto panda = Checker(Arm("panda"), hand);
  ASSERT_NE(panda, nullptr);
  EXPECT_EQ(panda->spheres().size(), 1u);
}

TEST(GeometrySources, PlanarLinkRadiiCoverTheLinkCapsules) {
  const auto arm = PaperPlanar2R();
  Scene scene;
  scene.robot_geometry.planar_link_radii = {0.1, 0.0};
  const auto checker = Checker(arm, scene);
  ASSERT_NE(checker, nullptr);
  // Link 1 (length 1, r 0.1): ceil(2/0.1) + 1 = 21 spheres; link 2 none.
  ASSERT_EQ(checker->spheres().size(), 21u);
  std::mt19937_64 rng = SeededRng(206);
  CollisionWorkspace ws;
  const Eigen::VectorXd q = testing::Vec({0.7, -1.2});
  const Eigen::Matrix3Xd c = checker->SphereCenters(q, &ws);
  // Points within 0.968 r of the link segment are inside some sphere; the spheres reach no
  // farther than r from it.
  const Eigen::Vector3d a = Eigen::Vector3d::Zero(), b(std::cos(0.7), std::sin(0.7), 0.0);
  std::uniform_real_distribution<double> u(0.0, 1.0), ang(-3.2, 3.2);
  for (int i = 0; i < 20000; ++i) {
    const double t = u(rng), rho = 0.968 * 0.1 * std::sqrt(u(rng)), phi = ang(rng);
    const Eigen::Vector3d axis = b - a;
    const Eigen::Vector3d n1 = Eigen::Vector3d(-axis.y(), axis.x(), 0.0),
                          n2 = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d p = a + t * axis + rho * (std::cos(phi) * n1 + std::sin(phi) * n2);
    double inside = 1e9;
    for (int s = 0; s < c.cols(); ++s) inside = std::min(inside, (p - c.col(s)).norm() - 0.1);
    ASSERT_LE(inside, 1e-12) << "point " << p.transpose() << " not covered";
  }
  // Bad radii.
  Scene bad;
  bad.robot_geometry.planar_link_radii = {0.1};
  EXPECT_THAT(
      CollisionChecker::Create(arm, bad),
      IsErrorWithField(StatusCode::kInvalidArgument, "scene.robot_geometry.planar_link_radii"));
  bad.robot_geometry.planar_link_radii = {1e-7, 0.1};
  EXPECT_THAT(CollisionChecker::Create(arm, bad),
              IsErrorWithField(StatusCode::kInvalidArgument, "scene.robot_geometry"));
  bad.robot_geometry.planar_link_radii = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  EXPECT_THAT(
      CollisionChecker::Create(Arm("panda"), bad),
      IsErrorWithField(StatusCode::kInvalidArgument, "scene.robot_geometry.planar_link_radii"));
}

const char kCollisionUrdf[] = R"(<robot name="c">
  <link name="base"><collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.08"/></geometry></collision></link>
  <link name="l1">
    <collision><origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.5"/></geometry></collision>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="tip"><collision><geometry><mesh filename="tip.stl"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="jt" type="fixed"><parent link="l1"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
</robot>)";

TEST(GeometrySources, UrdfSpheresAndCylindersAreReadBoxesAndMeshesNoted) {
  UrdfOptions o;
  o.end_effector_link = "tip";
  const StatusOr<std::shared_ptr<const SpatialArm>> arm = SpatialArm::FromUrdf(kCollisionUrdf, o);
  ASSERT_THAT(arm, IsOk());
  const std::vector<CollisionSphere>& s = (*arm)->collision_spheres();
  // The sphere, and the cylinder (r 0.04, L 0.5 along the link's x axis) as m = ceil(L/r) + 1 =
  // 14 spheres of radius √(r² + h²/4), h = L/13.
  ASSERT_EQ(s.size(), 15u);
  EXPECT_EQ(s[0].link, "base");
  EXPECT_EQ(s[0].center, Eigen::Vector3d(0, 0, 0.05));
  EXPECT_EQ(s[0].radius, 0.08);
  const double h = 0.5 / 13, rho = std::sqrt(0.04 * 0.04 + h * h / 4);
  for (int k = 0; k < 14; ++k) {
    EXPECT_EQ(s[1 + k].link, "l1");
    EXPECT_NEAR(s[1 + k].center.x(), h * k, 1e-12);
    EXPECT_NEAR(s[1 + k].center.y(), 0.0, 1e-12);
    EXPECT_NEAR(s[1 + k].center.z(), 0.0, 1e-12);
    EXPECT_NEAR(s[1 + k].radius, rho, 1e-15);
  }
  // The covering: random points of the cylinder are inside the union.
  std::mt19937_64 rng = SeededRng(207);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double x = 0.5 * u(rng), rad = 0.04 * std::sqrt(u(rng)), phi = 6.283185307 * u(rng);
    const Eigen::Vector3d p(x, rad * std::cos(phi), rad * std::sin(phi));
    double inside = 1e9;
    for (int k = 1; k < 15; ++k) inside = std::min(inside, (p - s[k].center).norm() - s[k].radius);
    ASSERT_LE(inside, 1e-12);
  }
  EXPECT_THAT((*arm)->collision_note(), HasSubstr("1 box, 1 mesh"));
  EXPECT_THAT((*arm)->collision_note(), HasSubstr("'l1', 'tip'"));
  // Only boxes: no model, and the error quotes the note.
  const std::string boxes_only = R"(<robot name="b">
  <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="tip"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>)";
  const StatusOr<std::shared_ptr<const SpatialArm>> bare = SpatialArm::FromUrdf(boxes_only, o);
  ASSERT_THAT(bare, IsOk());
  const auto c = CollisionChecker::Create(*bare, Scene{});
  EXPECT_THAT(c, IsErrorWithField(StatusCode::kFailedPrecondition, "scene.robot_geometry"));
  EXPECT_THAT(c.status().message(), HasSubstr("ignored 2 <collision>"));
}

}  // namespace
}  // namespace geodesic
