// Time-optimal path parameterization under velocity and acceleration limits (TOPP-RA with the
// interpolation discretization): closed forms on joint-space lines, limits on a dense resampling
// within the stated error bound between grid points, the path left unchanged, first-order
// convergence of the duration, bang-bang structure, infeasible boundary speeds, bad input and
// sampling errors. Jerk limits: test_time_optimal_jerk.cc; brute-force optimality checks:
// test_time_optimal_brute_force.cc.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/test_util.h"
#include "core/time_optimal_test_util.h"
#include "geodesic/time_optimal.h"

namespace geodesic {
namespace {

using testing::AnalyticPath;
using testing::FitOrder;
using testing::IsErrorWithField;
using testing::IsOk;
using testing::Limits;
using testing::LineCase;
using testing::LineDuration;
using testing::LineDurationDiscrete;
using testing::LineErrorBound;
using testing::Options;
using testing::SevenJointLimits;
using testing::Vec;
using testing::WithoutJerk;

struct LineSetup {
  const char* name;
  VectorXd delta, v, a;
  double start, end;  ///< boundary path speeds
};

class TimeOptimalLine : public ::testing::TestWithParam<int> {};

std::vector<LineSetup> LineSetups() {
  // Joint 1 limits the velocity (0.3/0.5 < 1/1, 1/0.8), joint 0 the acceleration
  // (2/1 < 2/0.5, 2/0.8): trapezoidal. With large velocity limits: triangular.
  const VectorXd delta = Vec({1.0, -0.5, 0.8});
  return {
      {"trapezoid_rest", delta, Vec({1.0, 0.31, 1.0}), Vec({2.0, 2.0, 2.0}), 0.0, 0.0},
      {"triangle_rest", delta, Vec({5.0, 5.0, 5.0}), Vec({2.0, 2.0, 2.0}), 0.0, 0.0},
      {"trapezoid_moving", delta, Vec({1.0, 0.3, 1.0}), Vec({2.0, 2.0, 2.0}), 0.3, 0.5},
      {"triangle_moving", delta, Vec({5.0, 5.0, 5.0}), Vec({2.0, 2.0, 2.0}), 0.5, 1.0},
  };
}

TEST_P(TimeOptimalLine, DurationMatchesTheClosedForm) {
  const LineSetup setup = LineSetups()[GetParam()];
  SCOPED_TRACE(setup.name);
  LineCase c;
  c.X = std::numeric_limits<double>::infinity();
  c.U = std::numeric_limits<double>::infinity();
  for (int i = 0; i < setup.delta.size(); ++i) {
    c.X = std::min(c.X, std::pow(setup.v[i] / std::abs(setup.delta[i]), 2));
    c.U = std::min(c.U, setup.a[i] / std::abs(setup.delta[i]));
  }
  c.x0 = setup.start * setup.start;
  c.x1 = setup.end * setup.end;
  const double exact = LineDuration(c);
  const auto path = testing::LinePath(Vec({0.1, 0.2, -0.3}), setup.delta);
  for (int N : {20, 100, 1000, 10000, 100000}) {
    SCOPED_TRACE("N = " + std::to_string(N));
    const StatusOr<TimeOptimalTrajectory> r =
        TimeOptimalScaling(path, Limits(setup.v, setup.a), Options(N, setup.start, setup.end));
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TimeOptimalOutcome::kOptimal) << r->message;
    // The discrete model exactly, and the continuous optimum within the derived O(Δs²) bound;
    // the discrete profile is a restriction of the continuous one, so never faster. Rounding:
    // the duration is a sum of N positive terms.
    const double rounding = 1e-15 * N * exact;
    EXPECT_NEAR(r->duration, LineDurationDiscrete(c, N), rounding);
    const double bound = LineErrorBound(c, N);
    EXPECT_GE(r->duration, exact - rounding);
    EXPECT_LE(r->duration - exact, bound + rounding);
    if (N >= 10000) {
      EXPECT_LT((r->duration - exact) / exact, 1e-6);
    }
    std::cout << setup.name << " N=" << N << " T=" << r->duration << " T*=" << exact
              << " rel.err=" << (r->duration - exact) / exact << " bound=" << bound / exact
              << " peak_a-1=" << r->peaks.acceleration - 1 << "\n";
    // On a line nothing varies between grid points: the dense check is within the limits.
    EXPECT_LE(r->peaks.velocity, 1.0 + 1e-9);
    EXPECT_LE(r->peaks.acceleration, 1.0 + 1e-9);
    EXPECT_GE(r->peaks.acceleration, 1.0 - 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, TimeOptimalLine, ::testing::Range(0, 4),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::string(LineSetups()[param.param].name);
                         });

TEST(TimeOptimalClosedForm, SingleActiveJointMatchesItsOneDimensionalOptimum) {
  // Joint 0 moves 1.2 rad on a line; joints 1 and 2 wiggle along curves whose generous limits
  // never bind. The answer is joint 0's 1-D trapezoid (in s: X = (v0/1.2)², U = a0/1.2).
  VectorXd d = Vec({1.2, 0.0, 0.0});
  MatrixXd a = MatrixXd::Zero(3, 2), b = MatrixXd::Zero(3, 2);
  a(1, 0) = 0.05;
  b(2, 1) = -0.03;
  const auto path = std::make_shared<AnalyticPath>(Vec({0.0, 0.4, -0.1}), d, a, b,
                                                   Vec({std::numbers::pi, 2 * std::numbers::pi}));
  const KinematicLimits limits = Limits(Vec({0.9, 50.0, 50.0}), Vec({2.5, 50.0, 50.0}));
  LineCase c{std::pow(0.9 / 1.2, 2), 2.5 / 1.2, 0.0, 0.0};
  const double exact = LineDuration(c);
  for (int N : {100, 1000, 10000}) {
    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(N));
    ASSERT_THAT(r, IsOk());
    EXPECT_NEAR(r->duration, LineDurationDiscrete(c, N), 1e-15 * N * exact);
    EXPECT_LE(r->duration - exact, LineErrorBound(c, N) + 1e-15 * N * exact);
    for (const ActiveConstraint& act : r->active) {
      EXPECT_TRUE(act.kind == ConstraintKind::kNone || act.joint == 0)
          << ConstraintKindName(act.kind) << " of joint " << act.joint;
    }
  }
}

TEST(TimeOptimalClosedForm, StaticJointIsUnconstrainedByItsLimits) {
  // Joint 1 never moves (q'_1 = q''_1 = 0): its tiny limits must not matter.
  const auto path = testing::LinePath(Vec({0.0, 0.7, 0.0}), Vec({1.0, 0.0, -0.5}));
  const auto reference = testing::LinePath(Vec({0.0, 0.0}), Vec({1.0, -0.5}));
  const StatusOr<TimeOptimalTrajectory> r =
      TimeOptimalScaling(path, Limits(Vec({1.0, 1e-9, 1.0}), Vec({2.0, 1e-9, 2.0})), Options(500));
  const StatusOr<TimeOptimalTrajectory> ref =
      TimeOptimalScaling(reference, Limits(Vec({1.0, 1.0}), Vec({2.0, 2.0})), Options(500));
  ASSERT_THAT(r, IsOk());
  ASSERT_THAT(ref, IsOk());
  EXPECT_DOUBLE_EQ(r->duration, ref->duration);
}

TEST(TimeOptimal, ZeroLengthPathTakesNoTime) {
  const auto path = testing::LinePath(Vec({0.3, -0.2}), Vec({0.0, 0.0}));
  for (bool jerk : {false, true}) {
    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(
        path, Limits(Vec({1.0, 1.0}), Vec({1.0, 1.0}), jerk ? Vec({1.0, 1.0}) : VectorXd()),
        Options(100));
    ASSERT_THAT(r, IsOk());
    EXPECT_TRUE(r->has_trajectory());
    EXPECT_EQ(r->duration, 0.0);
    EXPECT_EQ(r->jerk_slowdown, 1.0);
    const StatusOr<TimeOptimalSample> sample = r->SampleAt(0.0);
    ASSERT_THAT(sample, IsOk());
    EXPECT_EQ(sample->s, 1.0);
    EXPECT_EQ(sample->qd.norm(), 0.0);
    EXPECT_TRUE(sample->q.isApprox(Vec({0.3, -0.2})));
    const StatusOr<std::vector<TimeOptimalSample>> all = r->Sample(Sampling::Count(5));
    ASSERT_THAT(all, IsOk());
    EXPECT_EQ(all->size(), 1u);
  }
}

// ---------------------------------------------------------------------------------------------
// Limits on a dense resampling.
//
// Stated accuracy: every limit holds to rounding at every grid point, for both one-sided path
// accelerations. Between grid points ṡ² = x is linear and s̈ = u constant, so a limited quantity
// f(s) with |f| <= lim at both ends of an interval stays within lim + Δs²/8·max|f''| (the error
// of linear interpolation). For acceleration f = q'u + q''x, f'' = 5q'''u + q''''x; for the
// squared velocity g = q'²x, g'' = 2(q''² + q'q''')x + 8q'q''u. The test computes these bounds
// from the path's exact higher derivatives.
struct InteriorBounds {
  VectorXd acceleration;  ///< allowed |q̈_i| − a_i
  VectorXd velocity_sq;   ///< allowed q̇_i² − v_i²
};

InteriorBounds BoundsBetweenGridPoints(const AnalyticPath& path, const TimeOptimalTrajectory& r) {
  const int n = path.dim();
  VectorXd max1 = VectorXd::Zero(n), max2 = VectorXd::Zero(n), max3 = VectorXd::Zero(n),
           max4 = VectorXd::Zero(n);
  for (int k = 0; k <= 20000; ++k) {
    const double s = k / 20000.0;
    max1 = max1.cwiseMax(path.Derivative(1, s).cwiseAbs());
    max2 = max2.cwiseMax(path.Derivative(2, s).cwiseAbs());
    max3 = max3.cwiseMax(path.Derivative(3, s).cwiseAbs());
    max4 = max4.cwiseMax(path.Derivative(4, s).cwiseAbs());
  }
  // The sampled maxima of these smooth functions are within ~1e-8 of the true ones; 2% margin.
  max1 *= 1.02;
  max2 *= 1.02;
  max3 *= 1.02;
  max4 *= 1.02;
  double umax = 0.0, xmax = 0.0;
  for (double u : r.path_acceleration) umax = std::max(umax, std::abs(u));
  for (double sd : r.path_speed) xmax = std::max(xmax, sd * sd);
  const double ds = 1.0 / static_cast<double>(r.grid.size() - 1), h = ds * ds / 8.0;
  InteriorBounds b;
  b.acceleration = h * (5.0 * max3 * umax + max4 * xmax);
  b.velocity_sq = h * (2.0 * (max2.cwiseAbs2() + max1.cwiseProduct(max3)) * xmax +
                       8.0 * max1.cwiseProduct(max2) * umax);
  return b;
}

// Times: per_interval per grid interval over [0, T], and the grid points themselves.
std::vector<double> DenseTimes(const TimeOptimalTrajectory& r, int per_interval) {
  const long count = per_interval * static_cast<long>(r.grid.size() - 1);
  std::vector<double> times;
  for (long i = 0; i <= count; ++i) {
    times.push_back(r.duration * static_cast<double>(i) / static_cast<double>(count));
  }
  for (const PathTimeLaw::Piece& p : r.time_law.pieces) times.push_back(p.t0);
  return times;
}

struct DenseExcess {
  double velocity = -1.0, acceleration = -1.0;  ///< max over samples of ratio − 1 (may be < 0)
  double velocity_bound = 0.0, acceleration_bound = 0.0;  ///< at the worst sample
  bool within_bounds = true;
};

DenseExcess CheckDense(const AnalyticPath& path, const KinematicLimits& limits,
                       const TimeOptimalTrajectory& r, const InteriorBounds& bounds) {
  DenseExcess e;
  const StatusOr<std::vector<TimeOptimalSample>> samples = r.SampleAt(DenseTimes(r, 20));
  EXPECT_THAT(samples, IsOk());
  if (!samples.ok()) return e;
  for (const TimeOptimalSample& x : *samples) {
    for (int i = 0; i < path.dim(); ++i) {
      const double v = limits.max_velocity[i], a = limits.max_acceleration[i];
      const double rv = std::abs(x.qd[i]) / v, ra = std::abs(x.qdd[i]) / a;
      if (rv - 1.0 > e.velocity) {
        e.velocity = rv - 1.0;
        e.velocity_bound = bounds.velocity_sq[i] / (v * v) / 2.0;  // √(1 + ε) − 1 <= ε/2
      }
      if (ra - 1.0 > e.acceleration) {
        e.acceleration = ra - 1.0;
        e.acceleration_bound = bounds.acceleration[i] / a;
      }
      if (x.qd[i] * x.qd[i] > v * v * (1.0 + 1e-12) + bounds.velocity_sq[i] ||
          std::abs(x.qdd[i]) > a * (1.0 + 1e-12) + bounds.acceleration[i]) {
        e.within_bounds = false;
      }
    }
  }
  return e;
}

// Both one-sided accelerations at every grid point, from the profile: q̈ = q''(s_k)x_k + q'(s_k)u.
double WorstGridPointRatio(const AnalyticPath& path, const KinematicLimits& limits,
                           const TimeOptimalTrajectory& r) {
  double worst = 0.0;
  const int N = static_cast<int>(r.grid.size()) - 1;
  for (int k = 0; k <= N; ++k) {
    const VectorXd d1 = path.Derivative(1, r.grid[k]), d2 = path.Derivative(2, r.grid[k]);
    const double x = r.path_speed[k] * r.path_speed[k];
    for (int side = 0; side < 2; ++side) {
      const int interval = k - 1 + side;
      if (interval < 0 || interval >= N) continue;
      const double u = r.path_acceleration[interval];
      for (int i = 0; i < path.dim(); ++i) {
        worst = std::max(worst, std::abs(d1[i]) * r.path_speed[k] / limits.max_velocity[i]);
        worst = std::max(worst, std::abs(d2[i] * x + d1[i] * u) / limits.max_acceleration[i]);
      }
    }
  }
  return worst;
}

TEST(TimeOptimalLimits, SevenJointPathIsWithinLimitsOnADenseResampling) {
  const auto path = testing::RandomTrigPath(7, 3, 20261213);
  const KinematicLimits limits = WithoutJerk(SevenJointLimits());
  for (int N : {200, 1000}) {
    SCOPED_TRACE("N = " + std::to_string(N));
    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(N));
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TimeOptimalOutcome::kOptimal) << r->message;
    EXPECT_LE(WorstGridPointRatio(*path, limits, *r), 1.0 + 1e-9);
    const DenseExcess e = CheckDense(*path, limits, *r, BoundsBetweenGridPoints(*path, *r));
    EXPECT_TRUE(e.within_bounds);
    std::cout << "N=" << N << " T=" << r->duration << " dense excess: velocity " << e.velocity
              << " (bound " << e.velocity_bound << "), acceleration " << e.acceleration
              << " (bound " << e.acceleration_bound << "); reported peaks " << r->peaks.velocity - 1
              << ", " << r->peaks.acceleration - 1 << "\n";
    // The reported peaks come from the library's own dense check (other sample points): they
    // see the same excess, to within what lies between sample points.
    EXPECT_NEAR(r->peaks.velocity - 1.0, e.velocity, 0.1 * std::abs(e.velocity) + 1e-9);
    EXPECT_NEAR(r->peaks.acceleration - 1.0, e.acceleration, 0.1 * std::abs(e.acceleration) + 1e-9);
  }
}

// The optimum checked at grid points only (limits_between_grid_points = false) exceeds the
// limits between them at second order; the default answer does not exceed them, and pays for
// that with a duration above the grid-only optimum by a second-order amount as well.
TEST(TimeOptimalLimits, ExcessBetweenGridPointsIsSecondOrder) {
  const auto path = testing::RandomTrigPath(7, 3, 7);
  const KinematicLimits limits = WithoutJerk(SevenJointLimits());
  const std::vector<int> sizes = {100, 200, 400, 800};
  std::vector<double> excess, price;
  for (int N : sizes) {
    TimeOptimalOptions grid_only = Options(N);
    grid_only.limits_between_grid_points = false;
    const StatusOr<TimeOptimalTrajectory> g = TimeOptimalScaling(path, limits, grid_only);
    ASSERT_THAT(g, IsOk());
    ASSERT_EQ(g->outcome, TimeOptimalOutcome::kOptimal) << g->message;
    EXPECT_EQ(g->duration, g->grid_duration);
    EXPECT_EQ(g->dense_passes, 0);
    const DenseExcess e = CheckDense(*path, limits, *g, BoundsBetweenGridPoints(*path, *g));
    excess.push_back(std::max(e.velocity, e.acceleration));
    ASSERT_GT(excess.back(), 0.0) << "no excess to measure at N = " << N;

    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(N));
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TimeOptimalOutcome::kOptimal) << r->message;
    EXPECT_EQ(r->grid_duration, g->duration);
    const DenseExcess d = CheckDense(*path, limits, *r, BoundsBetweenGridPoints(*path, *r));
    EXPECT_LE(std::max(d.velocity, d.acceleration), 1e-9);
    price.push_back(r->duration / r->grid_duration - 1.0);
    ASSERT_GT(price.back(), 0.0);
    std::cout << "N=" << N << " grid-only excess " << excess.back()
              << "; within limits: " << r->message << "; dense excess "
              << std::max(d.velocity, d.acceleration) << "\n";
  }
  const double order = FitOrder(sizes, excess);
  const double price_order = FitOrder(sizes, price);
  std::cout << "observed order of the excess: " << order << ", of the price " << price_order
            << "\n";
  EXPECT_NEAR(order, 2.0, 0.3);
  EXPECT_GT(price_order, 1.7);
}

// Random problems (seeded): every answer is a trajectory within the limits (to the stated
// tolerances: exact at grid points without jerk limits, 1e-9 at every checked point with) or an
// infeasible outcome with a message; never an error, NaN or infinity.
TEST(TimeOptimalFuzz, RandomProblemsAreWithinLimitsOrReported) {
  std::mt19937_64 rng = testing::SeededRng(8080);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> dim(1, 7), harmonics(1, 3);
  int trajectories = 0, infeasible = 0;
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const int n = dim(rng);
    const auto path = testing::RandomTrigPath(n, harmonics(rng), 1000 + trial);
    KinematicLimits limits;
    limits.max_velocity = testing::RandomVector(rng, n, 0.2, 3.2);
    limits.max_acceleration = testing::RandomVector(rng, n, 0.2, 5.2);
    if (trial % 2 == 1) limits.max_jerk = testing::RandomVector(rng, n, 1.0, 61.0);
    // Boundary speeds: mostly rest, sometimes moving, sometimes beyond any limit.
    const double start = trial % 3 == 0 ? 0.0 : unit(rng) * (trial % 5 == 0 ? 5.0 : 0.4);
    const double end = trial % 4 == 0 ? 0.0 : unit(rng) * (trial % 7 == 0 ? 5.0 : 0.4);
    const int N = trial % 3 == 2 ? 50 : 400;
    const StatusOr<TimeOptimalTrajectory> r =
        TimeOptimalScaling(path, limits, Options(N, start, end));
    ASSERT_THAT(r, IsOk());
    ASSERT_FALSE(r->message.empty());
    if (!r->has_trajectory()) {
      ++infeasible;
      EXPECT_TRUE(std::isnan(r->duration));
      continue;
    }
    ++trajectories;
    ASSERT_TRUE(std::isfinite(r->duration) && r->duration > 0.0) << r->message;
    if (limits.has_jerk()) {
      EXPECT_LE(r->peaks.velocity, 1.0 + 1e-9) << r->message;
      EXPECT_LE(r->peaks.acceleration, 1.0 + 1e-9) << r->message;
      EXPECT_LE(r->peaks.jerk, 1.0 + 1e-9) << r->message;
      EXPECT_GE(r->jerk_slowdown, 1.0 - 1e-12);
    } else {
      EXPECT_LE(WorstGridPointRatio(*path, limits, *r), 1.0 + 1e-9) << r->message;
      const DenseExcess e = CheckDense(*path, limits, *r, BoundsBetweenGridPoints(*path, *r));
      EXPECT_TRUE(e.within_bounds);
      EXPECT_LE(std::max(e.velocity, e.acceleration), 1e-9) << r->message;
      EXPECT_LE(r->peaks.velocity, 1.0 + 1e-9) << r->message;
      EXPECT_LE(r->peaks.acceleration, 1.0 + 1e-9) << r->message;
      EXPECT_GE(r->duration, r->grid_duration);
    }
    const StatusOr<std::vector<TimeOptimalSample>> samples = r->Sample(Sampling::Count(201));
    ASSERT_THAT(samples, IsOk());
    for (const TimeOptimalSample& x : *samples) {
      ASSERT_TRUE(x.q.allFinite() && x.qd.allFinite() && x.qdd.allFinite() && x.qddd.allFinite());
    }
    EXPECT_NEAR(samples->front().sd, start, 1e-9 * (1.0 + start));
    EXPECT_NEAR(samples->back().sd, end, 1e-9 * (1.0 + end));
  }
  std::cout << trajectories << " trajectories, " << infeasible << " infeasible\n";
  EXPECT_GT(trajectories, 30);
  EXPECT_GT(infeasible, 3);
}

TEST(TimeOptimalPath, SamplesLieOnThePathAndSIsMonotone) {
  const auto path = testing::RandomTrigPath(7, 3, 99);
  for (bool jerk : {false, true}) {
    SCOPED_TRACE(jerk ? "jerk" : "no jerk");
    const KinematicLimits limits = jerk ? SevenJointLimits() : WithoutJerk(SevenJointLimits());
    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(500));
    ASSERT_THAT(r, IsOk());
    ASSERT_TRUE(r->has_trajectory()) << r->message;
    const StatusOr<std::vector<TimeOptimalSample>> samples = r->Sample(Sampling::Count(20001));
    ASSERT_THAT(samples, IsOk());
    double previous = 0.0, worst_q = 0.0;
    for (const TimeOptimalSample& x : *samples) {
      EXPECT_GE(x.s, previous);
      previous = x.s;
      worst_q = std::max(worst_q, (x.q - path->Derivative(0, x.s)).lpNorm<Eigen::Infinity>());
    }
    EXPECT_LE(worst_q, 1e-9);
    EXPECT_EQ(samples->front().s, 0.0);
    EXPECT_NEAR(samples->back().s, 1.0, 1e-12);
    EXPECT_EQ(samples->back().t, r->duration);
    // q̇ and q̈ are the time derivatives of q(s(t)) and q̇ (central differences of samples).
    const double t = 0.37 * r->duration, h = 1e-5;
    const StatusOr<std::vector<TimeOptimalSample>> fd = r->SampleAt({t, t + h, t - h});
    ASSERT_THAT(fd, IsOk());
    const VectorXd qd_fd = ((*fd)[1].q - (*fd)[2].q) / (2 * h);
    const VectorXd qdd_fd = ((*fd)[1].qd - (*fd)[2].qd) / (2 * h);
    EXPECT_LT((qd_fd - (*fd)[0].qd).lpNorm<Eigen::Infinity>(), 1e-6);
    EXPECT_LT((qdd_fd - (*fd)[0].qdd).lpNorm<Eigen::Infinity>(), 1e-3);
  }
}

// ---------------------------------------------------------------------------------------------
// Convergence of the duration: first order in Δs on curved paths (stated in time_optimal.h).
TEST(TimeOptimalConvergence, DurationConvergesAtFirstOrder) {
  struct Case {
    const char* name;
    std::shared_ptr<AnalyticPath> path;
    KinematicLimits limits;
  };
  const std::vector<Case> cases = {
      {"circle", testing::CirclePath(0.5, 1.0), Limits(Vec({1.0, 1.0}), Vec({1.5, 1.5}))},
      {"trig7", testing::RandomTrigPath(7, 3, 5), WithoutJerk(SevenJointLimits())},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const StatusOr<TimeOptimalTrajectory> ref =
        TimeOptimalScaling(c.path, c.limits, Options(256000));
    ASSERT_THAT(ref, IsOk());
    const std::vector<int> sizes = {250, 500, 1000, 2000, 4000};
    std::vector<double> errors;
    for (int N : sizes) {
      const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(c.path, c.limits, Options(N));
      ASSERT_THAT(r, IsOk());
      errors.push_back(std::abs(r->duration - ref->duration));
      std::cout << c.name << " N=" << N << " T=" << r->duration << " err=" << errors.back() << "\n";
    }
    const double order = FitOrder(sizes, errors);
    std::cout << c.name << ": T_ref=" << ref->duration << " observed order " << order << "\n";
    EXPECT_NEAR(order, 1.0, 0.15);
  }
}

// ---------------------------------------------------------------------------------------------
// Bang-bang structure: on every interval some limit is active, except where the accelerating
// forward pass meets the braking boundary of the controllable sets (the interval before a local
// maximum of the profile, at most one per maximum), where s̈ interpolates between the two.
TEST(TimeOptimalStructure, SomeLimitIsActiveAlmostEverywhere) {
  const auto path = testing::RandomTrigPath(7, 3, 11);
  const StatusOr<TimeOptimalTrajectory> r =
      TimeOptimalScaling(path, WithoutJerk(SevenJointLimits()), Options(1000));
  ASSERT_THAT(r, IsOk());
  const int N = static_cast<int>(r->active.size());
  int none = 0, maxima = 0, velocity = 0, acceleration = 0;
  for (int k = 0; k < N; ++k) {
    if (r->active[k].kind == ConstraintKind::kNone) ++none;
    if (r->active[k].kind == ConstraintKind::kVelocity) ++velocity;
    if (r->active[k].kind == ConstraintKind::kAcceleration) ++acceleration;
  }
  for (int k = 1; k < N; ++k) {
    if (r->path_acceleration[k - 1] > 0.0 && r->path_acceleration[k] <= 0.0) ++maxima;
  }
  std::cout << "intervals " << N << ": velocity " << velocity << ", acceleration " << acceleration
            << ", none " << none << "; profile maxima " << maxima << "\n";
  EXPECT_LE(none, maxima);
  EXPECT_GT(velocity + acceleration, 0.95 * N);
}

// The phase plane: the profile stays under the controllable set's top, which stays under the
// velocity limit; a time-optimal profile touches its limit curve (else it could go faster), and
// independently of the reachability code, the velocity limit is min_i v_i/|q'_i(s)|.
TEST(TimeOptimalStructure, PhasePlaneProfileRidesTheControllableLimit) {
  const auto path = testing::RandomTrigPath(7, 3, 11);
  const KinematicLimits limits = WithoutJerk(SevenJointLimits());
  const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(1000));
  ASSERT_THAT(r, IsOk());
  const size_t points = r->grid.size();
  ASSERT_EQ(r->velocity_limit.size(), points);
  ASSERT_EQ(r->controllable_limit.size(), points);
  double closest = 0.0;
  VectorXd q, dq, ddq;
  for (size_t k = 0; k < points; ++k) {
    path->Evaluate(r->grid[k], &q, &dq, &ddq);
    double cap = std::numeric_limits<double>::infinity();
    for (int i = 0; i < dq.size(); ++i) {
      if (dq[i] != 0.0) cap = std::min(cap, limits.max_velocity[i] / std::abs(dq[i]));
    }
    EXPECT_NEAR(r->velocity_limit[k], cap, 1e-12 * cap) << "k = " << k;
    EXPECT_LE(r->controllable_limit[k], r->velocity_limit[k] * (1 + 1e-12)) << "k = " << k;
    EXPECT_LE(r->path_speed[k], r->controllable_limit[k] * (1 + 1e-9)) << "k = " << k;
    if (r->controllable_limit[k] > 0.0) {
      closest = std::max(closest, r->path_speed[k] / r->controllable_limit[k]);
    }
  }
  EXPECT_GT(closest, 1.0 - 1e-9);
  EXPECT_EQ(r->path_speed.front(), 0.0);  // rest to rest
  EXPECT_EQ(r->path_speed.back(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Infeasible boundary speeds are outcomes (no trajectory), not errors.
TEST(TimeOptimalOutcome, InfeasibleBoundarySpeedsAreReported) {
  // On the line of the closed-form tests ṡmax = 0.62 (joint 1: 0.31/0.5) and U = 2.
  const auto path = testing::LinePath(Vec({0.0, 0.0, 0.0}), Vec({1.0, -0.5, 0.8}));
  const KinematicLimits limits = Limits(Vec({1.0, 0.31, 1.0}), Vec({2.0, 2.0, 2.0}));
  struct Case {
    double start, end;
    TimeOptimalOutcome outcome;
  };
  const std::vector<Case> cases = {
      {0.63, 0.0, TimeOptimalOutcome::kInfeasibleStartSpeed},  // above the velocity limit
      {0.0, 0.63, TimeOptimalOutcome::kInfeasibleEndSpeed},
      {0.62, 0.0, TimeOptimalOutcome::kOptimal},  // exactly the limit: admissible
      {0.0, 0.62, TimeOptimalOutcome::kOptimal},
  };
  for (const Case& c : cases) {
    const StatusOr<TimeOptimalTrajectory> r =
        TimeOptimalScaling(path, limits, Options(100, c.start, c.end));
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->outcome, c.outcome) << c.start << " -> " << c.end << ": " << r->message;
    EXPECT_FALSE(r->message.empty());
    if (c.outcome == TimeOptimalOutcome::kOptimal) continue;
    EXPECT_FALSE(r->has_trajectory());
    EXPECT_TRUE(std::isnan(r->duration));
    EXPECT_THAT(r->SampleAt(0.0), IsErrorWithField(StatusCode::kFailedPrecondition, "t"));
    std::cout << TimeOptimalOutcomeName(r->outcome) << ": " << r->message << "\n";
  }
}

TEST(TimeOptimalOutcome, StartTooFastToBrakeInTimeIsInfeasible) {
  // A short line with a tiny acceleration limit: within the velocity limit at s = 0, but the
  // path ends (at rest) before the speed can be brought down: ṡ0² <= 2U·1 is needed.
  const auto path = testing::LinePath(Vec({0.0}), Vec({1.0}));
  const KinematicLimits limits = Limits(Vec({10.0}), Vec({0.5}));
  const double largest = std::sqrt(2.0 * 0.5);  // ṡ0 with x0 = 2U
  const StatusOr<TimeOptimalTrajectory> fast =
      TimeOptimalScaling(path, limits, Options(1000, 1.01 * largest, 0.0));
  const StatusOr<TimeOptimalTrajectory> ok =
      TimeOptimalScaling(path, limits, Options(1000, largest, 0.0));
  ASSERT_THAT(fast, IsOk());
  ASSERT_THAT(ok, IsOk());
  EXPECT_EQ(fast->outcome, TimeOptimalOutcome::kInfeasibleStartSpeed) << fast->message;
  EXPECT_EQ(ok->outcome, TimeOptimalOutcome::kOptimal) << ok->message;
  EXPECT_NEAR(ok->duration, largest / 0.5, 1e-12);  // braking all the way at U
}

TEST(TimeOptimalOutcome, EndSpeedOutOfReachIsReported) {
  // From rest, a line with U = 0.1 reaches at most x = 2U = 0.2 at s = 1: ṡ1 = 0.6 is admissible
  // there (ṡmax = 0.62) but cannot be reached.
  const auto line = testing::LinePath(Vec({0.0, 0.0, 0.0}), Vec({1.0, -0.5, 0.8}));
  const StatusOr<TimeOptimalTrajectory> slow = TimeOptimalScaling(
      line, Limits(Vec({1.0, 0.31, 1.0}), Vec({0.1, 2.0, 2.0})), Options(200, 0.0, 0.6));
  ASSERT_THAT(slow, IsOk());
  EXPECT_EQ(slow->outcome, TimeOptimalOutcome::kInfeasibleEndSpeed) << slow->message;

  // Joint 0 runs a line (ṡ <= 1); joint 1 = 0.05 sin(9.5πs) has |q'_1| = 0.05·9.5π ≈ 1.49 at
  // s = 9/9.5 ≈ 0.947 and 0 at s = 1, so with v_1 = 0.3 the speed must drop to ṡ <= 0.2 at
  // s ≈ 0.947 and cannot climb back to the admissible end speed 0.9 within U <= a_0 = 1 (that
  // needs 2U·0.053 >= 0.81 − 0.04). No path speed at s = 0 leads to that end.
  MatrixXd a = MatrixXd::Zero(2, 1), b = MatrixXd::Zero(2, 1);
  a(1, 0) = 0.05;
  const auto path = std::make_shared<AnalyticPath>(Vec({0.0, 0.0}), Vec({1.0, 0.0}), a, b,
                                                   Vec({9.5 * std::numbers::pi}));
  const KinematicLimits limits = Limits(Vec({1.0, 0.3}), Vec({1.0, 100.0}));
  const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, Options(500, 0, 0.9));
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, TimeOptimalOutcome::kNotControllable) << r->message;
  EXPECT_FALSE(r->has_trajectory());
  std::cout << TimeOptimalOutcomeName(r->outcome) << ": " << r->message << "\n";
  // A reachable end speed on the same path is fine.
  const StatusOr<TimeOptimalTrajectory> ok =
      TimeOptimalScaling(path, limits, Options(500, 0, 0.25));
  ASSERT_THAT(ok, IsOk());
  EXPECT_EQ(ok->outcome, TimeOptimalOutcome::kOptimal) << ok->message;
  EXPECT_NEAR(ok->path_speed.back(), 0.25, 1e-12);
}

TEST(TimeOptimalOutcome, JerkLimitsKeepTheInfeasibleOutcomes) {
  const auto path = testing::LinePath(Vec({0.0}), Vec({1.0}));
  const StatusOr<TimeOptimalTrajectory> r =
      TimeOptimalScaling(path, Limits(Vec({1.0}), Vec({1.0}), Vec({1.0})), Options(100, 1.5, 0.0));
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, TimeOptimalOutcome::kInfeasibleStartSpeed) << r->message;
}

// ---------------------------------------------------------------------------------------------
// Bad input: errors naming the field (relative to the request's time_scaling message).
TEST(TimeOptimalBadInput, NamesTheOffendingField) {
  const auto path = testing::LinePath(Vec({0.0, 0.0, 0.0}), Vec({1.0, 1.0, 1.0}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const KinematicLimits good =
      Limits(Vec({1.0, 1.0, 1.0}), Vec({1.0, 1.0, 1.0}), Vec({1.0, 1.0, 1.0}));
  struct Case {
    std::string field;
    StatusCode code;
    KinematicLimits limits;
    TimeOptimalOptions options;
  };
  std::vector<Case> cases;
  auto limit_case = [&](const std::string& field, int which, VectorXd value) {
    KinematicLimits l = good;
    (which == 0 ? l.max_velocity : which == 1 ? l.max_acceleration : l.max_jerk) = value;
    cases.push_back({field, StatusCode::kInvalidArgument, l, Options(100)});
  };
  const char* names[] = {"max_velocity", "max_acceleration", "max_jerk"};
  for (int w = 0; w < 3; ++w) {
    const std::string name = names[w];
    limit_case(name + "[0]", w, Vec({0.0, 1.0, 1.0}));
    limit_case(name + "[1]", w, Vec({1.0, -2.0, 1.0}));
    limit_case(name + "[2]", w, Vec({1.0, 1.0, nan}));
    limit_case(name + "[2]", w, Vec({1.0, 1.0, inf}));
    limit_case(name, w, Vec({1.0, 1.0}));            // wrong count
    limit_case(name, w, Vec({1.0, 1.0, 1.0, 1.0}));  // wrong count
    if (w < 2) limit_case(name, w, VectorXd());      // missing (jerk may be empty)
  }
  auto option_case = [&](const std::string& field, StatusCode code, TimeOptimalOptions o) {
    cases.push_back({field, code, good, o});
  };
  for (int n : {-5, 0, 1}) option_case("grid_intervals", StatusCode::kInvalidArgument, Options(n));
  option_case("grid_intervals", StatusCode::kResourceExhausted,
              Options(TimeOptimalOptions::kMaxGridIntervals + 1));
  option_case("start_path_speed", StatusCode::kInvalidArgument, Options(100, -1.0, 0.0));
  option_case("start_path_speed", StatusCode::kInvalidArgument, Options(100, nan, 0.0));
  option_case("end_path_speed", StatusCode::kInvalidArgument, Options(100, 0.0, inf));
  TimeOptimalOptions o = Options(100);
  o.check_points_per_piece = -1;
  option_case("check_points_per_piece", StatusCode::kInvalidArgument, o);
  o.check_points_per_piece = 65;
  option_case("check_points_per_piece", StatusCode::kInvalidArgument, o);

  for (const Case& c : cases) {
    const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, c.limits, c.options);
    EXPECT_THAT(r, IsErrorWithField(c.code, c.field));
    if (!r.ok()) std::cout << r.status().ToString() << "\n";
  }
  EXPECT_THAT(TimeOptimalScaling(nullptr, good, Options(100)),
              IsErrorWithField(StatusCode::kInvalidArgument, "path"));
  const StatusOr<TimeOptimalTrajectory> wrong_count =
      TimeOptimalScaling(testing::LinePath(Vec({0.0, 0.0}), Vec({1.0, 1.0})), good, Options(10));
  ASSERT_FALSE(wrong_count.ok());
  EXPECT_EQ(wrong_count.status().message(), "expected 2 entries, got 3");
  // The bounds of the grid are accepted.
  EXPECT_THAT(TimeOptimalScaling(path, good, Options(2)), IsOk());
}

// Limits at the ends of the double range give finite answers or errors naming the field, never
// NaN, infinity or a crash.
TEST(TimeOptimalBadInput, ExtremeLimitsGiveFiniteAnswersOrNamedErrors) {
  const auto path = testing::RandomTrigPath(3, 2, 17);
  const VectorXd one = Vec({1.0, 1.0, 1.0});
  // Huge velocity limits: acceleration-limited, the same as with merely large ones.
  const StatusOr<TimeOptimalTrajectory> huge =
      TimeOptimalScaling(path, Limits(1e200 * one, one), Options(200));
  const StatusOr<TimeOptimalTrajectory> large =
      TimeOptimalScaling(path, Limits(1e6 * one, one), Options(200));
  ASSERT_THAT(huge, IsOk());
  ASSERT_THAT(large, IsOk());
  EXPECT_EQ(huge->outcome, TimeOptimalOutcome::kOptimal) << huge->message;
  EXPECT_DOUBLE_EQ(huge->duration, large->duration);
  // Tiny ones: ṡ² underflows.
  EXPECT_THAT(TimeOptimalScaling(path, Limits(1e-200 * one, one), Options(200)),
              IsErrorWithField(StatusCode::kInvalidArgument, "max_velocity"));
  // Tiny accelerations: finite (if absurd) durations, or the named error.
  for (double a : {1e-30, 1e-300}) {
    const StatusOr<TimeOptimalTrajectory> r =
        TimeOptimalScaling(path, Limits(one, a * one), Options(200));
    if (r.ok()) {
      EXPECT_TRUE(std::isfinite(r->duration)) << a;
    } else {
      EXPECT_THAT(r, IsErrorWithField(StatusCode::kInvalidArgument, "max_acceleration")) << a;
    }
  }
  // Jerk limits far above and far below the others.
  for (double j : {1e300, 1e-6}) {
    const StatusOr<TimeOptimalTrajectory> r =
        TimeOptimalScaling(path, Limits(one, one, j * one), Options(200));
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->outcome, TimeOptimalOutcome::kJerkLimited) << r->message;
    EXPECT_TRUE(std::isfinite(r->duration));
    EXPECT_GE(r->jerk_slowdown, 1.0);
    EXPECT_LE(r->peaks.jerk, 1.0 + 1e-9);
    EXPECT_LE(r->peaks.acceleration, 1.0 + 1e-9);
    const StatusOr<std::vector<TimeOptimalSample>> samples = r->Sample(Sampling::Count(101));
    ASSERT_THAT(samples, IsOk());
    for (const TimeOptimalSample& x : *samples) {
      ASSERT_TRUE(x.qd.allFinite() && x.qdd.allFinite() && x.qddd.allFinite());
    }
    std::cout << "j = " << j << ": " << r->message << "\n";
  }
}

// Cancellation and deadlines are outcomes without a trajectory, reached within a few ms.
TEST(TimeOptimalStop, CancelAndDeadlineAreOutcomes) {
  const auto path = testing::RandomTrigPath(7, 3, 20261213);
  for (bool jerk : {false, true}) {
    const KinematicLimits limits = jerk ? SevenJointLimits() : WithoutJerk(SevenJointLimits());
    StopSignal cancelled;
    cancelled.RequestCancel();
    TimeOptimalOptions options = Options(20000);
    options.stop = &cancelled;
    StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(path, limits, options);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->outcome, TimeOptimalOutcome::kCancelled) << r->message;
    EXPECT_FALSE(r->has_trajectory());
    EXPECT_TRUE(std::isnan(r->duration));
    // A deadline that passes during the solve (the whole solve takes ~10 ms without jerk limits
    // and ~1 s with at N = 100000).
    StopSignal deadline;
    deadline.set_deadline(StopSignal::Clock::now() + std::chrono::milliseconds(2));
    options = Options(100000);
    options.stop = &deadline;
    const auto t0 = std::chrono::steady_clock::now();
    r = TimeOptimalScaling(path, limits, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->outcome, TimeOptimalOutcome::kDeadline) << r->message;
    EXPECT_FALSE(r->has_trajectory());
    EXPECT_LT(seconds, 0.5) << r->message;
    std::cout << (jerk ? "jerk: " : "") << r->message << " after " << seconds << " s\n";
    if (jerk) {
      // A poll that says stop on its 20th call: past the grid and the first optimum (2 + 4 checks
      // at N = 10000), inside the refinement.
      StopSignal polled;
      int calls = 0;
      polled.set_cancel_poll([&calls] { return ++calls >= 20; }, std::chrono::nanoseconds(0));
      options = Options(10000);
      options.stop = &polled;
      r = TimeOptimalScaling(path, limits, options);
      ASSERT_THAT(r, IsOk());
      EXPECT_EQ(r->outcome, TimeOptimalOutcome::kCancelled) << r->message;
      EXPECT_EQ(r->message, "cancelled during the jerk refinement");
    }
    // An unused signal changes nothing.
    StopSignal idle;
    options = Options(500);
    options.stop = &idle;
    const StatusOr<TimeOptimalTrajectory> with = TimeOptimalScaling(path, limits, options);
    const StatusOr<TimeOptimalTrajectory> without = TimeOptimalScaling(path, limits, Options(500));
    ASSERT_THAT(with, IsOk());
    ASSERT_THAT(without, IsOk());
    EXPECT_EQ(with->duration, without->duration);
  }
}

TEST(TimeOptimalOptions, DefaultsAreValid) { EXPECT_THAT(TimeOptimalOptions().Validate(), IsOk()); }

// A path whose derivatives are not finite somewhere is a failed precondition, not a crash.
class BrokenPath final : public GeometricPath {
 public:
  int dim() const override { return 2; }
  void Evaluate(double s, VectorXd* q, VectorXd* dq, VectorXd* ddq) const override {
    const double bad = s > 0.5 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    if (q) *q = Vec({s, bad});
    if (dq) *dq = Vec({1.0, bad});
    if (ddq) *ddq = Vec({0.0, 0.0});
  }
};

TEST(TimeOptimalBadInput, NonFinitePathIsAFailedPrecondition) {
  const StatusOr<TimeOptimalTrajectory> r = TimeOptimalScaling(
      std::make_shared<BrokenPath>(), Limits(Vec({1.0, 1.0}), Vec({1.0, 1.0})), Options(100));
  EXPECT_THAT(r, IsErrorWithField(StatusCode::kFailedPrecondition, "path"));
}

TEST(TimeOptimalSampling, ErrorsNameTheTime) {
  const auto path = testing::LinePath(Vec({0.0}), Vec({1.0}));
  const StatusOr<TimeOptimalTrajectory> r =
      TimeOptimalScaling(path, Limits(Vec({1.0}), Vec({1.0})), Options(100));
  ASSERT_THAT(r, IsOk());
  EXPECT_THAT(r->SampleAt(std::numeric_limits<double>::quiet_NaN()),
              IsErrorWithField(StatusCode::kInvalidArgument, "t"));
  EXPECT_THAT(r->SampleAt(-0.1), IsErrorWithField(StatusCode::kOutOfRange, "t"));
  EXPECT_THAT(r->SampleAt(r->duration * 1.01), IsErrorWithField(StatusCode::kOutOfRange, "t"));
  EXPECT_THAT(r->SampleAt(r->duration * (1 + 1e-14)), IsOk());  // rounding is clamped
  EXPECT_THAT(r->SampleAt(std::vector<double>{0.0, 0.5, -1.0}),
              IsErrorWithField(StatusCode::kOutOfRange, "times[2]"));
  EXPECT_THAT(r->Sample(Sampling::Count(1)),
              IsErrorWithField(StatusCode::kInvalidArgument, "sampling.count"));
  const StatusOr<std::vector<TimeOptimalSample>> samples = r->Sample(Sampling::Step(0.01));
  ASSERT_THAT(samples, IsOk());
  EXPECT_EQ(samples->back().t, r->duration);
  EXPECT_NEAR(samples->back().s, 1.0, 1e-12);
}

}  // namespace
}  // namespace geodesic
