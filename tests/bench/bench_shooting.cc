// Shooting benchmarks: the paper's three cases at rtol 1e-10 (atol 1e-12), 101 samples.
//
//   ninja -C build-core bench_shooting && build-core/tests/bench/bench_shooting
//
// Counters: steps (accepted), rejected, evals (metric evaluations) and samples per solve.

#include <numbers>

#include <benchmark/benchmark.h>

#include "geodesic/manifolds.h"
#include "geodesic/metric.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/robots.h"
#include "geodesic/shooting.h"

namespace geodesic {
namespace {

struct Case {
  MetricPtr metric;
  VectorXd q0, qd0;
};

Case PaperCase(char which) {
  const VectorXd q0ab = (VectorXd(2) << std::numbers::pi / 6, 2 * std::numbers::pi / 3).finished();
  switch (which) {
    case 'a':
      return {*MakeRobotMetric(PaperPlanar2R(), {MetricKind::kArcLength}), q0ab, VectorXd::Ones(2)};
    case 'b':
      return {*MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic}), q0ab, VectorXd::Ones(2)};
    default:
      return {*MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1, 1}), VectorXd::Zero(3),
              VectorXd::Ones(3)};
  }
}

void RunShoot(benchmark::State& state, char which, double t_final, bool exact_samples) {
  const Case c = PaperCase(which);
  ShootingProblem problem{c.q0, c.qd0, t_final, Sampling::Count(static_cast<int>(state.range(0)))};
  ShootingSettings o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.exact_samples = exact_samples;
  ShootingResult last;
  for (auto _ : state) {
    StatusOr<ShootingResult> r = Shoot(*c.metric, problem, o);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    last = std::move(*r);
    benchmark::DoNotOptimize(last.samples.data());
  }
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["rejected"] = static_cast<double>(last.rejected_steps);
  state.counters["evals"] = static_cast<double>(last.metric_evaluations);
  state.counters["samples"] = static_cast<double>(last.samples.size());
  state.counters["t_reached"] = last.t_reached;
}

// Case (a) to t = 1.2 (regular part) and to t = 3 (stops at the workspace boundary, t ≈ 1.33).
BENCHMARK_CAPTURE(RunShoot, case_a_arclength_2R_t1_2, 'a', 1.2, true)->Arg(101);
BENCHMARK_CAPTURE(RunShoot, case_a_arclength_2R_t3_singular, 'a', 3.0, true)->Arg(101);
BENCHMARK_CAPTURE(RunShoot, case_b_kinetic_2R_t3, 'b', 3.0, true)->Arg(2)->Arg(101);
BENCHMARK_CAPTURE(RunShoot, case_b_kinetic_2R_t3_dense_only, 'b', 3.0, false)->Arg(101);
BENCHMARK_CAPTURE(RunShoot, case_c_combined_3R_t3, 'c', 3.0, true)->Arg(2)->Arg(101);

// The hot path alone: one geodesic acceleration (metric + derivatives, Cholesky, solve).
void GeodesicAccelerationOnly(benchmark::State& state, char which) {
  const Case c = PaperCase(which);
  GeometryWorkspace ws;
  VectorXd acc;
  for (auto _ : state) {
    GeodesicAcceleration(*c.metric, c.q0, c.qd0, &ws, &acc);
    benchmark::DoNotOptimize(acc.data());
  }
}
BENCHMARK_CAPTURE(GeodesicAccelerationOnly, kinetic_2R, 'b');
BENCHMARK_CAPTURE(GeodesicAccelerationOnly, combined_3R, 'c');

// Real arms (issue 10): the Panda under the kinetic metric and the UR5e under the pose metric,
// shot to t = 1 at rtol 1e-10 from a mid-range configuration.
struct ArmCase {
  MetricPtr metric;
  VectorXd q0, qd0;
};
ArmCase RealArm(const std::string& name) {
  ArmCase c;
  if (name == "panda") {
    c.metric = *MakeRobotMetric(*FindBuiltinRobot("panda"), MetricSpec::Kinetic());
    c.q0 = (VectorXd(7) << 0.0, 0.2, 0.0, -1.5, 0.0, 1.8, 0.5).finished();
    c.qd0 = (VectorXd(7) << 0.3, -0.2, 0.2, 0.3, 0.1, -0.2, 0.4).finished();
  } else {
    c.metric = *MakeRobotMetric(*FindBuiltinRobot("ur5e"), MetricSpec::Pose(0.5));
    c.q0 = (VectorXd(6) << 0.3, -1.2, 1.5, -1.0, 1.2, 0.4).finished();
    c.qd0 = (VectorXd(6) << 0.2, -0.1, 0.15, 0.1, -0.2, 0.3).finished();
  }
  return c;
}
void ShootRealArm(benchmark::State& state, const std::string& name) {
  const ArmCase c = RealArm(name);
  ShootingProblem problem{c.q0, c.qd0, 1.0, Sampling::Count(static_cast<int>(state.range(0)))};
  ShootingResult last;
  for (auto _ : state) {
    StatusOr<ShootingResult> r = Shoot(*c.metric, problem);
    if (!r.ok() || r->outcome != ShootingOutcome::kCompleted) {
      state.SkipWithError("shot failed");
      return;
    }
    last = std::move(*r);
  }
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["evals"] = static_cast<double>(last.metric_evaluations);
}
BENCHMARK_CAPTURE(ShootRealArm, panda_kinetic_t1, std::string("panda"))->Arg(2)->Arg(101);
BENCHMARK_CAPTURE(ShootRealArm, ur5e_pose_t1, std::string("ur5e"))->Arg(2)->Arg(101);
void GeodesicAccelerationRealArm(benchmark::State& state, const std::string& name) {
  const ArmCase c = RealArm(name);
  GeometryWorkspace ws;
  VectorXd acc;
  for (auto _ : state) {
    GeodesicAcceleration(*c.metric, c.q0, c.qd0, &ws, &acc);
    benchmark::DoNotOptimize(acc.data());
  }
}
BENCHMARK_CAPTURE(GeodesicAccelerationRealArm, panda_kinetic, std::string("panda"));
BENCHMARK_CAPTURE(GeodesicAccelerationRealArm, ur5e_pose, std::string("ur5e"));

}  // namespace
}  // namespace geodesic

BENCHMARK_MAIN();
