// Concurrent solves, cancellation and deadlines of the two-point solver.

#include <atomic>
#include <chrono>
#include <numbers>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/solver_args.h"
#include "core/test_util.h"
#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

using testing::SolveArgs;
using testing::SolveTwoPoint;

using testing::IsOk;
using testing::Vec;

struct Case {
  MetricPtr metric;
  VectorXd q0, q1;
  SolveArgs options;
};

std::vector<Case> Cases() {
  const MetricPtr kinetic = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  const MetricPtr combined = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1.0, 1.0});
  std::vector<Case> cases;
  for (int nodes : {16, 32, 64}) {
    Case c{kinetic, Vec({0.5, 2.1}), Vec({-1.0, 0.6}), {}};
    c.options.nodes = nodes;
    cases.push_back(c);
  }
  Case unpolished{kinetic, Vec({0.0, 0.5}), Vec({1.0, 1.5}), {}};
  unpolished.options.polish = false;
  cases.push_back(unpolished);
  Case limited{kinetic, Vec({0.0, 0.8}), Vec({2.5, 0.8}), {}};
  JointLimits limits = JointLimits::Unbounded(2, false);
  limits.upper[1] = 1.0;
  limits.lower[1] = 0.6;
  limited.options.limits = limits;
  limited.options.nodes = 24;
  cases.push_back(limited);
  cases.push_back({combined, Vec({0.0, 0.0, 0.0}), Vec({0.5, 0.4, -0.3}), {}});
  cases.push_back({MakeSphereMetric(), Vec({1.0, 0.2}), Vec({2.0, 1.5}), {}});
  // Every case through Ipopt alone as well: Newton needs no lock, Ipopt (MUMPS) does. (One
  // descent each: a multi-start search of Ipopt solves under the lock would take seconds.)
  const size_t automatic = cases.size();
  for (size_t i = 0; i < automatic; ++i) {
    Case c = cases[i];
    c.options.method = TwoPointMethod::kIpopt;
    c.options.search = TwoPointSearch::kLocal;
    cases.push_back(c);
  }
  return cases;
}

void ExpectIdentical(const TwoPointResult& a, const TwoPointResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.solver, b.solver);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.polish_succeeded, b.polish_succeeded);
  EXPECT_EQ(a.length, b.length);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (size_t k = 0; k < a.nodes.size(); ++k) EXPECT_EQ(a.nodes[k], b.nodes[k]) << k;
  EXPECT_EQ(a.v0, b.v0);
}

// MUMPS keeps global state: without the internal serialization this crashes or corrupts
// results. Each thread walks the cases in its own order, so every thread's cached Ipopt
// structures differ in history from the serial run's.
TEST(TwoPointConcurrency, ConcurrentSolvesMatchSerialBitForBit) {
  const std::vector<Case> cases = Cases();
  std::vector<TwoPointResult> serial;
  for (const Case& c : cases) {
    auto r = SolveTwoPoint(*c.metric, c.q0, c.q1, c.options);
    ASSERT_THAT(r, IsOk());
    serial.push_back(std::move(r).value());
  }
  constexpr int kThreads = 6, kRounds = 2;
  std::vector<std::vector<std::pair<size_t, TwoPointResult>>> got(kThreads);
  std::atomic<int> errors{0};
  {
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        for (int round = 0; round < kRounds; ++round) {
          for (size_t i = 0; i < cases.size(); ++i) {
            const size_t idx = (i * (t + 1) + round) % cases.size();
            const Case& c = cases[idx];
            auto r = SolveTwoPoint(*c.metric, c.q0, c.q1, c.options);
            if (!r.ok()) {
              ++errors;
              continue;
            }
            got[t].emplace_back(idx, std::move(r).value());
          }
        }
      });
    }
    for (std::thread& th : threads) th.join();
  }
  EXPECT_EQ(errors.load(), 0);
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(got[t].size(), cases.size() * kRounds);
    for (const auto& [idx, r] : got[t]) {
      SCOPED_TRACE("thread " + std::to_string(t) + " case " + std::to_string(idx));
      ExpectIdentical(r, serial[idx]);
    }
  }
}

TEST(TwoPointStop, CancelInProgressCallbackStopsAtThatIteration) {
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  for (const auto& [method, status] :
       {std::pair{TwoPointMethod::kIpopt, "User_Requested_Stop"},
        std::pair{TwoPointMethod::kAuto, "Newton_User_Requested_Stop"}}) {
    SCOPED_TRACE(TwoPointMethodName(method));
    StopSignal stop;
    SolveArgs options;
    options.stop = &stop;
    options.method = method;
    options.search = TwoPointSearch::kLocal;  // progress per back-end iteration
    options.tolerance = 1e-14;                // many iterations without the cancel
    constexpr int kCancelAt = 2;
    int last_seen = -1;
    const auto r = SolveTwoPoint(*metric, Vec({0.0, 0.3}), Vec({2.8, -2.0}), options,
                                 [&](const SolverProgress& p) {
                                   last_seen = p.iteration;
                                   if (p.iteration == kCancelAt) stop.RequestCancel();
                                 });
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->outcome, TwoPointOutcome::kCancelled);
    EXPECT_EQ(r->iterations, kCancelAt);
    EXPECT_EQ(last_seen, kCancelAt);
    EXPECT_FALSE(r->polished);
    EXPECT_EQ(r->solver_status, status);
  }
}

TEST(TwoPointStop, PastDeadlineStopsBeforeTheFirstIteration) {
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  StopSignal stop;
  stop.set_deadline(StopSignal::Clock::now() - std::chrono::milliseconds(1));
  SolveArgs options;
  options.stop = &stop;
  const auto r = SolveTwoPoint(*metric, Vec({0.0, 0.3}), Vec({1.0, 1.0}), options);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, TwoPointOutcome::kDeadline);
  EXPECT_EQ(r->iterations, 0);
  EXPECT_FALSE(r->polished);
}

TEST(TwoPointStop, CancelFromAnotherThreadEndsAWrapAroundSearch) {
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kKinetic});
  StopSignal stop;
  SolveArgs options;
  options.stop = &stop;
  options.nodes = 20000;  // slow enough to cancel mid-way
  options.limits = JointLimits::Unbounded(3, true);
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop.RequestCancel();
  });
  const auto r = SolveTwoPoint(*metric, Vec({0.0, 0.0, 0.0}), Vec({3.0, -3.0, 2.0}), options);
  canceller.join();
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->outcome, TwoPointOutcome::kCancelled) << TwoPointOutcomeName(r->outcome);
}

}  // namespace
}  // namespace geodesic
