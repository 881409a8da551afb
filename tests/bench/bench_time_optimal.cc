// Time-optimal scaling benchmarks: a cheap analytic 7-joint path (a quintic per joint, exact
// derivatives up to q''') on grids of 100 .. 100000 intervals, velocity/acceleration limits and
// jerk limits, with Google Benchmark's complexity fit. Counters: path evaluations per solve
// (`evals`, q''' calls included), the time those evaluations cost alone (`eval_us`: evals times
// the per-call cost measured in the same process), the trajectory's duration, the reported peak
// ratios and, with jerk, the refinement iterations and the slowdown against the
// velocity/acceleration optimum.

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>

#include <benchmark/benchmark.h>

#include "geodesic/time_optimal.h"

namespace geodesic {
namespace {

// Evaluation counter shared by the benchmark paths (relaxed atomic: Evaluate() is const).
struct Counted {
  mutable std::atomic<long> evaluations{0};
  void Count() const { evaluations.fetch_add(1, std::memory_order_relaxed); }
};

// The benchmark path: a quintic per joint, q_i(s) = Σ_j c_ij s^j (Horner, no transcendental
// functions), curved enough that velocity and acceleration limits alternate along it.
class PolyPath final : public GeometricPath, public Counted {
 public:
  PolyPath() {
    // Rows: joints; columns: the coefficients of s^0 .. s^5.
    c_ << 0.1, 0.9, 0.8, -2.0, 1.5, -0.4,  //
        -0.4, -0.6, 1.2, 0.5, -2.1, 1.1,   //
        0.3, 1.1, -1.5, 2.2, -0.6, -0.3,   //
        0.0, 0.4, 2.0, -4.0, 3.0, -1.0,    //
        0.5, -0.8, -0.9, 1.9, 0.2, -0.6,   //
        -0.2, 0.7, 0.6, -2.5, 2.4, -0.8,   //
        0.2, -0.5, -1.0, 3.0, -2.8, 0.9;
  }
  int dim() const override { return 7; }
  void Evaluate(double s, VectorXd* q, VectorXd* dq, VectorXd* ddq) const override {
    Count();
    for (int i = 0; i < 7; ++i) {
      const double* c = c_.row(i).data();
      if (q) (*q)[i] = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
      if (dq) (*dq)[i] = c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])));
      if (ddq) (*ddq)[i] = 2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]));
    }
  }
  bool EvaluateThirdDerivative(double s, VectorXd* dddq) const override {
    Count();
    for (int i = 0; i < 7; ++i) {
      const double* c = c_.row(i).data();
      (*dddq)[i] = 6 * c[3] + s * (24 * c[4] + s * 60 * c[5]);
    }
    return true;
  }

 private:
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> c_;
};

// For comparison: one sine per joint, q_i(s) = c_i + d_i s + a_i sin(w_i s + p_i) (7 sin and cos
// per evaluation, several times the cost of the quintic).
class SinePath final : public GeometricPath, public Counted {
 public:
  SinePath() {
    c_ << 0.1, -0.4, 0.3, 0.0, 0.5, -0.2, 0.2;
    d_ << 0.9, -0.6, 1.1, 0.4, -0.8, 0.7, -0.5;
    a_ << 0.15, 0.1, 0.12, 0.2, 0.08, 0.1, 0.14;
    w_ << 1.0, 2.0, 1.5, 3.0, 2.5, 1.0, 2.0;
    w_ *= std::numbers::pi;
    p_ << 0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0;
  }
  int dim() const override { return 7; }
  void Evaluate(double s, VectorXd* q, VectorXd* dq, VectorXd* ddq) const override {
    Count();
    for (int i = 0; i < 7; ++i) {
      const double phase = w_[i] * s + p_[i];
      const double sn = std::sin(phase), cs = std::cos(phase);
      if (q) (*q)[i] = c_[i] + d_[i] * s + a_[i] * sn;
      if (dq) (*dq)[i] = d_[i] + a_[i] * w_[i] * cs;
      if (ddq) (*ddq)[i] = -a_[i] * w_[i] * w_[i] * sn;
    }
  }
  bool EvaluateThirdDerivative(double s, VectorXd* dddq) const override {
    Count();
    for (int i = 0; i < 7; ++i) {
      (*dddq)[i] = -a_[i] * w_[i] * w_[i] * w_[i] * std::cos(w_[i] * s + p_[i]);
    }
    return true;
  }

 private:
  Eigen::Matrix<double, 7, 1> c_, d_, a_, w_, p_;
};

KinematicLimits Limits(bool jerk) {
  KinematicLimits l;
  l.max_velocity = VectorXd(7);
  l.max_velocity << 1.5, 1.2, 1.8, 1.0, 2.0, 1.6, 1.3;
  l.max_acceleration = VectorXd(7);
  l.max_acceleration << 4.0, 3.0, 5.0, 2.5, 6.0, 4.5, 3.5;
  if (jerk) {
    l.max_jerk = VectorXd(7);
    l.max_jerk << 30.0, 25.0, 40.0, 20.0, 50.0, 35.0, 30.0;
  }
  return l;
}

// Seconds per Evaluate(s, nullptr, &dq, &ddq), measured once per path type.
template <class Path>
double EvalSeconds() {
  static const double seconds = [] {
    const Path path;
    VectorXd dq(7), ddq(7);
    double sink = 0.0;
    const int reps = 200000;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < reps; ++k) {
      path.Evaluate(k * (1.0 / reps), nullptr, &dq, &ddq);
      sink += dq[k % 7];
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(&sink);
    return dt / reps;
  }();
  return seconds;
}

template <class Path>
void BM_PathEvaluate(benchmark::State& state) {
  const Path path;
  VectorXd dq(7), ddq(7);
  double s = 0.0;
  for (auto _ : state) {
    path.Evaluate(s, nullptr, &dq, &ddq);
    benchmark::DoNotOptimize(dq.data());
    benchmark::DoNotOptimize(ddq.data());
    s = s < 1.0 ? s + 1e-6 : 0.0;
  }
}

template <class Path>
void Run(benchmark::State& state, bool jerk, int check_points, bool between_grid_points = true) {
  const auto path = std::make_shared<Path>();
  TimeOptimalOptions options;
  options.grid_intervals = static_cast<int>(state.range(0));
  options.check_points_per_piece = check_points;
  options.limits_between_grid_points = between_grid_points;
  const KinematicLimits limits = Limits(jerk);
  TimeOptimalTrajectory r;
  long solves = 0;
  for (auto _ : state) {
    StatusOr<TimeOptimalTrajectory> out = TimeOptimalScaling(path, limits, options);
    if (!out.ok() || !out->has_trajectory()) {
      state.SkipWithError(out.ok() ? out->message.c_str() : out.status().ToString().c_str());
      return;
    }
    r = std::move(*out);
    // (Not DoNotOptimize on a double: with GCC, this benchmark version's "+m,r" constraint
    // clobbered the value.)
    benchmark::DoNotOptimize(r.time_law.pieces.data());
    ++solves;
  }
  const double evals = static_cast<double>(path->evaluations.load()) / static_cast<double>(solves);
  state.counters["evals"] = evals;
  state.counters["eval_us"] = 1e6 * evals * EvalSeconds<Path>();
  state.counters["T_s"] = r.duration;
  state.counters["peak_v"] = r.peaks.velocity;
  state.counters["peak_a"] = r.peaks.acceleration;
  if (!jerk) {
    state.counters["passes"] = r.dense_passes;
    state.counters["price"] = r.duration / r.grid_duration;
  }
  if (jerk) {
    state.counters["iters"] = r.jerk_iterations;
    state.counters["slowdown"] = r.jerk_slowdown;
    state.counters["peak_j"] = r.peaks.jerk;
  }
  state.SetComplexityN(state.range(0));
}

// The default: velocity/acceleration limits kept between grid points (interval bounds from 3
// interior points per interval, tightening passes).
void BM_TimeOptimal(benchmark::State& state) { Run<PolyPath>(state, false, 3); }
// The grid-point optimum only (limits_between_grid_points = false), its peaks still measured at
// 3 interior points per interval: the difference to BM_TimeOptimal is the tightening's cost.
void BM_TimeOptimalGridOnly(benchmark::State& state) { Run<PolyPath>(state, false, 3, false); }
// The grid-point optimum without interior check points (peaks and active constraints from the
// grid points only).
void BM_TimeOptimalNoCheck(benchmark::State& state) { Run<PolyPath>(state, false, 0, false); }
void BM_TimeOptimalSine(benchmark::State& state) { Run<SinePath>(state, false, 3); }
void BM_TimeOptimalJerk(benchmark::State& state) { Run<PolyPath>(state, true, 3); }

BENCHMARK_TEMPLATE(BM_PathEvaluate, PolyPath);
BENCHMARK_TEMPLATE(BM_PathEvaluate, SinePath);
BENCHMARK(BM_TimeOptimal)
    ->RangeMultiplier(10)
    ->Range(100, 100000)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_TimeOptimalGridOnly)
    ->RangeMultiplier(10)
    ->Range(100, 100000)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_TimeOptimalNoCheck)
    ->RangeMultiplier(10)
    ->Range(100, 100000)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_TimeOptimalSine)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TimeOptimalJerk)
    ->RangeMultiplier(10)
    ->Range(100, 100000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

}  // namespace
}  // namespace geodesic

BENCHMARK_MAIN();
