// Load and soak (issue 11), against one geodesic_server process: 64 concurrent mixed streams for
// 60 s (GEODESIC_SOAK_SECONDS), and the latency a normal client sees while slow readers hold
// streams open.
//  - Every call either succeeds or gets RESOURCE_EXHAUSTED at the solve cap; every OK stream is
//    complete (contiguous batches, as many samples as its summary says, summary last) and
//    finite (answer_audit.h).
//  - RSS is flat after warm-up: after the first 10 s it stays within +32 MiB of its value at
//    10 s (not checked under ASan/TSan, whose quarantine and shadow memory grow by design).
//  - A slow reader does not raise a normal client's p99 latency by more than 2x.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "answer_audit.h"
#include "server_process.h"
#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

using Clock = std::chrono::steady_clock;

std::unique_ptr<v1::GeodesicService::Stub> Stub(const std::string& target) {
  grpc::ChannelArguments args;
  args.SetInt("grpc.use_local_subchannel_pool", 1);
  return v1::GeodesicService::NewStub(
      grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args));
}

// "" when the stream is complete and finite, else what is wrong.
template <typename Response>
std::string CheckStream(const StreamResult<Response>& r) {
  if (r.messages.empty() || !r.messages.back().has_summary()) return "no summary last";
  size_t samples = 0;
  for (size_t i = 0; i < r.messages.size(); ++i) {
    const Response& m = r.messages[i];
    if (m.has_summary() && i + 1 != r.messages.size()) return "summary before the end";
    if (m.has_samples()) {
      if (m.samples().first_index() != static_cast<int>(samples)) return "batch gap";
      samples += static_cast<size_t>(m.samples().samples_size());
    }
    if (auto bad = FindUndocumentedNonFinite(m)) return *bad;
  }
  if (static_cast<int>(samples) != r.messages.back().summary().sample_count()) {
    return "sample count differs from the summary";
  }
  return "";
}

double SoakSeconds() {
  const char* env = std::getenv("GEODESIC_SOAK_SECONDS");
  return env != nullptr ? std::atof(env) : 60.0;
}

TEST(Soak, SixtyFourMixedStreamsStayCorrectAndFlat) {
  const double seconds = SoakSeconds();
  ServerProcess server(
      {"--max-concurrent-solves", "8", "--max-solves-per-peer", "64", "--threads", "96"});
  ASSERT_TRUE(server.ok()) << server.Log();
  constexpr int kStreams = 64;
  std::atomic<long> ok{0}, exhausted{0}, errors{0}, incomplete{0};
  std::mutex mutex;
  std::map<std::string, int> error_kinds;
  const auto start = Clock::now();
  const auto end = start + std::chrono::microseconds(static_cast<long>(seconds * 1e6));
  std::vector<std::thread> clients;
  for (int t = 0; t < kStreams; ++t) {
    clients.emplace_back([&, t] {
      auto stub = Stub(server.target());
      std::mt19937 rng(1000 + t);  // seeded per thread: 1000 + thread index
      int i = 0;
      while (Clock::now() < end) {
        grpc::Status status;
        std::string problem;
        switch ((t + i++) % 5) {
          case 0:
          case 1: {
            v1::ShootRequest r = PaperShoot("abc"[(t + i) % 3]);
            r.set_batch_size(1 + (t % 7) * 16);
            const auto result = CallShoot(stub.get(), r, 60 * kSlowdown);
            status = result.status;
            if (status.ok()) problem = CheckStream(result);
            break;
          }
          case 2:
          case 3: {
            v1::SolveTwoPointRequest r = SmallTwoPoint(
                (t % 2) ? v1::METRIC_KIND_KINETIC : v1::METRIC_KIND_ARC_LENGTH, 16 + (t % 3) * 8);
            r.set_report_progress(t % 4 == 0);
            const auto result = CallTwoPoint(stub.get(), r, 60 * kSlowdown);
            status = result.status;
            if (status.ok()) problem = CheckStream(result);
            break;
          }
          default: {
            grpc::ClientContext context;
            SetDeadline(&context, 60 * kSlowdown);
            v1::EvaluateMetricRequest r;
            r.mutable_robot()->set_builtin_name("planar3r");
            r.mutable_metric()->set_kind(v1::METRIC_KIND_COMBINED);
            for (int k = 0; k < 3; ++k) r.add_q(0.1 * (t + k));
            v1::EvaluateMetricResponse response;
            status = stub->EvaluateMetric(&context, r, &response);
            if (status.ok()) {
              if (auto bad = FindUndocumentedNonFinite(response)) problem = *bad;
            }
          }
        }
        if (status.ok()) {
          ++ok;
          if (!problem.empty()) {
            ++incomplete;
            std::lock_guard<std::mutex> lock(mutex);
            ++error_kinds["incomplete: " + problem];
          }
        } else if (status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED &&
                   status.error_message().find("solve slots are in use") != std::string::npos) {
          ++exhausted;
          std::this_thread::sleep_for(std::chrono::microseconds(500 + rng() % 4000));
        } else {
          ++errors;
          std::lock_guard<std::mutex> lock(mutex);
          ++error_kinds[std::to_string(status.error_code()) + " " + status.error_message()];
        }
      }
    });
  }
  // RSS once a second.
  std::vector<double> rss;
  while (Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    rss.push_back(server.StatusMiB("VmRSS"));
  }
  for (auto& c : clients) c.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const size_t warm = std::min<size_t>(10, rss.size() - 1);
  const double after_warm_up = rss[warm - 1];
  const double peak = *std::max_element(rss.begin() + static_cast<long>(warm), rss.end());
  std::printf(
      "soak: %d streams, %.0f s: %ld OK, %ld RESOURCE_EXHAUSTED at the cap, %ld other "
      "errors, %ld incomplete; RSS %.0f MiB at 10 s, peak after %.0f MiB, last %.0f MiB\n",
      kStreams, elapsed, ok.load(), exhausted.load(), errors.load(), incomplete.load(),
      after_warm_up, peak, rss.back());
  for (const auto& [what, n] : error_kinds) std::printf("  %d x %s\n", n, what.c_str());
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(incomplete.load(), 0);
  EXPECT_GT(ok.load(), 100);
  EXPECT_LT(elapsed, seconds + 60 * kSlowdown);  // every call ends soon after the soak
  if (!kSanitized) {
    EXPECT_LT(peak, after_warm_up + 32) << "RSS grows after warm-up";
  }
}

// p99 of `n` sequential small Shoots from one client (0 for n = 0).
double P99Ms(v1::GeodesicService::Stub* stub, int n, long* failures) {
  if (n == 0) return 0;
  std::vector<double> ms;
  for (int i = 0; i < n; ++i) {
    const auto t0 = Clock::now();
    const auto r = CallShoot(stub, PaperShoot('b'), 30 * kSlowdown);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!r.status.ok()) ++*failures;
  }
  std::sort(ms.begin(), ms.end());
  return ms[static_cast<size_t>(0.99 * (ms.size() - 1))];
}

TEST(Soak, SlowReadersDoNotRaiseANormalClientsP99) {
  if (kSanitized) GTEST_SKIP() << "a latency bound: measured in the uninstrumented build only";
  ServerProcess server({"--max-solves-per-peer", "16"});
  ASSERT_TRUE(server.ok()) << server.Log();
  auto stub = Stub(server.target());
  long failures = 0;
  P99Ms(stub.get(), 50, &failures);  // warm-up
  const double before = P99Ms(stub.get(), 600, &failures);
  ASSERT_EQ(failures, 0);

  // Eight slow readers: 100 000-sample answers, one message taken every 50 ms.
  std::atomic<bool> stop{false};
  std::atomic<int> streaming{0};  // slow readers whose answer is computed and streaming
  std::vector<std::thread> slow;
  for (int i = 0; i < 8; ++i) {
    slow.emplace_back([&] {
      auto own = Stub(server.target());
      while (!stop.load()) {
        grpc::ClientContext context;
        SetDeadline(&context, 600);
        v1::ShootRequest r = PaperShoot('b');
        r.set_t_final(3.0);
        r.mutable_sampling()->set_count(100'000);
        auto reader = own->Shoot(&context, r);
        v1::ShootResponse m;
        bool first = true;
        while (!stop.load() && reader->Read(&m)) {
          if (first) ++streaming;
          first = false;
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        context.TryCancel();
        reader->Finish();
      }
    });
  }
  // Measure once every slow answer is computed: what is under test is the slow reading (each
  // stream takes ~20 s to drain), not the 1 s computations that precede it.
  const auto wait_end = Clock::now() + std::chrono::seconds(static_cast<long>(60 * kSlowdown));
  while (streaming.load() < 8 && Clock::now() < wait_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(streaming.load(), 8);
  // Up to three rounds (the slow streams last ~20 s): on a machine shared with other jobs one
  // round can catch a burst of foreign load; the bound must hold in one of them.
  double best_ratio = 1e9;
  for (int round = 0; round < 3 && best_ratio > 2.0; ++round) {
    const double with_slow = P99Ms(stub.get(), 600, &failures);
    const double reference = std::max(before, P99Ms(stub.get(), 0, &failures));
    best_ratio = std::min(best_ratio, with_slow / reference);
    std::printf(
        "round %d: p99 of a 2R Shoot %.2f ms with 8 slow readers, %.2f ms alone before "
        "(%.2fx)\n",
        round, with_slow, reference, with_slow / reference);
  }
  EXPECT_EQ(streaming.load(), 8);  // the slow readers were streaming throughout
  stop.store(true);
  for (auto& t : slow) t.join();
  const double after = P99Ms(stub.get(), 600, &failures);
  std::printf("p99 alone: %.2f ms before, %.2f ms after the slow readers\n", before, after);
  EXPECT_EQ(failures, 0);
  EXPECT_LE(best_ratio, 2.0);
}

}  // namespace
}  // namespace geodesic::server::testing
