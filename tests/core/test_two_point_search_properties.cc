// Properties of the two-point global search that need no stored reference:
//   - a flat metric on a torus (g = A constant, every joint periodic): the geodesics are the
//     straight lines to the images q1 + 2πk and the shortest is min_k √(ΔₖᵀAΔₖ), found here by
//     brute force over k. With a skewed A the shortest image is not the per-joint nearest one;
//   - on the 3R combined metric, pairs where the local answer is a longer geodesic than the one
//     multi_start finds: every geodesic the search reports is re-shot independently (it reaches
//     its image of q1, its metric speed is constant along the way and equals its length);
//   - the same answer, bit for bit, on 1, 2 and 8 threads.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/test_util.h"
#include "core/two_point_search_pairs.h"
#include "geodesic/executor.h"
#include "geodesic/shooting.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

using testing::ConstantMetric;
using testing::IsOk;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

TwoPointProblem TorusProblem(int n, const VectorXd& q0, const VectorXd& q1) {
  TwoPointProblem p;
  p.q0 = q0;
  p.q1 = q1;
  p.nodes = 64;
  p.limits = JointLimits::Unbounded(n, true);
  p.sampling.reset();
  return p;
}

struct FlatTruth {
  double length = std::numeric_limits<double>::infinity();
  std::vector<std::int64_t> wrap;
};

// min over k in [-4, 4]^n of |q1 + 2πk − q0|_A.
FlatTruth BruteForce(const MatrixXd& a, const VectorXd& q0, const VectorXd& q1) {
  const int n = static_cast<int>(q0.size());
  FlatTruth best;
  std::vector<std::int64_t> k(static_cast<size_t>(n), -4);
  for (;;) {
    VectorXd d = q1 - q0;
    for (int i = 0; i < n; ++i) d[i] += kTwoPi * static_cast<double>(k[static_cast<size_t>(i)]);
    const double l = std::sqrt(d.dot(a * d));
    if (l < best.length) best = {l, k};
    int i = 0;
    while (i < n && ++k[static_cast<size_t>(i)] > 4) k[static_cast<size_t>(i++)] = -4;
    if (i == n) break;
  }
  return best;
}

TEST(TwoPointSearchFlatTorus, PicksTheShortestWrapImage) {
  // Eigenvalues 0.05 and 1.95: moving along (1, −1) is cheap, so going round both joints in
  // opposite directions is often shorter than the nearest image.
  MatrixXd a(2, 2);
  a << 1.0, 0.95, 0.95, 1.0;
  const ConstantMetric metric(a);
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
  int not_nearest = 0, local_found = 0;
  constexpr int kPairs = 20;
  for (int t = 0; t < kPairs; ++t) {
    SCOPED_TRACE("pair " + std::to_string(t));
    VectorXd q0(2), q1(2);
    q0 << u(rng), u(rng);
    q1 << u(rng), u(rng);
    const FlatTruth truth = BruteForce(a, q0, q1);
    // The per-joint nearest image (|Δ_i| <= π on every joint).
    std::vector<std::int64_t> nearest(2);
    for (int i = 0; i < 2; ++i) {
      nearest[static_cast<size_t>(i)] = std::llround(-(q1[i] - q0[i]) / kTwoPi);
    }
    not_nearest += truth.wrap != nearest ? 1 : 0;
    for (TwoPointSearch mode :
         {TwoPointSearch::kLocal, TwoPointSearch::kMultiStart, TwoPointSearch::kExhaustive}) {
      SCOPED_TRACE(TwoPointSearchName(mode));
      TwoPointSettings s;
      s.search = mode;
      const auto r = SolveTwoPoint(metric, TorusProblem(2, q0, q1), s);
      ASSERT_THAT(r, IsOk());
      ASSERT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
      EXPECT_GE(r->length, truth.length * (1.0 - 1e-12));
      const bool found = std::abs(r->length - truth.length) <= 1e-9 * truth.length;
      if (mode == TwoPointSearch::kLocal) {
        local_found += found ? 1 : 0;
        continue;
      }
      EXPECT_TRUE(found) << "length " << r->length << " vs " << truth.length;
      EXPECT_EQ(r->wrap, truth.wrap);
      // The straight line: v0 = Δ.
      VectorXd d = q1 - q0;
      for (int i = 0; i < 2; ++i) d[i] += kTwoPi * truth.wrap[static_cast<size_t>(i)];
      EXPECT_LE((r->v0 - d).lpNorm<Eigen::Infinity>(), 1e-9);
      ASSERT_FALSE(r->search.geodesics.empty());
      EXPECT_EQ(r->search.geodesics[0].length, r->length);
      EXPECT_EQ(r->search.mode, mode);
      // Other images were considered: solved towards, or excluded by the bound.
      EXPECT_GE(r->search.images_searched, 1);
      EXPECT_GT(r->search.images_searched + r->search.images_excluded, 1);
      // The bound is exact for a constant metric (t = 1): no unsearched image is shorter.
      EXPECT_GE(r->search.missed_lower_bound, r->length * (1.0 - 1e-9));
      // Every reported geodesic is one of the straight lines, at its own length.
      for (const FoundGeodesic& g : r->search.geodesics) {
        VectorXd dk = q1 - q0;
        for (int i = 0; i < 2; ++i) dk[i] += kTwoPi * g.wrap[static_cast<size_t>(i)];
        EXPECT_NEAR(g.length, std::sqrt(dk.dot(a * dk)), 1e-9 * g.length);
        EXPECT_LE((g.v0 - dk).lpNorm<Eigen::Infinity>(), 1e-8);
      }
    }
  }
  std::printf(
      "flat torus: shortest image not the nearest on %d of %d pairs; local found the "
      "shortest on %d\n",
      not_nearest, kPairs, local_found);
  // The case is meant to test the wrap search: several pairs must need it.
  EXPECT_GE(not_nearest, 3);
}

// Shoots (q0, v0) over s in [0, 1] and checks it reaches `target` with constant metric speed
// equal to `length`.
void ExpectGeodesic(const Metric& metric, const VectorXd& q0, const VectorXd& v0,
                    const VectorXd& target, double length) {
  ShootingSettings s;
  s.rtol = 1e-13;
  s.atol = 1e-15;
  const auto shot = Shoot(metric, {q0, v0, 1.0, Sampling::Count(41)}, s);
  ASSERT_THAT(shot, IsOk());
  ASSERT_EQ(shot->outcome, ShootingOutcome::kCompleted);
  EXPECT_LE((shot->samples.back().q - target).lpNorm<Eigen::Infinity>(), 1e-10);
  for (const Sample& sample : shot->samples) {
    EXPECT_NEAR(std::sqrt(sample.speed_sq), length, 1e-9 * length) << "at s = " << sample.t;
  }
}

TEST(TwoPointSearchCombined3R, BeatsTheLocalAnswerWithVerifiedGeodesics) {
  const testing::SearchCase c = testing::MakeSearchCase("combined3r");
  int improved = 0;
  for (int i = 0; i < static_cast<int>(c.pairs.size()) && improved < 3; ++i) {
    const VectorXd& q0 = c.pairs[static_cast<size_t>(i)].q0;
    const VectorXd& q1 = c.pairs[static_cast<size_t>(i)].q1;
    TwoPointSettings local;
    local.search = TwoPointSearch::kLocal;
    const auto l = SolveTwoPoint(*c.metric, TorusProblem(3, q0, q1), local);
    const auto m = SolveTwoPoint(*c.metric, TorusProblem(3, q0, q1), TwoPointSettings{});
    ASSERT_THAT(l, IsOk());
    ASSERT_THAT(m, IsOk());
    ASSERT_EQ(m->outcome, TwoPointOutcome::kConverged);
    if (l->outcome != TwoPointOutcome::kConverged) continue;
    // The default never answers with a longer geodesic than the local one.
    EXPECT_LE(m->length, l->length * (1.0 + 1e-9)) << "pair " << i;
    if (!(m->length < l->length * (1.0 - 1e-6))) continue;
    ++improved;
    SCOPED_TRACE("pair " + std::to_string(i));
    std::printf(
        "combined3r pair %d: local %.10g, multi_start %.10g (%.1f %% shorter), %d "
        "geodesics, %d starts\n",
        i, l->length, m->length, 100.0 * (1.0 - m->length / l->length), m->search.geodesics_found,
        m->search.starts);
    // The local answer is itself a geodesic, and the search reports something shorter.
    ExpectGeodesic(*c.metric, q0, l->v0, l->q1_target, l->length);
    ASSERT_GE(m->search.geodesics.size(), 1u);
    for (const FoundGeodesic& g : m->search.geodesics) {
      SCOPED_TRACE("geodesic from a " + g.start + " start");
      ASSERT_TRUE(g.verified);
      VectorXd target = q1;
      for (int j = 0; j < 3; ++j) target[j] += kTwoPi * g.wrap[static_cast<size_t>(j)];
      ExpectGeodesic(*c.metric, q0, g.v0, target, g.length);
      EXPECT_GE(g.length, m->length);
    }
  }
  // local misses the shortest on 6 of these 40 pairs (test_two_point_search.cc).
  EXPECT_GE(improved, 1);
}

TEST(TwoPointSearchDeterminism, SameAnswerOnOneTwoAndEightThreads) {
  const testing::SearchCase c = testing::MakeSearchCase("combined3r");
  const ThreadPoolExecutor two(2), eight(8);
  for (TwoPointSearch mode : {TwoPointSearch::kMultiStart, TwoPointSearch::kExhaustive}) {
    for (int i = 0; i < 4; ++i) {
      SCOPED_TRACE(std::string(TwoPointSearchName(mode)) + " pair " + std::to_string(i));
      TwoPointSettings s;
      s.search = mode;
      s.search_seed = 7;
      const auto solver = TwoPointSolver::Create(
          *c.metric,
          TorusProblem(3, c.pairs[static_cast<size_t>(i)].q0, c.pairs[static_cast<size_t>(i)].q1),
          s);
      ASSERT_THAT(solver, IsOk());
      const auto one = solver->Solve(SolveControl{});
      ASSERT_THAT(one, IsOk());
      EXPECT_EQ(one->search.seed, 7u);
      for (const Executor* e : std::vector<const Executor*>{&two, &eight}) {
        SolveControl control;
        control.executor = e;
        const auto r = solver->Solve(control);
        ASSERT_THAT(r, IsOk());
        EXPECT_EQ(r->length, one->length);
        EXPECT_EQ(r->v0, one->v0);
        EXPECT_EQ(r->wrap, one->wrap);
        EXPECT_EQ(r->nodes, one->nodes);
        EXPECT_EQ(r->search.starts, one->search.starts);
        ASSERT_EQ(r->search.geodesics.size(), one->search.geodesics.size());
        for (size_t g = 0; g < r->search.geodesics.size(); ++g) {
          EXPECT_EQ(r->search.geodesics[g].length, one->search.geodesics[g].length);
          EXPECT_EQ(r->search.geodesics[g].v0, one->search.geodesics[g].v0);
        }
      }
    }
  }
}

}  // namespace
}  // namespace geodesic
