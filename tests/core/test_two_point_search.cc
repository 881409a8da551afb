// The two-point solver's global search against an independent global reference.
//
// On 40 seeded random pairs per metric (2R kinetic, 3R combined, 2R arc-length) every search mode
// runs and its answer is compared with the shortest geodesic known:
//   - kinetic2r and combined3r: the reference of global_reference.h (a dense scan of the
//     exponential map and Newton shooting with finite-difference Jacobians, public API only),
//     computed once by DISABLED_GenerateReference below and stored in
//     core/data/two_point_reference.inc (its runtime is in that file's header). Every stored
//     geodesic is re-shot here, and the reference is regenerated for one pair;
//   - arclength2r: |p1 - p0|, the straight end-effector segment.
// multi_start must find the shortest on at least 39 of 40 pairs and exhaustive on all; how often
// local does is printed. Every geodesic any mode reports is re-shot (endpoint within 1e-10), the
// list holds no duplicates, and no reported geodesic is shorter than the answer.
//
// Under the sanitizers (10-20x slower) only every fourth pair runs.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/global_reference.h"
#include "core/test_util.h"
#include "core/two_point_search_pairs.h"
#include "geodesic/executor.h"
#include "geodesic/shooting.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

using testing::IsOk;
using testing::MakeSearchCase;
using testing::SearchCase;

struct StoredReference {
  const char* metric;
  int pair;
  double q0[3], q1[3];
  double length;
  int wrap[3];
  double v0[3];
  int geodesics;  ///< distinct geodesics the reference found
};

const StoredReference kReference[] = {
#include "core/data/two_point_reference.inc"
};

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr int kPairStride = 4;
#else
constexpr int kPairStride = 1;
#endif

constexpr double kTwoPi = 2.0 * std::numbers::pi;

VectorXd Head(const double* v, int n) { return Eigen::Map<const VectorXd>(v, n); }

const StoredReference* FindReference(const std::string& metric, int pair) {
  for (const StoredReference& r : kReference) {
    if (metric == r.metric && r.pair == pair) return &r;
  }
  return nullptr;
}

TwoPointProblem Problem(const Metric& metric, const VectorXd& q0, const VectorXd& q1) {
  TwoPointProblem p;
  p.q0 = q0;
  p.q1 = q1;
  p.nodes = 64;
  p.limits = JointLimits::Unbounded(metric.dim(), true);
  p.sampling.reset();
  return p;
}

// Where the geodesic from (q0, v0) is at s = 1, by Dormand–Prince at rtol 1e-13.
VectorXd ShotEnd(const Metric& metric, const VectorXd& q0, const VectorXd& v0) {
  ShootingSettings s;
  s.rtol = 1e-13;
  s.atol = 1e-15;
  const auto r = Shoot(metric, {q0, v0, 1.0, Sampling::Count(2)}, s);
  EXPECT_THAT(r, IsOk());
  if (!r.ok() || r->outcome != ShootingOutcome::kCompleted)
    return VectorXd::Constant(q0.size(), 1e300);
  return r->samples.back().q;
}

// The report's invariants: the answer first and shortest, every geodesic verified by an
// independent shot, no duplicates.
void CheckReport(const Metric& metric, const VectorXd& q0, const VectorXd& q1,
                 const TwoPointResult& r) {
  const TwoPointSearchReport& s = r.search;
  ASSERT_FALSE(s.geodesics.empty());
  EXPECT_EQ(s.geodesics[0].length, r.length);
  EXPECT_EQ(s.geodesics[0].v0, r.v0);
  EXPECT_EQ(s.geodesics[0].wrap, r.wrap);
  EXPECT_LE(static_cast<int>(s.geodesics.size()), TwoPointSearchReport::kMaxReported);
  EXPECT_GE(s.geodesics_found, static_cast<int>(s.geodesics.size()));
  for (size_t i = 0; i < s.geodesics.size(); ++i) {
    const FoundGeodesic& g = s.geodesics[i];
    SCOPED_TRACE("geodesic " + std::to_string(i) + " (" + g.start + ")");
    ASSERT_TRUE(g.verified);
    EXPECT_GE(g.length, r.length);
    VectorXd target = q1;
    for (int j = 0; j < q1.size(); ++j) {
      target[j] += kTwoPi * static_cast<double>(g.wrap[static_cast<size_t>(j)]);
    }
    // The image is computed as q0 + (q1 − q0 reduced modulo 2π) (no cancellation for a huge
    // q1): equal to q1 + 2πk up to rounding.
    EXPECT_LE((g.q1_target - target).lpNorm<Eigen::Infinity>(),
              1e-14 * (1.0 + target.lpNorm<Eigen::Infinity>()));
    EXPECT_LE((ShotEnd(metric, q0, g.v0) - target).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_LE(g.endpoint_residual, 1e-10);
    const MatrixXd g0 = testing::EvalG(metric, q0);
    EXPECT_NEAR(std::sqrt(g.v0.dot(g0 * g.v0)), g.length, 1e-12 * g.length);
    for (size_t j = 0; j < i; ++j) {
      const FoundGeodesic& h = s.geodesics[j];
      const bool same = h.wrap == g.wrap && (h.v0 - g.v0).lpNorm<Eigen::Infinity>() <=
                                                1e-6 * (1.0 + g.v0.lpNorm<Eigen::Infinity>());
      EXPECT_FALSE(same) << "duplicate of geodesic " << j;
      EXPECT_LE(h.length, g.length) << "not sorted";
    }
  }
}

struct Tally {
  int pairs = 0;
  int found[3] = {0, 0, 0};
  double seconds[3] = {0, 0, 0};
};

constexpr TwoPointSearch kModes[3] = {TwoPointSearch::kLocal, TwoPointSearch::kMultiStart,
                                      TwoPointSearch::kExhaustive};

// Runs every mode on every (strided) pair against `truth(pair)`.
template <typename Truth>
void RunCase(const SearchCase& c, Truth truth, Tally* out) {
  Tally& tally = *out;
  for (int i = 0; i < static_cast<int>(c.pairs.size()); i += kPairStride) {
    SCOPED_TRACE(c.name + " pair " + std::to_string(i));
    const VectorXd& q0 = c.pairs[static_cast<size_t>(i)].q0;
    const VectorXd& q1 = c.pairs[static_cast<size_t>(i)].q1;
    const double best = truth(i);
    ++tally.pairs;
    std::string line = c.name + " pair " + std::to_string(i) + ": truth " + std::to_string(best);
    for (int m = 0; m < 3; ++m) {
      TwoPointSettings settings;
      settings.search = kModes[m];
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = SolveTwoPoint(*c.metric, Problem(*c.metric, q0, q1), settings);
      tally.seconds[m] +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ASSERT_THAT(r, IsOk());
      ASSERT_EQ(r->outcome, TwoPointOutcome::kConverged) << r->message;
      ASSERT_TRUE(r->polish_succeeded);
      // Nothing may beat the truth: a shorter answer would mean a reference that missed one.
      EXPECT_GE(r->length, best * (1.0 - 1e-9)) << TwoPointSearchName(kModes[m]);
      const bool found = r->length <= best * (1.0 + 1e-8);
      tally.found[m] += found ? 1 : 0;
      line += std::string(" | ") + TwoPointSearchName(kModes[m]) + " " + std::to_string(r->length) +
              (found ? "" : " (longer)");
      if (kModes[m] != TwoPointSearch::kLocal) CheckReport(*c.metric, q0, q1, *r);
    }
    std::printf("%s\n", line.c_str());
  }
  std::printf(
      "%s: shortest found on %d of %d pairs by local, %d by multi_start, %d by exhaustive; "
      "mean %.2f / %.2f / %.1f ms\n",
      c.name.c_str(), tally.found[0], tally.pairs, tally.found[1], tally.found[2],
      1e3 * tally.seconds[0] / tally.pairs, 1e3 * tally.seconds[1] / tally.pairs,
      1e3 * tally.seconds[2] / tally.pairs);
  ::testing::Test::RecordProperty("local_found", tally.found[0]);
  ::testing::Test::RecordProperty("multi_start_found", tally.found[1]);
  ::testing::Test::RecordProperty("exhaustive_found", tally.found[2]);
}

void ExpectSearchQuality(const Tally& t) {
  // At least 39 of 40 (scaled to the strided pairs under the sanitizers).
  EXPECT_GE(t.found[1], t.pairs - (t.pairs >= 40 ? 1 : 0));
  EXPECT_EQ(t.found[2], t.pairs);
}

template <typename Truth>
void RunStoredCase(const std::string& name) {
  const SearchCase c = MakeSearchCase(name);
  const int n = c.metric->dim();
  Tally t;
  RunCase(
      c,
      [&](int i) {
        const StoredReference* ref = FindReference(name, i);
        EXPECT_NE(ref, nullptr) << "no stored reference for pair " << i;
        if (ref == nullptr) return 0.0;
        // The stored pair is this pair.
        EXPECT_EQ(Head(ref->q0, n), c.pairs[static_cast<size_t>(i)].q0);
        EXPECT_EQ(Head(ref->q1, n), c.pairs[static_cast<size_t>(i)].q1);
        return ref->length;
      },
      &t);
  ExpectSearchQuality(t);
}

struct AnyTruth {};

TEST(TwoPointSearch, Kinetic2RFindsTheShortestGeodesic) { RunStoredCase<AnyTruth>("kinetic2r"); }

TEST(TwoPointSearch, Combined3RFindsTheShortestGeodesic) { RunStoredCase<AnyTruth>("combined3r"); }

TEST(TwoPointSearch, ArcLength2RFindsTheStraightEndEffectorSegment) {
  const SearchCase c = MakeSearchCase("arclength2r");
  Tally t;
  RunCase(
      c,
      [&](int i) {
        return (testing::Tip2R(c.pairs[static_cast<size_t>(i)].q1) -
                testing::Tip2R(c.pairs[static_cast<size_t>(i)].q0))
            .norm();
      },
      &t);
  ExpectSearchQuality(t);
}

// Every stored reference geodesic lands on its image of q1, with |v0|_g its length.
TEST(TwoPointSearchReference, StoredGeodesicsShootToTheirTargets) {
  for (const char* name : {"kinetic2r", "combined3r"}) {
    const SearchCase c = MakeSearchCase(name);
    const int n = c.metric->dim();
    for (int i = 0; i < static_cast<int>(c.pairs.size()); ++i) {
      SCOPED_TRACE(std::string(name) + " pair " + std::to_string(i));
      const StoredReference* ref = FindReference(name, i);
      if (ref == nullptr) {
        ADD_FAILURE() << "no stored reference";
        continue;
      }
      const VectorXd q0 = Head(ref->q0, n), v0 = Head(ref->v0, n);
      VectorXd target = Head(ref->q1, n);
      for (int j = 0; j < n; ++j) target[j] += kTwoPi * ref->wrap[j];
      EXPECT_LE((ShotEnd(*c.metric, q0, v0) - target).lpNorm<Eigen::Infinity>(), 1e-9);
      const MatrixXd g0 = testing::EvalG(*c.metric, q0);
      EXPECT_NEAR(std::sqrt(v0.dot(g0 * v0)), ref->length, 1e-12 * ref->length);
    }
  }
}

// The generator, rerun for the kinetic2r pair with the shortest straight line (about a second):
// the stored table is what it computes.
TEST(TwoPointSearchReference, RegeneratedReferenceMatchesTheStoredOne) {
  const SearchCase c = MakeSearchCase("kinetic2r");
  int pick = 0;
  double shortest = 1e300;
  for (int i = 0; i < static_cast<int>(c.pairs.size()); ++i) {
    const double l = testing::reference_internal::StraightLength(
        *c.metric, c.pairs[static_cast<size_t>(i)].q0, c.pairs[static_cast<size_t>(i)].q1);
    if (l < shortest) {
      shortest = l;
      pick = i;
    }
  }
  const auto ref = testing::DenseReference(*c.metric, c.pairs[static_cast<size_t>(pick)].q0,
                                           c.pairs[static_cast<size_t>(pick)].q1, {true, true});
  ASSERT_FALSE(ref.geodesics.empty());
  const StoredReference* stored = FindReference("kinetic2r", pick);
  if (stored == nullptr) {
    ADD_FAILURE() << "no stored reference for pair " << pick;
    return;
  }
  EXPECT_NEAR(ref.geodesics[0].length, stored->length, 1e-10 * stored->length);
  EXPECT_EQ(static_cast<int>(ref.geodesics.size()), stored->geodesics);
}

// Writes core/data/two_point_reference.inc (about 8 minutes on this machine):
//   GEODESIC_REFERENCE_OUT=tests/core/data/two_point_reference.inc
//   build/tests/core/core_test_two_point_search --gtest_also_run_disabled_tests
//       --gtest_filter='*GenerateReference*'
TEST(TwoPointSearchReference, DISABLED_GenerateReference) {
  const char* out_path = std::getenv("GEODESIC_REFERENCE_OUT");
  ASSERT_NE(out_path, nullptr) << "set GEODESIC_REFERENCE_OUT";
  std::ofstream out(out_path);
  out << "// Generated by TwoPointSearchReference.DISABLED_GenerateReference "
         "(test_two_point_search.cc); do not edit.\n"
      << "// {metric, pair, q0, q1, shortest length, its wrap k, its v0, distinct geodesics "
         "found}\n";
  for (const char* name : {"kinetic2r", "combined3r"}) {
    const SearchCase c = MakeSearchCase(name);
    const int n = c.metric->dim();
    testing::ReferenceOptions options;
    if (n == 3) {
      options.directions = 1200;
      options.best = 150;
    }
    double seconds = 0.0;
    long shots = 0;
    std::string body;
    for (int i = 0; i < static_cast<int>(c.pairs.size()); ++i) {
      const auto& p = c.pairs[static_cast<size_t>(i)];
      const auto ref =
          testing::DenseReference(*c.metric, p.q0, p.q1, std::vector<bool>(n, true), options);
      ASSERT_FALSE(ref.geodesics.empty()) << name << " pair " << i;
      seconds += ref.seconds;
      shots += ref.shots;
      const auto& g = ref.geodesics[0];
      char buf[1024];
      const auto vec = [n](const VectorXd& v) {
        std::string s = "{";
        for (int j = 0; j < 3; ++j) {
          char x[40];
          std::snprintf(x, sizeof x, "%s%.17g", j ? ", " : "", j < n ? v[j] : 0.0);
          s += x;
        }
        return s + "}";
      };
      std::snprintf(buf, sizeof buf, "{\"%s\", %d, %s, %s, %.17g, {%d, %d, %d}, %s, %d},\n", name,
                    i, vec(p.q0).c_str(), vec(p.q1).c_str(), g.length, g.wrap[0], g.wrap[1],
                    n > 2 ? g.wrap[2] : 0, vec(g.v0).c_str(),
                    static_cast<int>(ref.geodesics.size()));
      body += buf;
      std::printf("%s pair %d: %zu geodesics, shortest %.12g, %.1f s\n", name, i,
                  ref.geodesics.size(), g.length, ref.seconds);
    }
    char head[256];
    std::snprintf(head, sizeof head,
                  "// %s: seed %llu, %d directions x %d radii, %d best; %ld shots, %.0f s\n", name,
                  static_cast<unsigned long long>(c.seed), options.directions, options.radii,
                  options.best, shots, seconds);
    out << head << body;
  }
}

}  // namespace
}  // namespace geodesic
