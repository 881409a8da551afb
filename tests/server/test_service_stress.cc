// Concurrent shooting and two-point streams against one server for a few seconds: run under
// TSan (-DGEODESIC_SANITIZE=thread) this is the data-race check of the server and of core's
// shared models. Every answer is checked against the first answer of its kind.

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

TEST(Stress, ConcurrentShootAndTwoPointStreams) {
  ServiceLimits limits;
  limits.max_concurrent_solves = 64;  // no rejections: every call must succeed
  TestServer ts(limits, /*threads=*/32);
  const auto reference_shoot = CollectSamples(CallShoot(ts.stub.get(), PaperShoot('c')).messages);
  const auto reference_tp = CallTwoPoint(ts.stub.get(), SmallTwoPoint(v1::METRIC_KIND_KINETIC, 16));
  ASSERT_TRUE(reference_tp.status.ok());
  const double reference_length = reference_tp.messages.back().summary().length();
  ASSERT_EQ(reference_shoot.size(), 101u);

  constexpr int kThreads = 6;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  std::atomic<int> calls{0}, failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      // Each thread uses its own channel half of the time, the shared one otherwise.
      auto channel = t % 2 == 0
                         ? ts.channel
                         : grpc::CreateChannel("127.0.0.1:" + std::to_string(ts.server->port()),
                                               grpc::InsecureChannelCredentials());
      auto stub = v1::GeodesicService::NewStub(channel);
      int i = 0;
      while (std::chrono::steady_clock::now() < end) {
        if ((t + i++) % 2 == 0) {
          v1::ShootRequest request = PaperShoot('c');
          request.set_batch_size(1 + t);
          const auto result = CallShoot(stub.get(), request);
          const auto samples = CollectSamples(result.messages);
          if (!result.status.ok() || samples.size() != reference_shoot.size() ||
              samples.back().q(2) != reference_shoot.back().q(2)) {
            ++failures;
          }
        } else {
          v1::SolveTwoPointRequest request = SmallTwoPoint(v1::METRIC_KIND_KINETIC, 16);
          request.set_report_progress(t % 3 == 0);
          const auto result = CallTwoPoint(stub.get(), request);
          if (!result.status.ok() || !result.messages.back().has_summary() ||
              std::abs(result.messages.back().summary().length() - reference_length) > 1e-12) {
            ++failures;
          }
        }
        ++calls;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_GE(calls.load(), kThreads);
  std::printf("stress: %d calls in 3 s from %d threads\n", calls.load(), kThreads);
  EXPECT_EQ(ts.server->service().solves_in_flight(), 0);
}

}  // namespace
}  // namespace geodesic::server::testing
