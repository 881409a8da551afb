// Service overhead: small two-point requests (2R kinetic, N = 32, 101 samples; argument 0) through
// the gRPC server over loopback TCP at concurrency 1, 2 and 8, against the same work called
// directly in core (SolveTwoPoint + SampleTwoPoint + end-effector positions) in the same run;
// the same for a larger solve (3R combined, N = 64; argument 1) at concurrency 1; and the
// transport floor, a unary ListRobots.
//
//   ninja -C build-server bench_service
//   build-server/tests/bench/bench_service 2>/dev/null    # the server logs one line per request
//
// Counters: rps (requests per second, all threads), p50_ms / p99_ms (per-request latency over
// all threads), cpu_ms (CPU time of the whole process per request: client + server + core);
// for the service also server_ms / solve_ms (means of the summaries' server_seconds, the whole
// handler, and solve_seconds, core's SolveTwoPoint inside it). These requests bind no joint
// limit, so core solves them with Newton and no process-wide lock.

#include <time.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>
#include <grpcpp/grpcpp.h>

#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/two_point.h"
#include "geodesic/v1/geodesic.grpc.pb.h"
#include "logging.h"
#include "server.h"

namespace geodesic::server {
namespace {

using Clock = std::chrono::steady_clock;

// The benchmark's requests, by state.range(0): 0 is the small 2R request the overhead target is
// about; 1 is a larger solve (3R combined, c = d = 1, N = 64), to show that the overhead is a
// fixed cost per request rather than a share of the work.
struct Case {
  RobotPtr robot;
  const char* builtin_name;
  MetricSpec spec;
  VectorXd q0, q1;
  int nodes;
};
constexpr int kSamples = 101;

const Case& GetCase(int64_t index) {
  static const Case cases[] = {
      {PaperPlanar2R(), "planar2r", MetricSpec::Kinetic(),
       (VectorXd(2) << std::numbers::pi / 6, 2 * std::numbers::pi / 3).finished(),
       (VectorXd(2) << std::numbers::pi / 2, std::numbers::pi / 4).finished(), 32},
      {PaperPlanar3R(), "planar3r", MetricSpec::Combined(1.0, 1.0), VectorXd::Zero(3),
       (VectorXd(3) << 0.5, 0.4, -0.3).finished(), 64},
  };
  return cases[index];
}

v1::SolveTwoPointRequest Request(const Case& c) {
  v1::SolveTwoPointRequest r;
  r.mutable_robot()->set_builtin_name(c.builtin_name);
  r.mutable_metric()->set_kind(c.spec.kind == MetricKind::kKinetic ? v1::METRIC_KIND_KINETIC
                                                                   : v1::METRIC_KIND_COMBINED);
  r.mutable_q0()->Add(c.q0.data(), c.q0.data() + c.q0.size());
  r.mutable_q1()->Add(c.q1.data(), c.q1.data() + c.q1.size());
  r.set_nodes(c.nodes);
  r.mutable_sampling()->set_count(kSamples);
  return r;
}

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Per-request latencies of one benchmark run, from all its threads.
struct Latencies {
  std::mutex mutex;
  std::vector<double> ms;
  void Add(double v) {
    std::lock_guard<std::mutex> lock(mutex);
    ms.push_back(v);
  }
  // Called by thread 0 after the loop: every thread's samples are in (the loop ends on a barrier).
  double cpu_start_s = 0;
  // Thread 0 calls Start() before its loop and Report() after it.
  void Start() {
    ms.clear();
    cpu_start_s = ProcessCpuSeconds();
  }
  void Report(benchmark::State& state) {
    std::lock_guard<std::mutex> lock(mutex);
    if (ms.empty()) return;
    // CPU of the whole process (client, server, core) per request: unlike wall time, this does
    // not depend on what else the machine runs.
    state.counters["cpu_ms"] =
        (ProcessCpuSeconds() - cpu_start_s) * 1e3 / static_cast<double>(ms.size());
    std::sort(ms.begin(), ms.end());
    const auto at = [&](double p) {
      return ms[static_cast<size_t>(p * static_cast<double>(ms.size() - 1))];
    };
    state.counters["p50_ms"] = at(0.50);
    state.counters["p99_ms"] = at(0.99);
  }
};

void SetRate(benchmark::State& state) {
  state.counters["rps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_CoreTwoPoint(benchmark::State& state) {
  static Latencies latencies;
  if (state.thread_index() == 0) latencies.Start();
  const Case& c = GetCase(state.range(0));
  const MetricPtr metric = *MakeRobotMetric(c.robot, c.spec);
  TwoPointProblem problem;
  problem.q0 = c.q0;
  problem.q1 = c.q1;
  problem.nodes = c.nodes;
  problem.limits = c.robot->limits();
  problem.sampling = Sampling::Count(kSamples);  // as the service does, end effector included
  for (auto _ : state) {
    const auto start = Clock::now();
    auto result = SolveTwoPoint(*metric, problem);
    benchmark::DoNotOptimize(result->samples.back().q[0]);
    latencies.Add(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (result->outcome != TwoPointOutcome::kConverged) state.SkipWithError("not converged");
  }
  SetRate(state);
  if (state.thread_index() == 0) latencies.Report(state);
}

GeodesicServer& Server() {
  static GeodesicServer* server = [] {
    ConfigureLogging(spdlog::level::info, LogFormat::kText);
    ServerOptions options;
    options.listen_address = "127.0.0.1:0";
    options.threads = 32;
    options.limits.max_concurrent_solves = 16;
    return GeodesicServer::Start(options)->release();
  }();
  return *server;
}

std::shared_ptr<grpc::Channel> Channel() {
  static const auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(Server().port()),
                                                  grpc::InsecureChannelCredentials());
  return channel;
}

void BM_ServiceTwoPoint(benchmark::State& state) {
  static Latencies latencies;
  if (state.thread_index() == 0) latencies.Start();
  auto stub = v1::GeodesicService::NewStub(Channel());
  const v1::SolveTwoPointRequest request = Request(GetCase(state.range(0)));
  v1::SolveTwoPointResponse response;
  double server_ms = 0, solve_ms = 0;  // as reported in the summaries' timings
  for (auto _ : state) {
    const auto start = Clock::now();
    grpc::ClientContext context;
    auto reader = stub->SolveTwoPoint(&context, request);
    int samples = 0;
    bool converged = false;
    double server_s = 0, solve_s = 0;
    while (reader->Read(&response)) {
      if (response.has_samples()) samples += response.samples().samples_size();
      if (response.has_summary()) {
        converged = response.summary().outcome() == v1::TWO_POINT_OUTCOME_CONVERGED;
        server_s = response.summary().timings().server_seconds();
        solve_s = response.summary().timings().solve_seconds();
      }
    }
    const grpc::Status status = reader->Finish();
    latencies.Add(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    server_ms += server_s * 1e3;
    solve_ms += solve_s * 1e3;
    if (!status.ok() || !converged || samples != kSamples) state.SkipWithError("request failed");
  }
  SetRate(state);
  // Means per request: the server's whole handler and core's solve inside it.
  state.counters["server_ms"] = benchmark::Counter(server_ms, benchmark::Counter::kAvgIterations);
  state.counters["solve_ms"] = benchmark::Counter(solve_ms, benchmark::Counter::kAvgIterations);
  if (state.thread_index() == 0) latencies.Report(state);
}

// The transport floor: the cheapest RPC (a unary ListRobots, no numerics) over the same channel.
// Whatever a streamed request costs above core, at least this much is gRPC itself.
void BM_ServiceListRobots(benchmark::State& state) {
  static Latencies latencies;
  if (state.thread_index() == 0) latencies.Start();
  auto stub = v1::GeodesicService::NewStub(Channel());
  v1::ListRobotsResponse response;
  for (auto _ : state) {
    const auto start = Clock::now();
    grpc::ClientContext context;
    const grpc::Status status = stub->ListRobots(&context, v1::ListRobotsRequest(), &response);
    latencies.Add(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (!status.ok() || response.robots_size() == 0) state.SkipWithError("request failed");
  }
  SetRate(state);
  if (state.thread_index() == 0) latencies.Report(state);
}

BENCHMARK(BM_CoreTwoPoint)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_ServiceListRobots)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_ServiceTwoPoint)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0)
    ->Threads(1)
    ->Threads(2)
    ->Threads(8);
BENCHMARK(BM_CoreTwoPoint)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0)
    ->Threads(2);
// The larger solve, concurrency 1.
BENCHMARK(BM_CoreTwoPoint)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_ServiceTwoPoint)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace geodesic::server

BENCHMARK_MAIN();
