#pragma once
// An independent global reference for two-point geodesics, for tests only: a dense multi-start
// of Newton shooting over initial velocities and wrap-around images. It uses core's public
// initial-value integrator (Shoot) and nothing of the two-point solver.
//
//   1. L_max: the length of the joint-space straight line to the nearest image of q1 (Gauss–
//      Legendre, 8 points on each of 64 pieces). The shortest geodesic over all images is no
//      longer, so its initial velocity v0 (|v0|_g(q0) = its length) lies in the ball
//      |v|_g(q0) <= L_max.
//   2. The exponential map over that ball: for each of `directions` g(q0)-unit directions u
//      (a circle for n = 2, a Fibonacci sphere for n = 3), ONE unit-speed shot to t = L_max
//      sampled at `radii` equally spaced times gives exp(r u) for every r (the geodesic with
//      q'(0) = r u over s in [0, 1] is the unit-speed one over [0, r]). Each sample is scored by
//      its distance to the nearest image q1 + 2πk of q1 (periodic joints).
//   3. Newton shooting, with a central-difference Jacobian (n + 1... 2n shots per iteration at
//      rtol 1e-12), towards that image from every grid point that is a local minimum of the score
//      (over its radius and direction neighbours) and from the `best` lowest-scoring points.
//   4. Every converged v0 is re-shot at rtol 1e-13; those landing within 1e-10 are kept, distinct
//      by (k, v0), shortest first.
// Slow but thorough: its cost is dominated by step 3.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "geodesic/metric.h"
#include "geodesic/shooting.h"

namespace geodesic::testing {

struct ReferenceGeodesic {
  double length = 0.0;
  std::vector<int> wrap;
  VectorXd v0;
  double residual = 0.0;
};

struct ReferenceOptions {
  int directions = 360;    ///< on the g(q0)-unit sphere
  int radii = 64;          ///< samples per direction over (0, L_max]
  int best = 120;          ///< lowest-scoring grid points always tried
  double max_score = 1.5;  ///< local minima scoring above this (rad) are not tried
};

struct ReferenceResult {
  std::vector<ReferenceGeodesic> geodesics;  ///< distinct, shortest first
  double l_max = 0.0;
  int newton_starts = 0;
  long shots = 0;
  double seconds = 0.0;
};

namespace reference_internal {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline double kInf() { return std::numeric_limits<double>::infinity(); }

inline StatusOr<VectorXd> EndPoint(const Metric& metric, const VectorXd& q0, const VectorXd& v,
                                   double rtol, long* shots) {
  ++*shots;
  ShootingSettings s;
  s.rtol = rtol;
  s.atol = rtol * 1e-2;
  s.max_steps = 200'000;
  StatusOr<ShootingResult> r = Shoot(metric, {q0, v, 1.0, Sampling::Count(2)}, s);
  if (!r.ok()) return r.status();
  if (r->outcome != ShootingOutcome::kCompleted) {
    return FailedPreconditionError("", "shot did not complete");
  }
  return r->samples.back().q;
}

// Joint-space straight-line length from a to b.
inline double StraightLength(const Metric& metric, const VectorXd& a, const VectorXd& b) {
  static constexpr double kX[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                   0.9602898564975363};
  static constexpr double kW[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                   0.1012285362903763};
  constexpr int kPieces = 64;
  const VectorXd d = b - a;
  MetricEval eval;
  eval.Resize(metric.dim(), 0);
  double length = 0.0;
  for (int p = 0; p < kPieces; ++p) {
    const double mid = (p + 0.5) / kPieces, half = 0.5 / kPieces;
    for (int i = 0; i < 4; ++i) {
      for (double sign : {-1.0, 1.0}) {
        metric.Evaluate(a + (mid + sign * half * kX[i]) * d, 0, &eval);
        length += half * kW[i] * std::sqrt(d.dot(eval.g * d));
      }
    }
  }
  return length;
}

inline std::vector<int> NearestImage(const VectorXd& x, const VectorXd& q1,
                                     const std::vector<bool>& periodic) {
  std::vector<int> k(static_cast<size_t>(x.size()), 0);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (periodic[static_cast<size_t>(i)]) {
      k[static_cast<size_t>(i)] = static_cast<int>(std::round((x[i] - q1[i]) / kTwoPi));
    }
  }
  return k;
}

inline VectorXd Image(const VectorXd& q1, const std::vector<int>& k) {
  VectorXd t = q1;
  for (Eigen::Index i = 0; i < q1.size(); ++i) t[i] += kTwoPi * k[static_cast<size_t>(i)];
  return t;
}

// Unit directions in R^n (n = 2 or 3), deterministic.
inline std::vector<VectorXd> Directions(int n, int count) {
  std::vector<VectorXd> out;
  if (n == 2) {
    for (int j = 0; j < count; ++j) {
      const double a = kTwoPi * (j + 0.5) / count;
      VectorXd u(2);
      u << std::cos(a), std::sin(a);
      out.push_back(u);
    }
    return out;
  }
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int j = 0; j < count; ++j) {
    const double z = 1.0 - 2.0 * (j + 0.5) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    VectorXd u(3);
    u << r * std::cos(golden * j), r * std::sin(golden * j), z;
    out.push_back(u);
  }
  return out;
}

// Newton shooting towards `target` with a central-difference Jacobian.
inline bool Newton(const Metric& metric, const VectorXd& q0, const VectorXd& target, VectorXd v,
                   long* shots, VectorXd* v_out) {
  const int n = static_cast<int>(q0.size());
  constexpr double kRtol = 1e-12;
  StatusOr<VectorXd> end = EndPoint(metric, q0, v, kRtol, shots);
  if (!end.ok()) return false;
  VectorXd r = *end - target;
  double norm = r.lpNorm<Eigen::Infinity>();
  for (int it = 0; it < 40 && norm > 1e-11; ++it) {
    MatrixXd jac(n, n);
    const double h = 1e-6 * (1.0 + v.lpNorm<Eigen::Infinity>());
    for (int j = 0; j < n; ++j) {
      VectorXd vp = v, vm = v;
      vp[j] += h;
      vm[j] -= h;
      StatusOr<VectorXd> ep = EndPoint(metric, q0, vp, kRtol, shots);
      StatusOr<VectorXd> em = EndPoint(metric, q0, vm, kRtol, shots);
      if (!ep.ok() || !em.ok()) return false;
      jac.col(j) = (*ep - *em) / (2.0 * h);
    }
    const Eigen::FullPivLU<MatrixXd> lu(jac);
    if (!lu.isInvertible()) return false;
    VectorXd step = -lu.solve(r);
    // Damped: halve until the residual decreases.
    bool improved = false;
    for (int halving = 0; halving < 12 && !improved; ++halving) {
      StatusOr<VectorXd> trial = EndPoint(metric, q0, v + step, kRtol, shots);
      if (trial.ok()) {
        const VectorXd rt = *trial - target;
        if (rt.lpNorm<Eigen::Infinity>() < norm) {
          v += step;
          r = rt;
          norm = rt.lpNorm<Eigen::Infinity>();
          improved = true;
        }
      }
      step *= 0.5;
    }
    if (!improved) return false;
  }
  *v_out = v;
  return norm <= 1e-11;
}

}  // namespace reference_internal

/// Every geodesic from q0 to an image of q1 (periodic joints wrap) that the dense search finds,
/// shortest first. Needs a metric definite everywhere along the shots (kinetic, combined).
inline ReferenceResult DenseReference(const Metric& metric, const VectorXd& q0, const VectorXd& q1,
                                      const std::vector<bool>& periodic,
                                      const ReferenceOptions& options = {}) {
  using namespace reference_internal;
  const auto t0 = std::chrono::steady_clock::now();
  const int n = metric.dim();
  ReferenceResult out;
  out.l_max = StraightLength(metric, q0, Image(q1, NearestImage(q0, q1, periodic)));
  MetricEval eval;
  eval.Resize(n, 0);
  metric.Evaluate(q0, 0, &eval);
  // v = L⁻ᵀ w has |v|_g = |w| for g = L Lᵀ.
  const Eigen::LLT<MatrixXd> llt(eval.g);
  const MatrixXd l_inv_t = llt.matrixU().solve(MatrixXd::Identity(n, n));

  const std::vector<VectorXd> dirs = Directions(n, options.directions);
  const int radii = options.radii;
  // score[j][i]: distance of exp(r_i u_j) to its nearest image of q1; inf where the shot failed.
  std::vector<std::vector<double>> score(dirs.size(), std::vector<double>(radii + 1, kInf()));
  std::vector<std::vector<std::vector<int>>> image(dirs.size(),
                                                   std::vector<std::vector<int>>(radii + 1));
  ShootingSettings s;
  s.rtol = 1e-10;
  s.atol = 1e-12;
  s.max_steps = 200'000;
  for (size_t j = 0; j < dirs.size(); ++j) {
    const VectorXd u = l_inv_t * dirs[j];
    ++out.shots;
    StatusOr<ShootingResult> shot =
        Shoot(metric, {q0, u, out.l_max, Sampling::Count(radii + 1)}, s);
    if (!shot.ok()) continue;
    for (size_t i = 1; i < shot->samples.size(); ++i) {
      const VectorXd& x = shot->samples[i].q;
      image[j][i] = NearestImage(x, q1, periodic);
      score[j][i] = (x - Image(q1, image[j][i])).norm();
    }
  }
  // Starts: local minima of the score, and the lowest-scoring points.
  struct GridPoint {
    double score;
    size_t j;
    int i;
  };
  std::vector<GridPoint> points;
  for (size_t j = 0; j < dirs.size(); ++j) {
    for (int i = 1; i <= radii; ++i) points.push_back({score[j][static_cast<size_t>(i)], j, i});
  }
  std::vector<GridPoint> starts;
  // Neighbours in direction: for n = 2 the circle; for n = 3 the 8 nearest sphere points.
  std::vector<std::vector<size_t>> near(dirs.size());
  for (size_t j = 0; j < dirs.size(); ++j) {
    std::vector<std::pair<double, size_t>> by;
    for (size_t m = 0; m < dirs.size(); ++m) {
      if (m != j) by.push_back({(dirs[m] - dirs[j]).squaredNorm(), m});
    }
    std::partial_sort(by.begin(), by.begin() + std::min<size_t>(by.size(), n == 2 ? 2 : 8),
                      by.end());
    for (size_t m = 0; m < std::min<size_t>(by.size(), n == 2 ? 2 : 8); ++m)
      near[j].push_back(by[m].second);
  }
  for (const GridPoint& p : points) {
    if (!(p.score <= options.max_score)) continue;
    bool minimum = true;
    for (int di = -1; di <= 1 && minimum; ++di) {
      const int i = p.i + di;
      if (i < 1 || i > radii) continue;
      if (di != 0 && score[p.j][static_cast<size_t>(i)] < p.score) minimum = false;
      for (size_t m : near[p.j]) {
        if (score[m][static_cast<size_t>(i)] < p.score) minimum = false;
      }
    }
    if (minimum) starts.push_back(p);
  }
  std::sort(points.begin(), points.end(),
            [](const GridPoint& a, const GridPoint& b) { return a.score < b.score; });
  for (int b = 0; b < std::min<int>(options.best, static_cast<int>(points.size())); ++b) {
    starts.push_back(points[static_cast<size_t>(b)]);
  }
  for (const GridPoint& p : starts) {
    if (!std::isfinite(p.score)) continue;
    ++out.newton_starts;
    const double r = out.l_max * p.i / radii;
    const std::vector<int>& k = image[p.j][static_cast<size_t>(p.i)];
    VectorXd v0;
    if (!Newton(metric, q0, Image(q1, k), r * (l_inv_t * dirs[p.j]), &out.shots, &v0)) continue;
    StatusOr<VectorXd> check = EndPoint(metric, q0, v0, 1e-13, &out.shots);
    if (!check.ok()) continue;
    const double residual = (*check - Image(q1, k)).lpNorm<Eigen::Infinity>();
    if (!(residual <= 1e-10)) continue;
    ReferenceGeodesic g{std::sqrt(v0.dot(eval.g * v0)), k, v0, residual};
    bool seen = false;
    for (const ReferenceGeodesic& other : out.geodesics) {
      seen = seen || (other.wrap == g.wrap && (other.v0 - g.v0).lpNorm<Eigen::Infinity>() <=
                                                  1e-6 * (1.0 + g.v0.lpNorm<Eigen::Infinity>()));
    }
    if (!seen) out.geodesics.push_back(std::move(g));
  }
  std::sort(
      out.geodesics.begin(), out.geodesics.end(),
      [](const ReferenceGeodesic& a, const ReferenceGeodesic& b) { return a.length < b.length; });
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace geodesic::testing
