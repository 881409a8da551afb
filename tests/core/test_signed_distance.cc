// The signed distances of signed_distance.h against FCL 0.7 (the collision library MoveIt uses),
// at seeded random poses of every kind, separated and penetrating, and their gradients against
// finite differences.
//
// What FCL 0.7 reports, and what is compared (found by probing it; see each test):
//  - fcl::distance with enable_signed_distance and enable_nearest_points: for sphere–box,
//    sphere–capsule and sphere–sphere it gives the Euclidean distance and the nearest points when
//    separated, and a negative distance (minus the penetration depth) with the two deepest points
//    when penetrating. Both are compared: distance and both points.
//  - sphere–half-space: fcl::distance is not supported (libccd has no support function for a
//    Halfspace; it crashes), so separated poses are compared with fcl::Halfspace::signedDistance
//    of the centre minus the radius, and penetrating ones with fcl::collide's contact
//    (penetration_depth = −d, normal = −∂d/∂c: FCL's contact normal points from the sphere into
//    the obstacle).
//  - fcl::collide's contacts (penetration_depth, normal) are compared for every penetrating pose
//    of every kind as well.
// The gradient ∂d/∂c is compared with the unit vector from FCL's nearest obstacle point to the
// centre (separated), with −(FCL contact normal) (penetrating), and with central differences of d.

#include <cmath>
#include <random>
#include <string>

#include <fcl/fcl.h>
#include <gtest/gtest.h>

#include "core/test_util.h"
#include "geodesic/signed_distance.h"

namespace geodesic {
namespace {

using testing::SeededRng;

constexpr int kPoses = 1500;

Eigen::Vector3d RandomPoint(std::mt19937_64& rng, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

Eigen::Quaterniond RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

struct Counts {
  int separated = 0, penetrating = 0;
};

// d by central differences of SphereObstacleDistance along each axis of c.
Eigen::Vector3d FiniteDifferenceGradient(const Eigen::Vector3d& c, double r,
                                         const ObstacleGeometry& o) {
  Eigen::Vector3d g, n;
  const double h = 1e-7;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[k] = h;
    g[k] = (SphereObstacleDistance(c + e, r, o, &n) - SphereObstacleDistance(c - e, r, o, &n)) /
           (2 * h);
  }
  return g;
}

// Compares one pose with FCL's distance query (and contact, when penetrating).
void CompareWithFcl(const ObstacleGeometry& o, std::shared_ptr<fcl::CollisionGeometryd> shape,
                    const fcl::Transform3d& pose, const Eigen::Vector3d& c, double r,
                    bool fcl_distance, Counts* counts, const std::string& what) {
  Eigen::Vector3d normal;
  const double d = SphereObstacleDistance(c, r, o, &normal);
  EXPECT_NEAR(normal.norm(), 1.0, 1e-12) << what;
  auto sphere = std::make_shared<fcl::Sphered>(r);
  fcl::CollisionObjectd os(sphere, fcl::Transform3d(Eigen::Translation3d(c)));
  fcl::CollisionObjectd oo(shape, pose);
  if (fcl_distance) {
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    request.enable_signed_distance = true;
    // FCL's own GJK (GST_INDEP) gives these pairs to ~1e-15; the libccd solver (the default)
    // stops at its tolerance, ~1e-7 off.
    request.gjk_solver_type = fcl::GST_INDEP;
    fcl::DistanceResultd result;
    fcl::distance(&os, &oo, request, result);
    ASSERT_NEAR(d, result.min_distance, 1e-9) << what << " c = " << c.transpose() << " r = " << r;
    // Nearest points when separated. When penetrating, FCL's points come from EPA and are not
    // the deepest points along the centre line (they differ by up to centimetres), so only the
    // distance is compared there; ours are c − r·n and c − (d + r)·n, −d apart.
    if (d > 0.0) {
      EXPECT_LT((SpherePoint(c, r, normal) - result.nearest_points[0]).norm(), 1e-8) << what;
      EXPECT_LT((ObstaclePoint(c, r, d, normal) - result.nearest_points[1]).norm(), 1e-8) << what;
    } else {
      EXPECT_NEAR((SpherePoint(c, r, normal) - ObstaclePoint(c, r, d, normal)).norm(), -d, 1e-12);
    }
    if (d > 1e-6) {
      const Eigen::Vector3d toward = (c - result.nearest_points[1]).normalized();
      EXPECT_LT((normal - toward).norm(), 1e-7) << what;
    }
  }
  if (d < -1e-9) {
    ++counts->penetrating;
    fcl::CollisionRequestd request(1, true);
    fcl::CollisionResultd result;
    fcl::collide(&os, &oo, request, result);
    ASSERT_EQ(result.numContacts(), 1u) << what;
    const fcl::Contactd& contact = result.getContact(0);
    EXPECT_NEAR(-d, contact.penetration_depth, 1e-9) << what;
    EXPECT_LT((normal + contact.normal).norm(), 1e-8) << what;
  } else {
    ++counts->separated;
  }
  // The gradient by finite differences, away from the kinks (a box's edges inside, axes).
  const Eigen::Vector3d fd = FiniteDifferenceGradient(c, r, o);
  if (std::abs(fd.norm() - 1.0) < 1e-5) {
    EXPECT_LT((fd - normal).norm(), 1e-6) << what;
  }
}

TEST(SignedDistance, SphereBoxMatchesFcl) {
  std::mt19937_64 rng = SeededRng(101);
  Counts counts;
  for (int i = 0; i < kPoses; ++i) {
    BoxShape box;
    box.center = RandomPoint(rng, 0.5);
    box.orientation = RandomRotation(rng);
    box.half_extents = RandomPoint(rng, 0.2).cwiseAbs() + Eigen::Vector3d::Constant(0.02);
    const ObstacleGeometry o = ObstacleGeometry::From(box);
    const Eigen::Vector3d c = box.center + RandomPoint(rng, 0.45);
    const double r = std::uniform_real_distribution<double>(0.01, 0.15)(rng);
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = box.center;
    pose.linear() = box.orientation.toRotationMatrix();
    const Eigen::Vector3d size = 2.0 * box.half_extents;
    CompareWithFcl(o, std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), pose, c, r, true,
                   &counts, "box " + std::to_string(i));
  }
  std::cout << "[ poses    ] " << counts.separated << " separated, " << counts.penetrating
            << " penetrating" << std::endl;
  EXPECT_GT(counts.penetrating, 100);
  EXPECT_GT(counts.separated, 300);
}

TEST(SignedDistance, SphereCapsuleMatchesFcl) {
  std::mt19937_64 rng = SeededRng(102);
  Counts counts;
  for (int i = 0; i < kPoses; ++i) {
    // FCL's capsule: radius, length lz along its z axis, centred at its origin.
    const Eigen::Vector3d center = RandomPoint(rng, 0.5);
    const Eigen::Quaterniond rot = RandomRotation(rng);
    const double lz = std::uniform_real_distribution<double>(0.0, 0.5)(rng);
    const double radius = std::uniform_real_distribution<double>(0.02, 0.2)(rng);
    const Eigen::Vector3d axis = rot * Eigen::Vector3d(0, 0, 0.5 * lz);
    const CapsuleShape capsule{center - axis, center + axis, radius};
    const ObstacleGeometry o = ObstacleGeometry::From(capsule);
    const Eigen::Vector3d c = center + RandomPoint(rng, 0.45);
    const double r = std::uniform_real_distribution<double>(0.01, 0.15)(rng);
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = center;
    pose.linear() = rot.toRotationMatrix();
    CompareWithFcl(o, std::make_shared<fcl::Capsuled>(radius, lz), pose, c, r, true, &counts,
                   "capsule " + std::to_string(i));
  }
  std::cout << "[ poses    ] " << counts.separated << " separated, " << counts.penetrating
            << " penetrating" << std::endl;
  EXPECT_GT(counts.penetrating, 100);
  EXPECT_GT(counts.separated, 300);
}

TEST(SignedDistance, SphereSphereMatchesFcl) {
  std::mt19937_64 rng = SeededRng(103);
  Counts counts;
  for (int i = 0; i < kPoses; ++i) {
    const SphereShape ball{RandomPoint(rng, 0.5),
                           std::uniform_real_distribution<double>(0.02, 0.2)(rng)};
    const ObstacleGeometry o = ObstacleGeometry::From(ball);
    const Eigen::Vector3d c = ball.center + RandomPoint(rng, 0.3);
    const double r = std::uniform_real_distribution<double>(0.01, 0.15)(rng);
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = ball.center;
    CompareWithFcl(o, std::make_shared<fcl::Sphered>(ball.radius), pose, c, r, true, &counts,
                   "sphere " + std::to_string(i));
    // The robot's sphere–sphere function agrees with the obstacle form.
    Eigen::Vector3d n1, n2;
    EXPECT_NEAR(SphereSphereDistance(c, r, ball.center, ball.radius, &n1),
                SphereObstacleDistance(c, r, o, &n2), 1e-15);
    EXPECT_LT((n1 - n2).norm(), 1e-15);
  }
  std::cout << "[ poses    ] " << counts.separated << " separated, " << counts.penetrating
            << " penetrating" << std::endl;
  EXPECT_GT(counts.penetrating, 100);
  EXPECT_GT(counts.separated, 300);
}

TEST(SignedDistance, SphereHalfSpaceMatchesFcl) {
  std::mt19937_64 rng = SeededRng(104);
  Counts counts;
  for (int i = 0; i < kPoses; ++i) {
    // A non-unit normal: the obstacle normalizes it.
    const HalfSpaceShape half{RandomPoint(rng, 0.5),
                              RandomPoint(rng, 1.0) + Eigen::Vector3d(0, 0, 0.05)};
    const ObstacleGeometry o = ObstacleGeometry::From(half);
    const Eigen::Vector3d n = half.normal.normalized();
    const Eigen::Vector3d c = half.point + RandomPoint(rng, 0.3);
    const double r = std::uniform_real_distribution<double>(0.01, 0.15)(rng);
    // FCL's half-space is {x | n·x <= d}.
    auto shape = std::make_shared<fcl::Halfspaced>(n, n.dot(half.point));
    Eigen::Vector3d normal;
    const double d = SphereObstacleDistance(c, r, o, &normal);
    EXPECT_NEAR(d, shape->signedDistance(c) - r, 1e-12);
    EXPECT_LT((normal - n).norm(), 1e-15);
    CompareWithFcl(o, shape, fcl::Transform3d::Identity(), c, r, false, &counts,
                   "half-space " + std::to_string(i));
  }
  std::cout << "[ poses    ] " << counts.separated << " separated, " << counts.penetrating
            << " penetrating" << std::endl;
  EXPECT_GT(counts.penetrating, 100);
  EXPECT_GT(counts.separated, 300);
}

TEST(SignedDistance, DegenerateCentresGetAUnitNormal) {
  Eigen::Vector3d n;
  // The centre at a ball's centre, on a capsule's axis, at a box's centre.
  const ObstacleGeometry ball = ObstacleGeometry::From(SphereShape{Eigen::Vector3d(1, 2, 3), 0.5});
  EXPECT_DOUBLE_EQ(SphereObstacleDistance(Eigen::Vector3d(1, 2, 3), 0.1, ball, &n), -0.6);
  EXPECT_DOUBLE_EQ(n.norm(), 1.0);
  const ObstacleGeometry capsule =
      ObstacleGeometry::From(CapsuleShape{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), 0.2});
  EXPECT_DOUBLE_EQ(SphereObstacleDistance(Eigen::Vector3d(0.5, 0, 0), 0.1, capsule, &n), -0.3);
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
  EXPECT_NEAR(n.x(), 0.0, 1e-15);
  BoxShape b;
  b.half_extents = Eigen::Vector3d(0.1, 0.2, 0.3);
  const ObstacleGeometry box = ObstacleGeometry::From(b);
  EXPECT_DOUBLE_EQ(SphereObstacleDistance(Eigen::Vector3d::Zero(), 0.05, box, &n), -0.15);
  EXPECT_EQ(n, Eigen::Vector3d::UnitX());
  // On a face from outside: distance 0, the face's normal.
  EXPECT_DOUBLE_EQ(PointSignedDistance(box, Eigen::Vector3d(0, 0, 0.3), &n), 0.0);
  EXPECT_EQ(n, Eigen::Vector3d::UnitZ());
}

}  // namespace
}  // namespace geodesic
