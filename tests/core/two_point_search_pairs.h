#pragma once
// The seeded random pairs of the two-point search tests (test_two_point_search.cc) and of the
// generator of their stored reference (tests/core/data/two_point_reference.inc): 40 pairs per
// metric on the paper's arms, joints periodic.
//   - "kinetic2r": planar 2R, kinetic-energy metric; q0, q1 uniform in [-π, π]².
//   - "combined3r": planar 3R, c·G + d·M with c = d = 1; q0, q1 uniform in [-π, π]³.
//   - "arclength2r": planar 2R, arc-length metric, pairs whose straight end-effector segment can
//     be followed by the arm without meeting a singularity (same elbow sign, elbow angle in
//     [0.3, π - 0.3], the segment at least 0.3 m from the base and within 1.9 m): the geodesic is
//     that segment and its length |p1 - p0| is the truth.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"

namespace geodesic::testing {

struct SearchPair {
  Eigen::VectorXd q0, q1;
};

struct SearchCase {
  std::string name;
  MetricPtr metric;
  std::uint64_t seed;
  std::vector<SearchPair> pairs;
};

inline constexpr int kSearchPairs = 40;

// Distance from the origin to the segment a-b.
inline double SegmentDistanceToOrigin(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = std::clamp(-a.dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d).norm();
}

inline Eigen::Vector2d Tip2R(const Eigen::VectorXd& q) {
  return {std::cos(q[0]) + std::cos(q[0] + q[1]), std::sin(q[0]) + std::sin(q[0] + q[1])};
}

inline SearchCase MakeSearchCase(const std::string& name) {
  constexpr double pi = std::numbers::pi;
  SearchCase c;
  c.name = name;
  int n = 2;
  if (name == "kinetic2r") {
    c.metric = *MakeRobotMetric(PaperPlanar2R(), MetricSpec::Kinetic());
    c.seed = 20261214;
  } else if (name == "combined3r") {
    c.metric = *MakeRobotMetric(PaperPlanar3R(), MetricSpec::Combined(1.0, 1.0));
    c.seed = 20261215;
    n = 3;
  } else {
    c.metric = *MakeRobotMetric(PaperPlanar2R(), MetricSpec::ArcLength());
    c.seed = 20261216;
  }
  std::mt19937_64 rng(c.seed);
  std::uniform_real_distribution<double> angle(-pi, pi);
  while (static_cast<int>(c.pairs.size()) < kSearchPairs) {
    SearchPair p{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int i = 0; i < n; ++i) p.q0[i] = angle(rng);
    for (int i = 0; i < n; ++i) p.q1[i] = angle(rng);
    if (name == "arclength2r") {
      const auto elbow_ok = [&](double q) { return std::abs(q) >= 0.3 && std::abs(q) <= pi - 0.3; };
      if (!elbow_ok(p.q0[1]) || !elbow_ok(p.q1[1]) || (p.q0[1] > 0) != (p.q1[1] > 0)) continue;
      const Eigen::Vector2d a = Tip2R(p.q0), b = Tip2R(p.q1);
      if (SegmentDistanceToOrigin(a, b) < 0.3 || a.norm() > 1.9 || b.norm() > 1.9) continue;
    }
    c.pairs.push_back(std::move(p));
  }
  return c;
}

}  // namespace geodesic::testing
