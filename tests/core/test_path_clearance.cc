// The dense path check and the first contact against a brute-force sweep with FCL: every sphere
// against every obstacle (fcl::distance, or fcl::Halfspace::signedDistance for the table) and
// every checked self-collision pair, at steps in s so small that no sphere and not the end
// effector moves more than 0.1 mm between them, on paths of the Panda through the example shelf
// scene.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <fcl/fcl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/collision_test_util.h"
#include "core/scene_json.h"
#include "core/test_util.h"
#include "geodesic/collision.h"
#include "geodesic/geodesic_path.h"
#include "geodesic/path_clearance.h"
#include "geodesic/planar_arm.h"
#include "geodesic/spatial_arm.h"

namespace geodesic {
namespace {

using testing::IsErrorWithField;
using testing::IsOk;
using testing::RandomInLimits;
using testing::SeededRng;

// FCL's objects for the scene's obstacles (half-spaces: their plane, for signedDistance).
struct FclScene {
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> shapes;
  std::vector<fcl::Transform3d> poses;
  std::vector<Eigen::Vector3d> bound_center;
  std::vector<double> bound_radius;        // +inf: half-space
  std::vector<Eigen::Vector3d> aabb_half;  // the box's axis-aligned bounding box, world
};

FclScene MakeFclScene(const Scene& scene) {
  FclScene f;
  for (const Obstacle& o : scene.obstacles) {
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    if (const auto* b = std::get_if<BoxShape>(&o.shape)) {
      const Eigen::Vector3d size = 2.0 * b->half_extents;
      f.shapes.push_back(std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()));
      pose.translation() = b->center;
      pose.linear() = b->orientation.normalized().toRotationMatrix();
      f.bound_center.push_back(b->center);
      f.bound_radius.push_back(b->half_extents.norm());
      f.aabb_half.push_back(pose.linear().cwiseAbs() * b->half_extents);
    } else if (const auto* h = std::get_if<HalfSpaceShape>(&o.shape)) {
      const Eigen::Vector3d n = h->normal.normalized();
      f.shapes.push_back(std::make_shared<fcl::Halfspaced>(n, n.dot(h->point)));
      f.bound_center.push_back(h->point);
      f.bound_radius.push_back(std::numeric_limits<double>::infinity());
      f.aabb_half.push_back(Eigen::Vector3d::Zero());
    } else {
      ADD_FAILURE() << "the sweep handles boxes and half-spaces";
    }
    f.poses.push_back(pose);
  }
  return f;
}

// The sphere pairs of the checked body pairs, less the rigid ones (once per checker).
const std::vector<std::pair<int, int>>& SelfPairs(const CollisionChecker& c) {
  static const CollisionChecker* cached = nullptr;
  static std::vector<std::pair<int, int>> pairs;
  if (cached == &c) return pairs;
  pairs.clear();
  const auto& sp = c.spheres();
  const auto& rigid = c.rigid_sphere_pairs();
  for (const auto& [a, b] : c.checked_body_pairs()) {
    for (int s = 0; s < static_cast<int>(sp.size()); ++s) {
      for (int t = 0; t < static_cast<int>(sp.size()); ++t) {
        if (sp[s].body == a && sp[t].body == b &&
            std::find(rigid.begin(), rigid.end(), std::make_pair(s, t)) == rigid.end()) {
          pairs.emplace_back(s, t);
        }
      }
    }
  }
  cached = &c;
  return pairs;
}

// The clearance at q by FCL (obstacles) and plain sphere arithmetic (self pairs), over the pairs
// the checker checks. Pairs farther than `cutoff` from the obstacle's bounding box are skipped
// (the sweep's minimum is below it on every path here).
double FclClearance(const CollisionChecker& c, const FclScene& f, const Eigen::VectorXd& q,
                    CollisionWorkspace* ws, double cutoff) {
  const Eigen::Matrix3Xd centers = c.SphereCenters(q, ws);
  const auto& sp = c.spheres();
  double best = std::numeric_limits<double>::infinity();
  fcl::DistanceRequestd request;
  request.enable_signed_distance = true;
  request.gjk_solver_type = fcl::GST_INDEP;
  for (size_t s = 0; s < sp.size(); ++s) {
    const Eigen::Vector3d center = centers.col(static_cast<Eigen::Index>(s));
    for (size_t o = 0; o < f.shapes.size(); ++o) {
      if (std::isinf(f.bound_radius[o])) {
        const auto& half = static_cast<const fcl::Halfspaced&>(*f.shapes[o]);
        // The example scene's allowed contact: the base on the table.
        if (sp[s].link == "panda_link0") continue;
        best = std::min(best, half.signedDistance(center) - sp[s].radius);
        continue;
      }
      // Skip pairs whose distance to the box's bounding box already exceeds the cutoff.
      const Eigen::Vector3d out =
          ((center - f.bound_center[o]).cwiseAbs() - f.aabb_half[o]).cwiseMax(0.0);
      if (out.norm() - sp[s].radius > cutoff) continue;
      fcl::CollisionObjectd a(std::make_shared<fcl::Sphered>(sp[s].radius),
                              fcl::Transform3d(Eigen::Translation3d(center)));
      fcl::CollisionObjectd b(f.shapes[o], f.poses[o]);
      fcl::DistanceResultd result;
      fcl::distance(&a, &b, request, result);
      best = std::min(best, result.min_distance);
    }
  }
  for (const auto& [i, j] : SelfPairs(c)) {
    best = std::min(best, (centers.col(i) - centers.col(j)).norm() - sp[i].radius - sp[j].radius);
  }
  return best;
}

// The sweep: s steps small enough that the end effector and every sphere move <= 0.1 mm between
// samples (measured on a pre-grid, halved until it holds). Returns the minimum and its s.
struct Sweep {
  double min = std::numeric_limits<double>::infinity();
  double s = 0.0;
  std::vector<double> ss, d;
};

Sweep FclSweep(const CollisionChecker& c, const FclScene& f, const GeometricPath& path,
               CollisionWorkspace* ws) {
  Sweep out;
  const int n = path.dim();
  Eigen::VectorXd q(n), prev(n);
  int steps = 1000;
  // Refine the uniform grid until no sphere (nor the end effector) moves more than 0.1 mm: the
  // first pass measures the largest motion per step, the next ones check the grid it suggests.
  for (;;) {
    double worst = 0.0;
    path.Evaluate(0.0, &prev, nullptr, nullptr);
    Eigen::Matrix3Xd before = c.SphereCenters(prev, ws);
    Eigen::Vector3d ee_before = c.robot().EndEffectorPosition(prev);
    for (int k = 1; k <= steps; ++k) {
      path.Evaluate(static_cast<double>(k) / steps, &q, nullptr, nullptr);
      const Eigen::Matrix3Xd now = c.SphereCenters(q, ws);
      const Eigen::Vector3d ee = c.robot().EndEffectorPosition(q);
      worst = std::max(worst, (now - before).colwise().norm().maxCoeff());
      worst = std::max(worst, (ee - ee_before).norm());
      before = now;
      ee_before = ee;
    }
    if (worst <= 1e-4) break;
    steps = std::max(steps + 1, static_cast<int>(std::ceil(steps * worst / 0.9e-4)));
  }
  for (int k = 0; k <= steps; ++k) {
    const double s = static_cast<double>(k) / steps;
    path.Evaluate(s, &q, nullptr, nullptr);
    const double d = FclClearance(c, f, q, ws, 0.05);
    out.ss.push_back(s);
    out.d.push_back(d);
    if (d < out.min) {
      out.min = d;
      out.s = s;
    }
  }
  return out;
}

GeometricPathPtr Line(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int nodes,
                      std::vector<double>* knots) {
  std::vector<Eigen::VectorXd> q;
  knots->clear();
  for (int k = 0; k <= nodes; ++k) {
    const double t = static_cast<double>(k) / nodes;
    // A gentle bow, so that q'' is not zero (the bound's acceleration term matters).
    Eigen::VectorXd bow = Eigen::VectorXd::Constant(a.size(), 0.15 * std::sin(M_PI * t));
    q.push_back(a + t * (b - a) + bow);
    knots->push_back(t);
  }
  return *MakeNodePath(q);
}

struct Fixture {
  std::shared_ptr<const SpatialArm> panda = *BuiltinSpatialArm("panda");
  Scene scene = testing::PandaShelfScene();
  std::shared_ptr<const CollisionChecker> checker = *CollisionChecker::Create(panda, scene);
  FclScene fcl = MakeFclScene(scene);
  CollisionWorkspace ws;

  // Short paths (about 0.25 rad per joint, 0.12 for the free ones) between configurations 3 cm
  // clear; `blocked` selects ones that come 1 cm into an obstacle on the way, else ones at least 2
  // cm clear everywhere (judged at 49 points by the checker: the sweep then measures them).
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> Pairs(std::mt19937_64& rng, bool blocked,
                                                                 int count) {
    std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> out;
    std::normal_distribution<double> step(0.0, blocked ? 0.25 : 0.12);
    for (int tries = 0; tries < 20000 && static_cast<int>(out.size()) < count; ++tries) {
      const Eigen::VectorXd a = RandomInLimits(rng, *panda);
      Eigen::VectorXd b = a;
      for (int j = 0; j < 7; ++j) {
        b[j] = std::clamp(a[j] + step(rng), panda->joints()[j].lower + 0.2,
                          panda->joints()[j].upper - 0.2);
      }
      if (checker->Clearance(a, &ws).distance < 0.03 ||
          checker->Clearance(b, &ws).distance < 0.03) {
        continue;
      }
      double lowest = 1e9;
      for (int k = 1; k < 50; ++k) {
        const Eigen::VectorXd q = a + (b - a) * (k / 50.0) +
                                  Eigen::VectorXd::Constant(7, 0.15 * std::sin(M_PI * k / 50.0));
        lowest = std::min(lowest, checker->Clearance(q, &ws).distance);
      }
      if (blocked ? lowest < -0.01 : lowest > 0.02) out.emplace_back(a, b);
    }
    return out;
  }
};

TEST(PathClearance, MatchesTheFclSweepAndNeverClaimsAViolatedMargin) {
  std::mt19937_64 rng = SeededRng(401);
  Fixture f;
  int violated = 0, proven = 0;
  for (const bool blocked : {true, false}) {
    for (const auto& [a, b] : f.Pairs(rng, blocked, 1)) {
      std::vector<double> knots;
      const GeometricPathPtr path = Line(a, b, 8, &knots);
      PathClearanceOptions options;
      options.knots = knots;
      const StatusOr<PathClearance> r = CheckPathClearance(*f.checker, *path, options, &f.ws);
      ASSERT_THAT(r, IsOk());
      const Sweep sweep = FclSweep(*f.checker, f.fcl, *path, &f.ws);
      std::cout << "[ path     ] " << (blocked ? "blocked" : "free") << ": dense min "
                << r->min_distance << " at s " << r->s << " (" << r->configurations_checked
                << " configurations, max delta " << r->max_sphere_step << " m, margin "
                << (r->margin_holds ? "holds" : "not proven") << "); FCL sweep min " << sweep.min
                << " at s " << sweep.s << " (" << sweep.ss.size() << " samples)" << std::endl;
      // Our minimum is at a configuration on the path, and no pair comes closer than d − δ
      // anywhere: the sweep's minimum is at least ours − δ.
      EXPECT_LE(r->min_distance, sweep.min + r->max_sphere_step + 1e-9);
      // And the sweep samples every pair within 0.1 mm of motion (0.2 mm for two spheres).
      EXPECT_GE(r->min_distance, sweep.min - 2e-4);
      EXPECT_LE(r->max_sphere_step, 1e-3 + 1e-12);
      if (sweep.min < r->margin) {
        EXPECT_FALSE(r->margin_holds);
        ++violated;
      }
      if (r->margin_holds) {
        EXPECT_GE(sweep.min, r->margin);
        ++proven;
      }
      // The same path with the margin just above what the sweep found: never claimed.
      options.margin = sweep.min + 1e-3;
      const StatusOr<PathClearance> tight = CheckPathClearance(*f.checker, *path, options, &f.ws);
      ASSERT_THAT(tight, IsOk());
      EXPECT_FALSE(tight->margin_holds);
      // And 1 mm below the minimum: proven (the subdivision needs at most steps where δ < 1 mm).
      options.margin = r->min_distance - 1e-3;
      const StatusOr<PathClearance> below = CheckPathClearance(*f.checker, *path, options, &f.ws);
      ASSERT_THAT(below, IsOk());
      EXPECT_TRUE(below->margin_holds);
      std::cout << "[ margins  ] min + 1 mm: not proven (" << tight->configurations_checked
                << " configurations); min - 1 mm: proven (" << below->configurations_checked << ")"
                << std::endl;
    }
  }
  EXPECT_GT(violated, 0);
  EXPECT_GT(proven, 0);
}

TEST(PathClearance, FirstContactAgreesWithBisectionOnTheFclCheck) {
  std::mt19937_64 rng = SeededRng(402);
  Fixture f;
  const auto pairs = f.Pairs(rng, true, 2);
  ASSERT_FALSE(pairs.empty());
  for (const auto& [a, b] : pairs) {
    std::vector<double> knots;
    const GeometricPathPtr path = Line(a, b, 8, &knots);
    PathClearanceOptions options;
    options.knots = knots;
    const StatusOr<FirstContact> r = FindFirstContact(*f.checker, *path, options, &f.ws);
    ASSERT_THAT(r, IsOk());
    ASSERT_TRUE(r->found);
    EXPECT_LE(r->s - r->s_before, 1e-9);
    // The FCL sweep's first sample below the margin, then bisection on the FCL clearance.
    const Sweep sweep = FclSweep(*f.checker, f.fcl, *path, &f.ws);
    size_t k = 0;
    while (k < sweep.d.size() && sweep.d[k] >= f.scene.margin) ++k;
    ASSERT_LT(k, sweep.d.size());
    ASSERT_GT(k, 0u);
    double lo = sweep.ss[k - 1], hi = sweep.ss[k];
    Eigen::VectorXd q(7);
    while (hi - lo > 1e-10) {
      const double mid = 0.5 * (lo + hi);
      path->Evaluate(mid, &q, nullptr, nullptr);
      (FclClearance(*f.checker, f.fcl, q, &f.ws, 0.05) < f.scene.margin ? hi : lo) = mid;
    }
    std::cout << "[ contact  ] at s " << r->s << " (" << r->configurations_checked
              << " configurations); FCL bisection " << hi << std::endl;
    EXPECT_NEAR(r->s, hi, 2e-9);
    EXPECT_LT(r->contact.distance, f.scene.margin);
  }
}

TEST(PathClearance, EmptyScenesBadPathsAndPlanarArms) {
  Fixture f;
  // Nothing to check: holds, +inf.
  Scene empty;
  empty.disable_self_collision = true;
  const auto none = *CollisionChecker::Create(f.panda, empty);
  std::vector<double> knots;
  const GeometricPathPtr path =
      Line(Eigen::VectorXd::Zero(7), Eigen::VectorXd::Constant(7, 0.3), 4, &knots);
  const StatusOr<PathClearance> r = CheckPathClearance(*none, *path, {}, &f.ws);
  ASSERT_THAT(r, IsOk());
  EXPECT_TRUE(r->margin_holds);
  EXPECT_TRUE(std::isinf(r->min_distance));
  // A path of the wrong dimension.
  const GeometricPathPtr two = Line(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2), 4, &knots);
  EXPECT_THAT(CheckPathClearance(*f.checker, *two, {}, &f.ws),
              IsErrorWithField(StatusCode::kInvalidArgument, "path"));
  // The planar 2R with a disc on its end effector passing a disc obstacle: the dense check's
  // minimum against the closed form min_s |p(s) − c| − R − r over a fine grid.
  const auto arm = PaperPlanar2R();
  Scene disc;
  disc.obstacles.push_back({"disc", SphereShape{Eigen::Vector3d(1.2, 1.0, 0.0), 0.2}});
  disc.robot_geometry.spheres = {{"link2", Eigen::Vector3d(1.0, 0.0, 0.0), 0.05}};
  disc.disable_self_collision = true;
  const auto c = *CollisionChecker::Create(arm, disc);
  const GeometricPathPtr sweep =
      Line(testing::Vec({-0.3, 1.2}), testing::Vec({1.2, 0.6}), 6, &knots);
  PathClearanceOptions options;
  options.knots = knots;
  const StatusOr<PathClearance> p = CheckPathClearance(*c, *sweep, options, &f.ws);
  ASSERT_THAT(p, IsOk());
  double exact = 1e9;
  Eigen::VectorXd q(2);
  for (int k = 0; k <= 200000; ++k) {
    sweep->Evaluate(k / 200000.0, &q, nullptr, nullptr);
    exact =
        std::min(exact, (arm->EndEffectorPosition(q) - Eigen::Vector3d(1.2, 1.0, 0)).norm() - 0.25);
  }
  EXPECT_LE(p->min_distance, exact + p->max_sphere_step + 1e-9);
  EXPECT_GE(p->min_distance, exact - 1e-9);
  EXPECT_EQ(p->margin_holds, exact >= 0.0);
}

}  // namespace
}  // namespace geodesic
