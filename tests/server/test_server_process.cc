// The server process itself (issue 11): its exit after SIGTERM with long solves in flight, and
// its resident memory under a flood of oversized requests. Runs geodesic_server as a child
// process (server_process.h) so that /proc measures the server alone.

#include <sys/mman.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "server_process.h"
#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

using Clock = std::chrono::steady_clock;

std::unique_ptr<v1::GeodesicService::Stub> StubFor(const ServerProcess& server) {
  grpc::ChannelArguments args;
  args.SetInt("grpc.use_local_subchannel_pool", 1);
  args.SetMaxSendMessageSize(-1);
  return v1::GeodesicService::NewStub(
      grpc::CreateCustomChannel(server.target(), grpc::InsecureChannelCredentials(), args));
}

// A two-point solve that runs for seconds on Ipopt (3R kinetic, N = 20 000, bounds that become
// active, one local descent: about 5 s alone on this machine; at N = 10 000 it took 2.4 s, and
// the first solve could then finish inside the test's 1.5 s + 2 s grace). The process-wide Ipopt
// lock serializes such solves, so with eight in flight one runs and seven wait for the lock.
v1::SolveTwoPointRequest LongIpoptSolve() {
  v1::SolveTwoPointRequest r;
  r.mutable_robot()->set_builtin_name("planar3r");
  r.mutable_metric()->set_kind(v1::METRIC_KIND_KINETIC);
  for (double q : {0.1, 0.2, 0.3}) r.add_q0(q);
  for (double q : {2.5, -2.0, 1.5}) r.add_q1(q);
  for (double q : {-0.5, -2.2, -0.2}) r.mutable_limits()->add_lower(q);
  for (double q : {2.6, 0.3, 1.6}) r.mutable_limits()->add_upper(q);
  r.set_nodes(20'000);  // the server runs with --max-nodes 20000
  r.mutable_options()->set_method(v1::SOLVER_METHOD_IPOPT);
  r.mutable_options()->set_max_iterations(100'000);
  r.mutable_options()->set_search(v1::TWO_POINT_SEARCH_LOCAL);
  return r;
}

// Defect 6: with 8 long solves in flight and a 10 s grace the process exited after 11.3–14.4 s:
// the calls were cancelled at the grace, but each solve went on to its next iteration, and
// solves queued on the Ipopt lock did not look at their stop signal until they had it. Now
// every solve is stopped through its stop token at the grace (waiting for the lock included),
// each client gets UNAVAILABLE at once, and the process exits within grace + 1 s.
TEST(ServerProcess, ShutdownKeepsItsGraceWithEightLongSolvesInFlight) {
  // The hard exit at grace + 0.95 s races an instrumented server's slower drain and exit.
  if (kSanitized) GTEST_SKIP() << "a timing bound: measured in the uninstrumented build only";
  constexpr double kGrace = 2.0;
  ServerProcess server({"--max-concurrent-solves", "8", "--max-solves-per-peer", "8", "--threads",
                        "32", "--shutdown-grace-seconds", "2", "--max-nodes", "20000"});
  ASSERT_TRUE(server.ok()) << server.Log();
  constexpr int kSolves = 8;
  std::vector<grpc::Status> statuses(kSolves);
  std::vector<std::thread> clients;
  for (int i = 0; i < kSolves; ++i) {
    clients.emplace_back([&, i] {
      auto stub = StubFor(server);
      v1::SolveTwoPointRequest request = LongIpoptSolve();
      request.set_q1(0, 2.5 + 0.01 * i);  // eight different problems
      statuses[static_cast<size_t>(i)] = CallTwoPoint(stub.get(), request, 120).status;
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<long>(1500 * kSlowdown)));
  const auto sigterm = Clock::now();
  server.Signal(SIGTERM);
  const std::optional<int> exit_status = server.Wait(kGrace + 10);
  const double exit_s = std::chrono::duration<double>(Clock::now() - sigterm).count();
  for (auto& t : clients) t.join();
  std::printf("exit %.2f s after SIGTERM (grace %.0f s)\n", exit_s, kGrace);
  ASSERT_TRUE(exit_status.has_value());
  EXPECT_TRUE(WIFEXITED(*exit_status) && WEXITSTATUS(*exit_status) == 0) << *exit_status;
  EXPECT_GE(exit_s, kGrace - 0.05);
  EXPECT_LE(exit_s, kGrace + 1.0);
  EXPECT_TRUE(server.LinesWith("shutdown_forced").empty()) << server.Log();
  for (const grpc::Status& s : statuses) {
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << s.error_message();
    EXPECT_NE(s.error_message().find("server shutting down"), std::string::npos)
        << s.error_message();
  }
}

// A Shoot request of `bytes` (q0 as one packed field of zeros) sent without copying: the payload
// is a static slice over zero pages shared by every call.
grpc::Status SendOversizedShoot(grpc::Channel* channel, const grpc::Slice& payload) {
  std::string header = "\x1a";  // field 3 (q0), length-delimited
  for (size_t n = payload.size();; n >>= 7) {
    if (n < 0x80) {
      header += static_cast<char>(n);
      break;
    }
    header += static_cast<char>((n & 0x7f) | 0x80);
  }
  grpc::Slice slices[2] = {grpc::Slice(header), payload};
  const grpc::ByteBuffer request(slices, 2);
  grpc::ClientContext context;
  SetDeadline(&context, 120);
  const grpc::internal::RpcMethod method("/geodesic.v1.GeodesicService/Shoot",
                                         grpc::internal::RpcMethod::SERVER_STREAMING);
  std::unique_ptr<grpc::ClientReader<grpc::ByteBuffer>> reader(
      grpc::internal::ClientReaderFactory<grpc::ByteBuffer>::Create(channel, method, &context,
                                                                    request));
  grpc::ByteBuffer response;
  while (reader->Read(&response)) {
  }
  return reader->Finish();
}

// Defect 2: a 1000 MiB request took the server from 19 MB to 1024 MB resident before the
// message cap rejected it. gRPC's ResourceQuota (--max-memory-bytes) now bounds what requests in
// transit may hold: past it gRPC cancels the streams holding the buffers (RESOURCE_EXHAUSTED).
// Four concurrent 1 GiB requests, twice: the peak RSS stays under start + quota + 128 MiB (the
// quota is enforced by reclaiming after allocations, so four connections reading at once
// overshoot it: peaks of start + 177..201 MiB seen with a 128 MiB quota; one 1 GiB request
// without the quota peaks at 1045 MiB).
TEST(ServerProcess, FloodOfOneGiBRequestsKeepsRssUnderTheMemoryBound) {
  // ASan's shadow memory and quarantine are not the server's.
  if (kSanitized) GTEST_SKIP() << "an RSS bound: measured in the uninstrumented build only";
  constexpr long kQuotaMiB = 128;
  ServerProcess server({"--max-memory-bytes", std::to_string(kQuotaMiB << 20)});
  ASSERT_TRUE(server.ok()) << server.Log();
  const double start_mib = server.StatusMiB("VmRSS");
  constexpr size_t kBytes = size_t{1} << 30;
  void* zeros = mmap(nullptr, kBytes, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(zeros, MAP_FAILED);
  const grpc::Slice payload(zeros, kBytes, grpc::Slice::STATIC_SLICE);
  const auto t0 = Clock::now();
  std::vector<grpc::Status> statuses;
  std::mutex mutex;
  for (int round = 0; round < 2; ++round) {
    std::vector<std::thread> clients;
    for (int i = 0; i < 4; ++i) {
      clients.emplace_back([&] {
        grpc::ChannelArguments args;
        args.SetInt("grpc.use_local_subchannel_pool", 1);
        args.SetMaxSendMessageSize(-1);
        auto channel =
            grpc::CreateCustomChannel(server.target(), grpc::InsecureChannelCredentials(), args);
        const grpc::Status s = SendOversizedShoot(channel.get(), payload);
        std::lock_guard<std::mutex> lock(mutex);
        statuses.push_back(s);
      });
    }
    for (auto& t : clients) t.join();
  }
  const double flood_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const double peak_mib = server.StatusMiB("VmHWM");
  const double after_mib = server.StatusMiB("VmRSS");
  std::printf(
      "8 x 1 GiB requests in %.1f s: server RSS %.0f MiB at start, peak %.0f MiB, %.0f "
      "MiB after (quota %ld MiB)\n",
      flood_s, start_mib, peak_mib, after_mib, kQuotaMiB);
  munmap(zeros, kBytes);
  ASSERT_EQ(statuses.size(), 8u);
  for (const grpc::Status& s : statuses) {
    EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  }
  EXPECT_LT(peak_mib, start_mib + kQuotaMiB + 128);
  // And the server still serves.
  auto stub = StubFor(server);
  const auto shoot = CallShoot(stub.get(), PaperShoot('b'));
  EXPECT_EQ(shoot.status.error_code(), grpc::StatusCode::OK) << shoot.status.error_message();
}

}  // namespace
}  // namespace geodesic::server::testing
