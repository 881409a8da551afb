// Time-optimal scaling of real arm geodesics (the Panda's kinetic-energy geodesic, the UR5e's
// pose geodesic) within joint velocity and acceleration limits, checked on a dense resampling in
// time: 50 points inside every grid interval, besides the grid points. The joint rates come
// from the library's samples (q̇ = q'ṡ, q̈ = q''ṡ² + q's̈); they are checked against central
// differences of the sampled positions, which depend only on q(s(t)). The duration is compared
// with the optimum of the problem checked at the grid points only (grid_duration), a lower bound
// up to the first-order grid error.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/test_util.h"
#include "geodesic/geodesic_path.h"
#include "geodesic/robot_metric.h"
#include "geodesic/robots.h"
#include "geodesic/spatial_arm.h"
#include "geodesic/time_optimal.h"

namespace geodesic {
namespace {

using testing::IsOk;
using testing::SeededRng;

struct ArmCase {
  const char* name;
  const char* robot;
  bool pose;  ///< pose metric (rho 0.4), else kinetic energy
  /// Acceleration limits (rad/s²), per joint. The Panda's are libfranka's kMaxJointAcceleration
  /// (franka/rate_limiting.h); the UR5e's are a round figure for the test (Universal Robots
  /// publishes none per joint).
  std::vector<double> acceleration;
  /// Start and initial velocity (per unit s); empty: random inside the joint ranges.
  std::vector<double> q0, v0;
};

std::vector<ArmCase> Cases() {
  return {
      {"panda_kinetic", "panda", false, {15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0}, {}, {}},
      // The start of the UR5e pose-geodesic test in test_spatial_geodesics.cc, away from the
      // UR5e's singularities, with twice its velocity.
      {"ur5e_pose",
       "ur5e",
       true,
       {30.0, 30.0, 30.0, 30.0, 30.0, 30.0},
       {0.3, -1.2, 1.5, -1.0, 1.2, 0.4},
       {0.4, -0.2, 0.3, 0.2, -0.4, 0.6}},
  };
}

class TimeOptimalArm : public ::testing::TestWithParam<int> {};

// Uniform in the middle 60 % of every joint's range (clipped to ±3 rad).
VectorXd RandomInside(std::mt19937_64& rng, const SpatialArm& arm) {
  std::uniform_real_distribution<double> u(0.2, 0.8);
  VectorXd q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const double lo = std::max(arm.limits().lower[i], -3.0);
    const double hi = std::min(arm.limits().upper[i], 3.0);
    q[i] = lo + u(rng) * (hi - lo);
  }
  return q;
}

TEST_P(TimeOptimalArm, DenseResamplingIsWithinTheLimits) {
  const ArmCase c = Cases()[GetParam()];
  SCOPED_TRACE(c.name);
  const auto arm = *BuiltinSpatialArm(c.robot);
  const int n = arm->dof();
  const MetricPtr metric =
      *MakeRobotMetric(arm, c.pose ? MetricSpec::Pose(0.4) : MetricSpec::Kinetic());
  auto rng = SeededRng(20261216);
  VectorXd q0 = RandomInside(rng, *arm);
  VectorXd v0 = testing::RandomVector(rng, n, -1.0, 1.0);
  if (!c.q0.empty()) {
    q0 = Eigen::Map<const VectorXd>(c.q0.data(), n);
    v0 = Eigen::Map<const VectorXd>(c.v0.data(), n);
  }
  const StatusOr<GeometricPathPtr> path = MakeGeodesicPath(*metric, q0, v0);
  ASSERT_THAT(path, IsOk());

  // Velocity limits from the URDF (the built-in arms carry their makers' figures).
  KinematicLimits limits;
  limits.max_velocity.resize(n);
  limits.max_acceleration.resize(n);
  for (int i = 0; i < n; ++i) {
    limits.max_velocity[i] = arm->joints()[i].max_velocity;
    limits.max_acceleration[i] = c.acceleration[i];
  }
  ASSERT_TRUE(limits.max_velocity.allFinite());

  std::cout.precision(12);
  for (int N : {100, 1000}) {
    SCOPED_TRACE("N = " + std::to_string(N));
    TimeOptimalOptions options;
    options.grid_intervals = N;
    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(*path, limits, options);
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TimeOptimalOutcome::kOptimal) << r->message;
    ASSERT_EQ(static_cast<int>(r->time_law.pieces.size()), N);

    // 50 points inside every piece (= grid interval) and its ends.
    constexpr int kInside = 50;
    std::vector<double> times;
    for (int k = 0; k < N; ++k) {
      const double t0 = r->time_law.pieces[k].t0;
      const double t1 = k + 1 < N ? r->time_law.pieces[k + 1].t0 : r->duration;
      for (int j = 0; j <= kInside; ++j) times.push_back(t0 + (t1 - t0) * j / (kInside + 1));
    }
    times.push_back(r->duration);
    const StatusOr<std::vector<TimeOptimalSample>> samples = r->SampleAt(times);
    ASSERT_THAT(samples, IsOk());
    double worst_v = 0.0, worst_a = 0.0;
    for (const TimeOptimalSample& x : *samples) {
      ASSERT_TRUE(x.qd.allFinite() && x.qdd.allFinite());
      for (int i = 0; i < n; ++i) {
        worst_v = std::max(worst_v, std::abs(x.qd[i]) / limits.max_velocity[i]);
        worst_a = std::max(worst_a, std::abs(x.qdd[i]) / limits.max_acceleration[i]);
      }
    }
    EXPECT_LE(worst_v, 1.0 + 1e-9);
    EXPECT_LE(worst_a, 1.0 + 1e-9);
    EXPECT_NEAR(samples->front().sd, 0.0, 1e-12);
    EXPECT_NEAR(samples->back().sd, 0.0, 1e-12);

    // The sampled rates are the time derivatives of the sampled positions: central differences
    // at interior points of a few pieces (away from the jumps of s̈ at piece boundaries).
    double fd_v = 0.0, fd_a = 0.0;
    for (int k = N / 7; k < N; k += N / 7) {
      const double t0 = r->time_law.pieces[k].t0;
      const double t1 = k + 1 < N ? r->time_law.pieces[k + 1].t0 : r->duration;
      // Steps inside the piece: short for the first difference, longer for the second (whose
      // rounding error grows as 1/h²).
      const double t = 0.5 * (t0 + t1), h = 1e-3 * (t1 - t0), h2 = 0.2 * (t1 - t0);
      const StatusOr<std::vector<TimeOptimalSample>> fd =
          r->SampleAt({t, t + h, t - h, t + h2, t - h2});
      ASSERT_THAT(fd, IsOk());
      const VectorXd qd = ((*fd)[1].q - (*fd)[2].q) / (2 * h);
      const VectorXd qdd = ((*fd)[3].q - 2.0 * (*fd)[0].q + (*fd)[4].q) / (h2 * h2);
      fd_v = std::max(fd_v,
                      ((qd - (*fd)[0].qd).array().abs() / limits.max_velocity.array()).maxCoeff());
      fd_a = std::max(
          fd_a, ((qdd - (*fd)[0].qdd).array().abs() / limits.max_acceleration.array()).maxCoeff());
    }
    EXPECT_LT(fd_v, 1e-6);
    EXPECT_LT(fd_a, 1e-3);

    // The price of the guarantee between grid points: small against the grid-only optimum.
    const double price = r->duration / r->grid_duration;
    std::cout << "[ " << c.name << " ] N=" << N << " duration " << r->duration
              << " s, grid_duration " << r->grid_duration << " s (x" << price << "), passes "
              << r->dense_passes << ", stretch " << r->time_stretch << "; dense peaks: velocity "
              << worst_v << ", acceleration " << worst_a << " (" << samples->size()
              << " samples); finite differences " << fd_v << ", " << fd_a << "\n";
    EXPECT_GE(price, 1.0);
    EXPECT_LE(price, N >= 1000 ? 1.001 : 1.02);

    // Without the tightening the same grid gives the grid-only optimum, which does exceed the
    // limits between grid points on these curved paths (what the tightening is for).
    options.limits_between_grid_points = false;
    const StatusOr<TimeOptimalTrajectory> g = TimeOptimalScaling(*path, limits, options);
    ASSERT_THAT(g, IsOk());
    ASSERT_EQ(g->outcome, TimeOptimalOutcome::kOptimal) << g->message;
    EXPECT_EQ(g->duration, r->grid_duration);
    std::cout << "[ " << c.name << " ] grid-only peaks: velocity " << g->peaks.velocity
              << ", acceleration " << g->peaks.acceleration << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, TimeOptimalArm, ::testing::Range(0, 2),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::string(Cases()[param.param].name);
                         });

}  // namespace
}  // namespace geodesic
