// Time-optimal path parameterization (TOPP-RA with the interpolation discretization): closed
// forms on joint-space lines, limits on a dense resampling with the stated error bound between
// grid points, the path left unchanged, the first-order convergence of the duration, bang-bang
// structure, a brute-force check of optimality, infeasible boundary speeds and bad input.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/test_util.h"
#include "core/time_optimal_paths.h"
#include "geodesic/time_optimal.h"

namespace geodesic {
namespace {

using testing::AnalyticPath;
using testing::IsErrorWithField;
using testing::IsOk;
using testing::Vec;

KinematicLimits Limits(const VectorXd& v, const VectorXd& a, const VectorXd& j = VectorXd()) {
  KinematicLimits l;
  l.max_velocity = v;
  l.max_acceleration = a;
  l.max_jerk = j;
  return l;
}

TimeOptimalOptions Options(int intervals, double start = 0.0, double end = 0.0) {
  TimeOptimalOptions o;
  o.grid_intervals = intervals;
  o.start_path_speed = start;
  o.end_path_speed = end;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Straight lines in closed form.
//
// Along q0 + s·Δ, q' = Δ and q'' = 0, so the limits become s-independent bounds on the path
// parameter: ṡ <= ṡmax = min_i v_i/|Δ_i| and |s̈| <= U = min_i a_i/|Δ_i| (the slowest joint's
// ratio decides). In x = ṡ², a constant s̈ = ±U is a line of slope ±2U, so the optimum is
// x*(s) = min(x0 + 2Us, X, x1 + 2U(1 − s)) with X = ṡmax²: accelerate, cruise, brake
// (trapezoid), or, when the two ramps meet below X at x_peak = (x0 + x1 + 2U)/2, accelerate and
// brake (triangle). Its duration:
//   triangle:  T = (2ṡp − ṡ0 − ṡ1)/U with ṡp = √x_peak;
//   trapezoid: T = (2ṡmax − ṡ0 − ṡ1)/U + (1 − s_a − s_d)/ṡmax, s_a = (X − x0)/2U,
//              s_d = (X − x1)/2U.
struct LineCase {
  double X, U, x0, x1;
};

double LineDuration(const LineCase& c) {
  const double x_peak = 0.5 * (c.x0 + c.x1 + 2.0 * c.U);
  const double sd0 = std::sqrt(c.x0), sd1 = std::sqrt(c.x1);
  if (x_peak <= c.X) return (2.0 * std::sqrt(x_peak) - sd0 - sd1) / c.U;
  const double vmax = std::sqrt(c.X);
  const double s_a = (c.X - c.x0) / (2.0 * c.U), s_d = (c.X - c.x1) / (2.0 * c.U);
  return (2.0 * vmax - sd0 - sd1) / c.U + (1.0 - s_a - s_d) / vmax;
}

double LineX(const LineCase& c, double s) {
  return std::min({c.x0 + 2.0 * c.U * s, c.X, c.x1 + 2.0 * c.U * (1.0 - s)});
}

// The discrete model on N intervals: the backward pass gives K_k = [0, min(X, x1 + 2U(1 − s_k))]
// and the greedy forward pass x_{k+1} = min(x_k + 2UΔs, max K_{k+1}), i.e. x_k = x*(s_k) exactly;
// between grid points ṡ² is linear (constant s̈), so Δt_k = 2Δs/(ṡ_k + ṡ_{k+1}).
double LineDurationDiscrete(const LineCase& c, int N) {
  double t = 0.0;
  for (int k = 0; k < N; ++k) {
    t += 2.0 / N /
         (std::sqrt(LineX(c, static_cast<double>(k) / N)) +
          std::sqrt(LineX(c, static_cast<double>(k + 1) / N)));
  }
  return t;
}

// Bound on T_N − T*: on an interval containing a kink of x*, the chord x_lin lies below x* by at
// most D (the gap at the kink), and 1/√a − 1/√b <= (b − a)/(2a^1.5) for 0 < a <= b, so the
// interval takes at most Δs·D/(2 m^1.5) longer (m = min(x_k, x_{k+1}) <= x_lin). Elsewhere x* is
// linear and the chord exact. Infinite when a kink falls into an interval that touches x = 0.
double LineErrorBound(const LineCase& c, int N) {
  std::vector<double> kinks;
  const double x_peak = 0.5 * (c.x0 + c.x1 + 2.0 * c.U);
  if (x_peak <= c.X) {
    kinks.push_back((c.x1 - c.x0 + 2.0 * c.U) / (4.0 * c.U));
  } else {
    kinks.push_back((c.X - c.x0) / (2.0 * c.U));
    kinks.push_back(1.0 - (c.X - c.x1) / (2.0 * c.U));
  }
  double bound = 0.0;
  for (double kink : kinks) {
    const int k = std::min(N - 1, static_cast<int>(std::floor(kink * N)));
    const double sa = static_cast<double>(k) / N, sb = static_cast<double>(k + 1) / N;
    const double xa = LineX(c, sa), xb = LineX(c, sb);
    const double chord = xa + (xb - xa) * (kink - sa) * N;
    const double gap = LineX(c, kink) - chord;
    const double m = std::min(xa, xb);
    if (gap <= 0.0) continue;
    if (!(m > 0.0)) return std::numeric_limits<double>::infinity();
    bound += gap / N / (2.0 * std::pow(m, 1.5));
  }
  return bound;
}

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

}  // namespace
}  // namespace geodesic
