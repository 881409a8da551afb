// Two-point solver benchmarks: 2R kinetic for N = 16..512 (polished and unpolished) and at large N,
// 3R combined at N = 64, with the default back end (Newton) and with Ipopt only. Counters:
// iterations, accuracy, and where the time goes.
//
// Besides the Google Benchmark mode, `bench_two_point --compare q0a q0b q1a q1b [reps]` solves one
// 2R kinetic case and prints one JSON line (tests/compare_scipy.py uses it).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>

#include "geodesic/manifolds.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/robots.h"
#include "geodesic/shooting.h"
#include "geodesic/two_point.h"

namespace geodesic {
namespace {

struct Problem {
  MetricPtr metric;
  VectorXd q0, q1, v0_true;
  bool v0_is_answer = true;  ///< the shot geodesic is the shortest one
};

// Where the geodesic from q0 with v0_true is at s = 1 (rtol 1e-13): the BVP's target.
VectorXd ShotTarget(const Problem& p) {
  ShootingSettings o;
  o.rtol = 1e-13;
  o.atol = 1e-15;
  return Shoot(*p.metric, {p.q0, p.v0_true, 1.0, Sampling::Count(2)}, o)->samples.back().q;
}

// Paper case (b), shot to s = 1 at rtol 1e-13: the BVP whose answer is v0 = (1, 1).
Problem Kinetic2R() {
  Problem p;
  p.metric = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  p.q0 = VectorXd(2);
  p.q0 << std::numbers::pi / 6, 2 * std::numbers::pi / 3;
  p.v0_true = VectorXd::Ones(2);
  p.q1 = ShotTarget(p);
  return p;
}

// Paper case (c) (3R combined, c = d = 1, q0 = 0, v0 = (1, 1, 1)) shot to s = 1. That geodesic
// is not the shortest between its ends (the solver finds one of length 8.2295 < 9.0554, and
// verifies it by shooting), so v0 is not the answer here.
Problem Combined3R() {
  Problem p;
  p.metric = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1.0, 1.0});
  p.q0 = VectorXd::Zero(3);
  p.v0_true = VectorXd::Ones(3);
  p.v0_is_answer = false;
  p.q1 = ShotTarget(p);
  return p;
}

// The solver's cost: one descent from the straight line (TwoPointSearch::kLocal), the work these
// benchmarks measured before the multi-start search existed. The default search is measured by
// the *MultiStart benchmarks.
void Run(benchmark::State& state, const Problem& p, bool polish,
         TwoPointMethod method = TwoPointMethod::kAuto,
         TwoPointSearch search = TwoPointSearch::kLocal) {
  TwoPointProblem problem;
  problem.q0 = p.q0;
  problem.q1 = p.q1;
  problem.nodes = static_cast<int>(state.range(0));
  problem.sampling.reset();  // the solve alone
  TwoPointSettings options;
  options.polish = polish;
  options.method = method;
  options.search = search;
  TwoPointResult r;
  double newton = 0, ipopt = 0, polish_s = 0;
  for (auto _ : state) {
    r = *SolveTwoPoint(*p.metric, problem, options);
    newton += r.timings.newton_s;
    ipopt += r.timings.ipopt_s;
    polish_s += r.timings.polish_s;
    benchmark::DoNotOptimize(r.nodes.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["iters"] = r.iterations;
  state.counters["polish_iters"] = r.polish_iterations;
  state.counters["polished"] = r.polish_succeeded;
  // Accuracy: error of v0 against the known answer, and the endpoint residual (polished) or
  // the N vs N/2 node-error estimate (unpolished).
  state.counters["v0_err"] = p.v0_is_answer ? (r.v0 - p.v0_true).lpNorm<Eigen::Infinity>()
                                            : std::numeric_limits<double>::quiet_NaN();
  state.counters["length"] = r.length;
  state.counters["residual"] = polish ? r.endpoint_residual : r.discretization_error;
  state.counters["newton_ms"] = 1e3 * newton / n;
  state.counters["ipopt_ms"] = 1e3 * ipopt / n;
  state.counters["polish_ms"] = 1e3 * polish_s / n;
}

// Real arms (issue 10): the Panda under the kinetic metric and the UR5e under the pose metric,
// between configurations that a shot from mid-range reaches at s = 1 (so the answer is known).
Problem RealArm(const std::string& name) {
  Problem p;
  if (name == "panda") {
    p.metric = *MakeRobotMetric(*FindBuiltinRobot("panda"), MetricSpec::Kinetic());
    p.q0 = (VectorXd(7) << 0.0, 0.2, 0.0, -1.5, 0.0, 1.8, 0.5).finished();
    p.v0_true = (VectorXd(7) << 0.3, -0.2, 0.2, 0.3, 0.1, -0.2, 0.4).finished();
  } else {
    p.metric = *MakeRobotMetric(*FindBuiltinRobot("ur5e"), MetricSpec::Pose(0.5));
    p.q0 = (VectorXd(6) << 0.3, -1.2, 1.5, -1.0, 1.2, 0.4).finished();
    p.v0_true = (VectorXd(6) << 0.2, -0.1, 0.15, 0.1, -0.2, 0.3).finished();
  }
  p.q1 = ShotTarget(p);
  return p;
}
void BM_PandaKinetic(benchmark::State& state) { Run(state, RealArm("panda"), true); }
void BM_Ur5ePose(benchmark::State& state) { Run(state, RealArm("ur5e"), true); }
BENCHMARK(BM_PandaKinetic)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ur5ePose)->Arg(64)->Unit(benchmark::kMillisecond);

// Default back end (Newton on the block-tridiagonal Hessian; no bound is active in these cases).
void BM_Kinetic2R(benchmark::State& state) { Run(state, Kinetic2R(), true); }
void BM_Kinetic2RUnpolished(benchmark::State& state) { Run(state, Kinetic2R(), false); }
void BM_Combined3R(benchmark::State& state) { Run(state, Combined3R(), true); }
void BM_Kinetic2RMultiStart(benchmark::State& state) {
  Run(state, Kinetic2R(), true, TwoPointMethod::kAuto, TwoPointSearch::kMultiStart);
}
void BM_Combined3RMultiStart(benchmark::State& state) {
  Run(state, Combined3R(), true, TwoPointMethod::kAuto, TwoPointSearch::kMultiStart);
}
BENCHMARK(BM_Kinetic2RMultiStart)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Combined3RMultiStart)->Arg(64)->Unit(benchmark::kMicrosecond);
// The same with Ipopt only, for comparison (and for problems where bounds are active).
void BM_Kinetic2RIpopt(benchmark::State& state) {
  Run(state, Kinetic2R(), true, TwoPointMethod::kIpopt);
}
void BM_Kinetic2RUnpolishedIpopt(benchmark::State& state) {
  Run(state, Kinetic2R(), false, TwoPointMethod::kIpopt);
}
void BM_Combined3RIpopt(benchmark::State& state) {
  Run(state, Combined3R(), true, TwoPointMethod::kIpopt);
}

BENCHMARK(BM_Kinetic2R)->RangeMultiplier(2)->Range(16, 512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kinetic2RUnpolished)
    ->RangeMultiplier(2)
    ->Range(16, 512)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Combined3R)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kinetic2R)->Arg(4096)->Arg(32768)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Kinetic2RIpopt)->Arg(16)->Arg(64)->Arg(512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kinetic2RUnpolishedIpopt)->Arg(64)->Arg(512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Combined3RIpopt)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kinetic2RIpopt)->Arg(4096)->Arg(32768)->Unit(benchmark::kMillisecond);

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One case for tests/compare_scipy.py: the median process CPU time of `reps` solves (after one
// warm-up; CPU time, so that a loaded machine distorts less) and the answer, as JSON.
int Compare(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s --compare q0a q0b q1a q1b [reps] [nodes] [auto|ipopt]\n",
                 argv[0]);
    return 2;
  }
  const MetricPtr metric = *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic});
  VectorXd q0(2), q1(2);
  q0 << std::atof(argv[2]), std::atof(argv[3]);
  q1 << std::atof(argv[4]), std::atof(argv[5]);
  const int reps = argc > 6 ? std::atoi(argv[6]) : 50;
  TwoPointProblem problem;
  problem.q0 = q0;
  problem.q1 = q1;
  problem.nodes = argc > 7 ? std::atoi(argv[7]) : 64;
  problem.sampling.reset();
  TwoPointSettings options;
  options.search = TwoPointSearch::kLocal;  // matched against one solve_bvp run
  if (argc > 8 && std::strcmp(argv[8], "ipopt") == 0) options.method = TwoPointMethod::kIpopt;
  std::vector<double> times;
  StatusOr<TwoPointResult> r = SolveTwoPoint(*metric, problem, options);
  for (int i = 0; i < std::max(1, reps); ++i) {
    const double t0 = ProcessCpuSeconds();
    r = SolveTwoPoint(*metric, problem, options);
    times.push_back(ProcessCpuSeconds() - t0);
  }
  if (!r.ok()) {
    std::printf("{\"error\": \"%s\"}\n", r.status().ToString().c_str());
    return 1;
  }
  std::sort(times.begin(), times.end());
  std::printf(
      "{\"seconds\": %.9g, \"min_seconds\": %.9g, \"v0\": [%.17g, %.17g], \"length\": %.17g, "
      "\"residual\": %.3g, \"polished\": %s, \"outcome\": \"%s\"}\n",
      times[times.size() / 2], times.front(), r->v0[0], r->v0[1], r->length, r->endpoint_residual,
      r->polish_succeeded ? "true" : "false", TwoPointOutcomeName(r->outcome));
  return 0;
}

}  // namespace
}  // namespace geodesic

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--compare") == 0) return geodesic::Compare(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
