// Time-optimal path parameterization with jerk limits (the FIR filter of the path acceleration
// and its refinement): the 7-segment closed form on a line, all limits on a dense resampling of a
// 7-joint path (also through differences of q̈ and q̇, which cannot exceed the limits if these
// hold everywhere), the reported slowdown, tighter jerk giving slower trajectories, and moving
// boundaries.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/test_util.h"
#include "core/time_optimal_test_util.h"
#include "geodesic/time_optimal.h"

namespace geodesic {
namespace {

using testing::IsOk;
using testing::Limits;
using testing::LineCase;
using testing::LineDurationDiscrete;
using testing::LineErrorBound;
using testing::Options;
using testing::SevenJointLimits;
using testing::Vec;

// On a line the jerk-limited optimum is the 7-segment profile: in s, with ṡ <= ṡmax,
// |s̈| <= U = min_i a_i/|Δ_i| and |s⃛| <= Js = min_i j_i/|Δ_i|, when both ṡmax and U are reached
// (ṡmax/U >= U/Js, and a cruise phase remains), rest to rest: T = 1/ṡmax + ṡmax/U + U/Js, i.e.
// the trapezoid's duration plus U/Js. The filter reproduces it exactly with τ = U/Js.
TEST(TimeOptimalJerk, StraightLineGivesTheSevenSegmentOptimum) {
  const VectorXd delta = Vec({1.0, -0.5, 0.8});
  // ṡmax = 0.31/0.5 = 0.62 (joint 1), U = 2/1 = 2 (joint 0), Js = min(40/1, 10/0.5, 30/0.8) = 20
  // (joint 1): τ = 0.1 s <= ṡmax/U = 0.31 s. The first window, max a_i/j_i = 0.2 s, is too long.
  const KinematicLimits limits =
      Limits(Vec({1.0, 0.31, 1.0}), Vec({2.0, 2.0, 2.0}), Vec({40.0, 10.0, 30.0}));
  const double sdmax = 0.62, U = 2.0, Js = 20.0;
  const double exact = 1.0 / sdmax + sdmax / U + U / Js;
  const auto path = testing::LinePath(Vec({0.1, 0.2, -0.3}), delta);
  LineCase c{sdmax * sdmax, U, 0.0, 0.0};
  for (int N : {100, 1000, 10000}) {
    SCOPED_TRACE("N = " + std::to_string(N));
    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(N));
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TimeOptimalOutcome::kJerkLimited) << r->message;
    std::cout << r->message << "\n";
    EXPECT_NEAR(r->filter_window, U / Js, 1e-12);
    EXPECT_NEAR(r->time_stretch, 1.0, 1e-12);
    // The velocity/acceleration optimum on the grid plus τ, and the continuous optimum within
    // the line's discretization bound.
    EXPECT_NEAR(r->duration, LineDurationDiscrete(c, N) + U / Js, 1e-15 * N * exact);
    EXPECT_GE(r->duration, exact - 1e-15 * N * exact);
    EXPECT_LE(r->duration - exact, LineErrorBound(c, N) + 1e-15 * N * exact);
    EXPECT_NEAR(r->jerk_slowdown, r->duration / r->optimal_duration, 1e-15);
    // All three limits are reached, none exceeded.
    EXPECT_NEAR(r->peaks.velocity, 1.0, 1e-9);
    EXPECT_NEAR(r->peaks.acceleration, 1.0, 1e-9);
    EXPECT_NEAR(r->peaks.jerk, 1.0, 1e-9);
    EXPECT_EQ(r->peaks.jerk_joint, 1);
  }
}

struct JerkExcess {
  double velocity = -1.0, acceleration = -1.0, jerk = -1.0;  ///< max ratio − 1
  double jerk_fd = -1.0;  ///< max |q̈(t + h) − q̈(t)|/(h·j) − 1 (mean-value bound on the jerk)
  double accel_fd = -1.0;  ///< max |q̇(t + h) − q̇(t)|/(h·a) − 1
};

// The jerk-limited trajectory on `per_interval` × N uniform times, with q⃛ from the samples and
// independently from differences of q̈ and q̇ between consecutive samples (by the mean value
// theorem these are averages of q⃛ and q̈, so they cannot exceed the limits if the limits hold
// everywhere; they also check that q̈ is continuous).
JerkExcess CheckJerkDense(const KinematicLimits& limits, const TimeOptimalTrajectory& r,
                          int per_interval) {
  JerkExcess e;
  const long count = per_interval * static_cast<long>(r.grid.size() - 1);
  std::vector<double> times;
  for (long i = 0; i <= count; ++i) {
    times.push_back(r.duration * static_cast<double>(i) / static_cast<double>(count));
  }
  const StatusOr<std::vector<TimeOptimalSample>> samples = r.SampleAt(times);
  EXPECT_THAT(samples, IsOk());
  if (!samples.ok()) return e;
  const int n = static_cast<int>(limits.max_velocity.size());
  for (size_t k = 0; k < samples->size(); ++k) {
    const TimeOptimalSample& x = (*samples)[k];
    for (int i = 0; i < n; ++i) {
      e.velocity = std::max(e.velocity, std::abs(x.qd[i]) / limits.max_velocity[i] - 1.0);
      e.acceleration =
          std::max(e.acceleration, std::abs(x.qdd[i]) / limits.max_acceleration[i] - 1.0);
      e.jerk = std::max(e.jerk, std::abs(x.qddd[i]) / limits.max_jerk[i] - 1.0);
      if (k == 0) continue;
      const TimeOptimalSample& y = (*samples)[k - 1];
      const double h = x.t - y.t;
      e.jerk_fd = std::max(e.jerk_fd, std::abs(x.qdd[i] - y.qdd[i]) / h / limits.max_jerk[i] - 1);
      e.accel_fd =
          std::max(e.accel_fd, std::abs(x.qd[i] - y.qd[i]) / h / limits.max_acceleration[i] - 1);
    }
  }
  return e;
}

TEST(TimeOptimalJerk, SevenJointPathIsWithinAllLimits) {
  for (std::uint64_t seed : {20261213u, 3u, 4u}) {
    const auto path = testing::RandomTrigPath(7, 3, seed);
    const KinematicLimits limits = SevenJointLimits();
    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(1000));
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TimeOptimalOutcome::kJerkLimited) << r->message;
    std::cout << r->message << "\n";
    EXPECT_LE(r->peaks.velocity, 1.0 + 1e-9);
    EXPECT_LE(r->peaks.acceleration, 1.0 + 1e-9);
    EXPECT_LE(r->peaks.jerk, 1.0 + 1e-9);
    const JerkExcess e = CheckJerkDense(limits, *r, 20);
    std::cout << "dense excess: velocity " << e.velocity << ", acceleration " << e.acceleration
              << ", jerk " << e.jerk << "; from differences: acceleration " << e.accel_fd
              << ", jerk " << e.jerk_fd << "\n";
    EXPECT_LE(e.velocity, 1e-9);
    EXPECT_LE(e.acceleration, 1e-9);
    EXPECT_LE(e.jerk, 1e-9);
    EXPECT_LE(e.jerk_fd, 1e-9);
    EXPECT_LE(e.accel_fd, 1e-9);
    // The slowdown is against the velocity/acceleration optimum of an independent call, checked
    // at the grid points only (a lower bound on the one kept between them too).
    const StatusOr<TimeOptimalTrajectory> va =
        TimeOptimalScaling(path, testing::WithoutJerk(limits), Options(1000));
    ASSERT_THAT(va, IsOk());
    EXPECT_EQ(r->optimal_duration, va->grid_duration);
    EXPECT_LE(va->grid_duration, va->duration);
    EXPECT_NEAR(r->jerk_slowdown, r->duration / va->grid_duration, 1e-15);
    EXPECT_GT(r->jerk_slowdown, 1.0);
  }
}

TEST(TimeOptimalJerk, TighterJerkIsSlower) {
  const auto path = testing::RandomTrigPath(7, 3, 20261213);
  double previous = 0.0;
  for (double factor : {4.0, 1.0, 0.25, 0.0625}) {
    KinematicLimits limits = SevenJointLimits();
    limits.max_jerk *= factor;
    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(1000));
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TimeOptimalOutcome::kJerkLimited) << r->message;
    std::cout << "jerk x" << factor << ": " << r->message << "\n";
    EXPECT_GT(r->duration, previous);
    EXPECT_LE(r->peaks.jerk, 1.0 + 1e-9);
    previous = r->duration;
  }
}

TEST(TimeOptimalJerk, MovingBoundariesKeepTheirSpeedsAndStartWithoutAcceleration) {
  const auto path = testing::RandomTrigPath(7, 3, 20261213);
  const KinematicLimits limits = SevenJointLimits();
  const StatusOr<TimeOptimalTrajectory> r =
      TimeOptimalScaling(path, limits, Options(1000, 0.2, 0.3));
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, TimeOptimalOutcome::kJerkLimited) << r->message;
  std::cout << r->message << "\n";
  const StatusOr<std::vector<TimeOptimalSample>> ends = r->SampleAt({0.0, r->duration});
  ASSERT_THAT(ends, IsOk());
  EXPECT_EQ((*ends)[0].s, 0.0);
  EXPECT_NEAR((*ends)[0].sd, 0.2, 1e-12);
  EXPECT_NEAR((*ends)[0].sdd, 0.0, 1e-9);
  EXPECT_NEAR((*ends)[1].s, 1.0, 1e-12);
  EXPECT_NEAR((*ends)[1].sd, 0.3, 1e-12);
  EXPECT_NEAR((*ends)[1].sdd, 0.0, 1e-9);
  const JerkExcess e = CheckJerkDense(limits, *r, 20);
  EXPECT_LE(std::max({e.velocity, e.acceleration, e.jerk, e.jerk_fd}), 1e-9);
}

TEST(TimeOptimalJerk, PathWithoutThirdDerivativeUsesDifferences) {
  // Same path, q''' by central differences of q'' inside the library; the test judges the jerk
  // only through differences of the sampled q̈ (independent of q''').
  const auto path = testing::RandomTrigPath(7, 3, 3);
  path->set_exact_third(false);
  const KinematicLimits limits = SevenJointLimits();
  const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(1000));
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->outcome, TimeOptimalOutcome::kJerkLimited) << r->message;
  const JerkExcess e = CheckJerkDense(limits, *r, 20);
  std::cout << "differences: acceleration " << e.accel_fd << ", jerk " << e.jerk_fd << "\n";
  EXPECT_LE(e.jerk_fd, 1e-9);
  EXPECT_LE(e.accel_fd, 1e-9);
  EXPECT_LE(e.velocity, 1e-9);
}

TEST(TimeOptimalJerk, CoastingThatBreaksALimitIsReportedNotMet) {
  // Joint 0 runs a line (q'_0 = 1, v_0 = 1); joint 1 = −0.3 cos(πs) has q'_1 = 0.3π sin(πs),
  // so with v_1 = 0.1 the speed cap ṡ <= 0.1/(0.3π sin πs) falls below 0.99 from s ≈ 0.034 on.
  // Starting at ṡ0 = 0.99 is fine without jerk limits (the large acceleration limits brake in
  // time), but a jerk-limited start coasts at ṡ0 for τ/2 (here ~0.05 s, 0.05 in s): impossible.
  MatrixXd a = MatrixXd::Zero(2, 1), b = MatrixXd::Zero(2, 1);
  b(1, 0) = -0.3;
  const auto path = std::make_shared<testing::AnalyticPath>(Vec({0.0, 0.0}), Vec({1.0, 0.0}), a, b,
                                                            Vec({std::numbers::pi}));
  const KinematicLimits va = Limits(Vec({1.0, 0.1}), Vec({100.0, 100.0}));
  const StatusOr<TimeOptimalTrajectory> ok = TimeOptimalScaling(path, va, Options(1000, 0.99, 0));
  ASSERT_THAT(ok, IsOk());
  ASSERT_EQ(ok->outcome, TimeOptimalOutcome::kOptimal) << ok->message;
  KinematicLimits jerk = va;
  jerk.max_jerk = Vec({1000.0, 1000.0});
  const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, jerk, Options(1000, 0.99, 0));
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, TimeOptimalOutcome::kJerkLimitNotMet) << r->message;
  EXPECT_FALSE(r->has_trajectory());
  EXPECT_TRUE(std::isnan(r->duration));
  EXPECT_FALSE(r->message.empty());
  std::cout << r->message << "\n";
  // From rest the same limits are met.
  const StatusOr<TimeOptimalTrajectory> rest = TimeOptimalScaling(path, jerk, Options(1000));
  ASSERT_THAT(rest, IsOk());
  EXPECT_EQ(rest->outcome, TimeOptimalOutcome::kJerkLimited) << rest->message;
}

}  // namespace
}  // namespace geodesic
