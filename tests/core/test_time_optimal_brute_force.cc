// Brute-force checks of the time-optimal scaling, independent of its closed-form LP:
//  - the two-variable stage LP (largest and smallest x, u-interval) against enumeration of all
//    vertices of random polygons;
//  - the whole velocity/acceleration profile against a dynamic program over a lattice of ṡ²
//    values that tries every transition: TOPP-RA's profile must be the pointwise largest
//    feasible one (sandwiched between the lattice optimum under the exact limits and under
//    slightly relaxed ones).

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/test_util.h"
#include "core/time_optimal_test_util.h"
#include "geodesic/time_optimal.h"
#include "timing/stage_lp.h"

namespace geodesic {
namespace {

using testing::IsOk;
using testing::Vec;

// Half-planes α·u + β·x <= γ, kept raw for the enumeration.
struct HalfPlanes {
  std::vector<double> a, b, g;
  void Add(double alpha, double beta, double gamma) {
    a.push_back(alpha);
    b.push_back(beta);
    g.push_back(gamma);
  }
  int size() const { return static_cast<int>(a.size()); }
  double alpha(int j) const { return a[j]; }
  double beta(int j) const { return b[j]; }
  double gamma(int j) const { return g[j]; }
  internal::StageLines Lines() const {
    internal::StageLines lines;
    for (int j = 0; j < size(); ++j) lines.Add(a[j], b[j], g[j]);
    return lines;
  }
};

struct Brute {
  bool feasible = false;
  double xmax = -std::numeric_limits<double>::infinity();
  double xmin = std::numeric_limits<double>::infinity();
};

bool Satisfies(const HalfPlanes& h, double u, double x, double tol) {
  for (int j = 0; j < h.size(); ++j) {
    const double lhs = h.alpha(j) * u + h.beta(j) * x;
    const double scale = std::abs(h.alpha(j) * u) + std::abs(h.beta(j) * x) + std::abs(h.gamma(j));
    if (lhs > h.gamma(j) + tol * (scale + 1.0)) return false;
  }
  return true;
}

// Every pairwise intersection of the boundary lines; the feasible ones are the vertices.
Brute Enumerate(const HalfPlanes& h) {
  Brute b;
  for (int i = 0; i < h.size(); ++i) {
    for (int j = i + 1; j < h.size(); ++j) {
      const double det = h.alpha(i) * h.beta(j) - h.alpha(j) * h.beta(i);
      if (std::abs(det) < 1e-12) continue;
      const double u = (h.gamma(i) * h.beta(j) - h.gamma(j) * h.beta(i)) / det;
      const double x = (h.alpha(i) * h.gamma(j) - h.alpha(j) * h.gamma(i)) / det;
      if (!Satisfies(h, u, x, 1e-10)) continue;
      b.feasible = true;
      b.xmax = std::max(b.xmax, x);
      b.xmin = std::min(b.xmin, x);
    }
  }
  return b;
}

TEST(StageLp, ExtremeXMatchesVertexEnumeration) {
  std::mt19937_64 rng = testing::SeededRng(424242);
  std::uniform_real_distribution<double> coef(-1.0, 1.0), rhs(-0.3, 1.0);
  std::uniform_int_distribution<int> count(1, 14);
  std::bernoulli_distribution vertical(0.15);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    HalfPlanes h;
    // A box |u| <= 3, |x| <= 2 keeps every polygon bounded.
    h.Add(1.0, 0.0, 3.0);
    h.Add(-1.0, 0.0, 3.0);
    h.Add(0.0, 1.0, 2.0);
    h.Add(0.0, -1.0, 2.0);
    const int m = count(rng);
    for (int j = 0; j < m; ++j) h.Add(vertical(rng) ? 0.0 : coef(rng), coef(rng), rhs(rng));
    const Brute b = Enumerate(h);
    double xmax = 0.0, xmin = 0.0;
    const internal::StageLines lines = h.Lines();
    const bool has_max = internal::ExtremeX(lines, +1, &xmax);
    const bool has_min = internal::ExtremeX(lines, -1, &xmin);
    if (b.feasible && b.xmax - b.xmin < 1e-7) continue;  // a sliver: either answer is right
    ASSERT_EQ(has_max, b.feasible) << "trial " << trial;
    ASSERT_EQ(has_min, b.feasible) << "trial " << trial;
    if (!b.feasible) {
      ++infeasible;
      continue;
    }
    ++feasible;
    EXPECT_NEAR(xmax, b.xmax, 1e-9) << "trial " << trial;
    EXPECT_NEAR(xmin, b.xmin, 1e-9) << "trial " << trial;
    // At the extremes the u-interval is (almost) a point inside the polygon.
    internal::UBounds ub = internal::UInterval(lines, xmax);
    EXPECT_LE(ub.lo, ub.hi + 1e-9) << "trial " << trial;
    EXPECT_TRUE(Satisfies(h, internal::LargestU(ub), xmax, 1e-9)) << "trial " << trial;
    // Inside, the interval is exactly where the constraints with u hold.
    const double x = 0.5 * (b.xmin + b.xmax);
    ub = internal::UInterval(lines, x);
    const double lo = ub.lo, hi = ub.hi;
    ASSERT_LE(lo, hi);
    EXPECT_TRUE(Satisfies(h, lo, x, 1e-12));
    EXPECT_TRUE(Satisfies(h, hi, x, 1e-12));
    EXPECT_FALSE(Satisfies(h, lo - 1e-6, x, 0.0));
    EXPECT_FALSE(Satisfies(h, hi + 1e-6, x, 0.0));
  }
  std::cout << feasible << " feasible and " << infeasible << " empty polygons\n";
  EXPECT_GT(feasible, 1000);
  EXPECT_GT(infeasible, 100);
}

// ---------------------------------------------------------------------------------------------
// The profile against a dynamic program over x-levels 0, h, 2h, ...: a transition from x_a at s_k
// to x_b at s_{k+1} is allowed when the constant u = (x_b − x_a)/(2Δs) meets every limit at both
// ends of the interval (the interpolation scheme, written here from its definition), with the
// limits relaxed by (1 + eps). Rounding an exactly feasible profile down to the lattice moves u by
// less than h/Δs and q''x by less than |q''|h, so with (max|q'|·N + max|q''|)·h <= eps·a every
// exactly feasible profile has a lattice neighbour at most h below it, and every lattice profile
// meets the relaxed limits.
struct Lattice {
  std::vector<double> largest;  ///< per grid point, the largest level on some lattice profile
  double fastest = 0.0;  ///< the least duration Σ 2Δs/(ṡ_k + ṡ_{k+1}) of a lattice profile
};

Lattice LatticeOptimum(const testing::AnalyticPath& path, const KinematicLimits& lim, int N,
                       double h, int levels, double eps) {
  const int n = path.dim();
  const double ds = 1.0 / N;
  std::vector<VectorXd> d1(N + 1), d2(N + 1);
  for (int k = 0; k <= N; ++k) {
    d1[k] = path.Derivative(1, static_cast<double>(k) / N);
    d2[k] = path.Derivative(2, static_cast<double>(k) / N);
  }
  auto ok_at = [&](int k, double x, double u) {
    for (int i = 0; i < n; ++i) {
      const double v = lim.max_velocity[i], a = lim.max_acceleration[i];
      if (d1[k][i] * d1[k][i] * x > v * v * (1.0 + eps)) return false;
      if (std::abs(d1[k][i] * u + d2[k][i] * x) > a * (1.0 + eps)) return false;
    }
    return true;
  };
  auto step = [&](int k, int a, int b) {
    const double xa = a * h, xb = b * h, u = (xb - xa) / (2.0 * ds);
    return ok_at(k, xa, u) && ok_at(k + 1, xb, u);
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> time(N + 1, std::vector<double>(levels, inf));
  std::vector<std::vector<char>> bwd(N + 1, std::vector<char>(levels, 0));
  time[0][0] = 0.0;
  for (int k = 0; k < N; ++k) {
    for (int a = 0; a < levels; ++a) {
      if (time[k][a] == inf) continue;
      for (int b = 0; b < levels; ++b) {
        if (a + b == 0 || !step(k, a, b)) continue;
        const double dt = 2.0 * ds / (std::sqrt(a * h) + std::sqrt(b * h));
        time[k + 1][b] = std::min(time[k + 1][b], time[k][a] + dt);
      }
    }
  }
  bwd[N][0] = 1;
  for (int k = N - 1; k >= 0; --k) {
    for (int a = 0; a < levels; ++a) {
      for (int b = 0; b < levels && !bwd[k][a]; ++b) {
        if (bwd[k + 1][b] && step(k, a, b)) bwd[k][a] = 1;
      }
    }
  }
  Lattice out;
  out.largest.assign(N + 1, -1.0);
  for (int k = 0; k <= N; ++k) {
    for (int a = 0; a < levels; ++a) {
      if (time[k][a] < inf && bwd[k][a]) out.largest[k] = a * h;
    }
  }
  out.fastest = time[N][0];
  return out;
}

struct LatticeCase {
  std::shared_ptr<testing::AnalyticPath> path;
  KinematicLimits limits;
  int N;
  double eps, max_d1, max_d2, x_top;
};

struct Compared {
  Lattice lattice;
  StatusOr<TimeOptimalTrajectory> exact = InternalError("unset");
  StatusOr<TimeOptimalTrajectory> relaxed = InternalError("unset");
  double h = 0.0;
};

Compared Compare(const LatticeCase& c) {
  Compared out;
  out.h = c.eps * c.limits.max_acceleration.minCoeff() / (c.max_d1 * c.N + c.max_d2);
  const int levels = static_cast<int>(c.x_top / out.h) + 1;
  TimeOptimalOptions options;
  options.grid_intervals = c.N;
  options.limits_between_grid_points = false;  // the discrete problem the lattice solves
  out.exact = TimeOptimalScaling(c.path, c.limits, options);
  KinematicLimits relaxed = c.limits;
  relaxed.max_velocity *= std::sqrt(1.0 + c.eps);
  relaxed.max_acceleration *= 1.0 + c.eps;
  out.relaxed = TimeOptimalScaling(c.path, relaxed, options);
  out.lattice = LatticeOptimum(*c.path, c.limits, c.N, out.h, levels, c.eps);
  return out;
}

// Where the one-step reach x + 2Δs·U(x) grows with x (2Δs·|q''_i/q'_i| <= 1 for every joint,
// i.e. no joint near a turning point on this grid), the greedy forward pass gives the pointwise
// largest feasible profile: the lattice optimum lies within h below it and below the optimum for
// the relaxed limits.
TEST(TimeOptimalBruteForce, ProfileIsTheLargestFeasibleOne) {
  MatrixXd a = MatrixXd::Zero(2, 1), b = MatrixXd::Zero(2, 2);
  MatrixXd aa = MatrixXd::Zero(2, 2);
  aa(0, 0) = 0.05;  // joint 0: s + 0.05 sin(2πs): q' in [0.69, 1.31], |q''| <= 1.98
  b(1, 1) = 0.04;   // joint 1: 0.6 s + 0.04 cos(3πs): q' in [0.22, 0.98], |q''| <= 3.56
  const auto path = std::make_shared<testing::AnalyticPath>(
      Vec({0.0, 0.0}), Vec({1.0, 0.6}), aa, b, Vec({2 * std::numbers::pi, 3 * std::numbers::pi}));
  KinematicLimits limits;
  limits.max_velocity = Vec({0.8, 0.8});
  limits.max_acceleration = Vec({1.0, 1.0});
  // 2Δs·|q''/q'| <= 2·3.56/0.22/N <= 1 for N >= 33.
  const LatticeCase c{path, limits, 40, 0.05, 1.32, 3.56, 0.7};
  const Compared r = Compare(c);
  ASSERT_THAT(r.exact, IsOk());
  ASSERT_THAT(r.relaxed, IsOk());
  for (int k = 0; k <= c.N; ++k) {
    const double x = r.exact->path_speed[k] * r.exact->path_speed[k];
    const double x_relaxed = r.relaxed->path_speed[k] * r.relaxed->path_speed[k];
    ASSERT_LT(x_relaxed, c.x_top - r.h) << "lattice too short";
    EXPECT_GE(r.lattice.largest[k], x - r.h * (1.0 + 1e-9)) << "k = " << k;
    EXPECT_LE(r.lattice.largest[k], x_relaxed + 1e-12) << "k = " << k;
  }
  // Durations, likewise: the exact profile rounded down to the lattice is a lattice profile, and
  // every lattice profile is feasible for the relaxed limits, whose optimum is the greedy one.
  double rounded = 0.0;
  for (int k = 0; k < c.N; ++k) {
    const double xa = std::floor(std::pow(r.exact->path_speed[k], 2) / r.h) * r.h;
    const double xb = std::floor(std::pow(r.exact->path_speed[k + 1], 2) / r.h) * r.h;
    rounded += 2.0 / c.N / (std::sqrt(xa) + std::sqrt(xb));
  }
  std::cout << "T exact " << r.exact->duration << ", rounded to the lattice " << rounded
            << ", lattice fastest " << r.lattice.fastest << ", relaxed " << r.relaxed->duration
            << "\n";
  EXPECT_LE(r.lattice.fastest, rounded * (1.0 + 1e-12));
  EXPECT_GE(r.lattice.fastest, r.relaxed->duration * (1.0 - 1e-12));
}

// Near a joint's turning point (q'_i -> 0, so |q''_i/q'_i| is large) on a coarse grid, a smaller
// x_k can allow a larger x_{k+1}, and the greedy pass is not exactly optimal for the discretized
// problem. A circle on 16 intervals, where both joints turn: the profile stays feasible (never
// above the lattice's largest under relaxed limits) and its duration is within 2% of the
// lattice's fastest profile (a limitation stated in time_optimal.h; the gap is O(Δs) and local).
TEST(TimeOptimalBruteForce, GreedyPassNearTurningPointsIsCloseToTheDiscreteOptimum) {
  KinematicLimits limits;
  limits.max_velocity = Vec({1.0, 1.0});
  limits.max_acceleration = Vec({1.5, 1.5});
  const double pi = std::numbers::pi;
  const LatticeCase c{testing::CirclePath(0.5, 1.0), limits, 16, 0.02, pi, 2 * pi * pi, 0.3};
  const Compared r = Compare(c);
  ASSERT_THAT(r.exact, IsOk());
  ASSERT_THAT(r.relaxed, IsOk());
  for (int k = 0; k <= c.N; ++k) {
    const double x = r.exact->path_speed[k] * r.exact->path_speed[k];
    EXPECT_LE(x, r.lattice.largest[k] + r.h * (1.0 + 1e-9)) << "k = " << k;
  }
  std::cout << "T greedy " << r.exact->duration << ", lattice fastest " << r.lattice.fastest
            << " (relaxed limits: " << r.relaxed->duration << ")\n";
  EXPECT_LE(r.exact->duration, 1.02 * r.lattice.fastest);
}

}  // namespace
}  // namespace geodesic
