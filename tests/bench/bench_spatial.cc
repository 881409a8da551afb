// SpatialArm benchmarks on the built-in arms (Panda first): M(q), M with ∂M, order-2 evaluation,
// the geodesic acceleration by the generic path (order-1 evaluation + Cholesky, core's
// GeodesicAcceleration) and by the recursive GeodesicForce + Cholesky, KDL's
// ChainDynParam::JntToMass as the anchor, URDF parsing and a URdfCache hit.
//
//   ninja -C build-core bench_spatial && build-core/tests/bench/bench_spatial
//
// Configurations are drawn once (seed 2024) within the joint limits and cycled.

#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Cholesky>
#include <kdl/chaindynparam.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "geodesic/metric.h"
#include "geodesic/spatial_arm.h"
#include "geodesic/urdf_cache.h"

namespace geodesic {
namespace {

constexpr int kConfigs = 64;

std::shared_ptr<const SpatialArm> Arm(const std::string& name) { return *BuiltinSpatialArm(name); }

std::vector<Eigen::VectorXd> Configs(const SpatialArm& arm) {
  std::mt19937_64 rng(2024);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < kConfigs; ++i) {
    Eigen::VectorXd q(arm.dof());
    for (int j = 0; j < arm.dof(); ++j) {
      const JointInfo& info = arm.joints()[j];
      const double lo = std::isfinite(info.lower) ? info.lower : -3.14;
      const double hi = std::isfinite(info.upper) ? info.upper : 3.14;
      q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    qs.push_back(q);
  }
  return qs;
}

class ArmMetric final : public Metric {
 public:
  ArmMetric(std::shared_ptr<const SpatialArm> arm, MetricWeights w) : arm_(std::move(arm)), w_(w) {}
  int dim() const override { return arm_->dof(); }
  std::string Describe() const override { return arm_->name(); }
  void Evaluate(const VectorRef& q, int order, MetricEval* out) const override {
    arm_->WeightedMetric(q, w_, order, out);
  }

 private:
  std::shared_ptr<const SpatialArm> arm_;
  MetricWeights w_;
};

MetricWeights Weights(int which) {
  switch (which) {
    case 0:
      return {0, 0, 1};  // kinetic
    case 1:
      return {1, 0, 0};  // arc length
    default:
      return {1, 0.1, 1};  // all three terms
  }
}

void BM_WeightedMetric(benchmark::State& state, const std::string& name, int order, int weights) {
  const std::shared_ptr<const SpatialArm> arm = Arm(name);
  const std::vector<Eigen::VectorXd> qs = Configs(*arm);
  const MetricWeights w = Weights(weights);
  MetricEval e;
  e.Resize(arm->dof(), order);
  size_t i = 0;
  for (auto _ : state) {
    arm->WeightedMetric(qs[i++ % kConfigs], w, order, &e);
    benchmark::DoNotOptimize(e.g.data());
    benchmark::ClobberMemory();
  }
}

void BM_GeodesicAccelerationGeneric(benchmark::State& state, const std::string& name, int weights) {
  const ArmMetric metric(Arm(name), Weights(weights));
  const std::vector<Eigen::VectorXd> qs = Configs(*Arm(name));
  const Eigen::VectorXd qd = Eigen::VectorXd::LinSpaced(metric.dim(), -1.0, 1.2);
  GeometryWorkspace ws;
  Eigen::VectorXd acc(metric.dim());
  size_t i = 0;
  for (auto _ : state) {
    const bool ok = GeodesicAcceleration(metric, qs[i++ % kConfigs], qd, &ws, &acc);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(acc.data());
  }
}

void BM_GeodesicForce(benchmark::State& state, const std::string& name, int weights) {
  const std::shared_ptr<const SpatialArm> arm = Arm(name);
  const std::vector<Eigen::VectorXd> qs = Configs(*arm);
  const MetricWeights w = Weights(weights);
  const int n = arm->dof();
  const Eigen::VectorXd qd = Eigen::VectorXd::LinSpaced(n, -1.0, 1.2);
  Eigen::MatrixXd g(n, n);
  Eigen::VectorXd r(n), acc(n);
  Eigen::LLT<Eigen::MatrixXd> llt(n);
  size_t i = 0;
  for (auto _ : state) {
    arm->GeodesicForce(qs[i++ % kConfigs], qd, w, &g, &r);
    llt.compute(g);
    acc = r;
    llt.solveInPlace(acc);
    benchmark::DoNotOptimize(acc.data());
  }
}

void BM_KdlJntToMass(benchmark::State& state, const std::string& name) {
  const std::shared_ptr<const SpatialArm> arm = Arm(name);
  KDL::Tree tree;
  KDL::Chain chain;
  if (!kdl_parser::treeFromString(std::string(BuiltinSpatialArmUrdf(name)), tree) ||
      !tree.getChain(arm->base_link(), arm->end_effector_link(), chain)) {
    state.SkipWithError("KDL could not load the arm");
    return;
  }
  KDL::ChainDynParam dyn(chain, KDL::Vector::Zero());
  const std::vector<Eigen::VectorXd> qs = Configs(*arm);
  std::vector<KDL::JntArray> kq;
  for (const Eigen::VectorXd& q : qs) {
    KDL::JntArray a(static_cast<unsigned>(q.size()));
    a.data = q;
    kq.push_back(a);
  }
  KDL::JntSpaceInertiaMatrix h(chain.getNrOfJoints());
  size_t i = 0;
  for (auto _ : state) {
    dyn.JntToMass(kq[i++ % kConfigs], h);
    benchmark::DoNotOptimize(h.data.data());
  }
}

UrdfOptions PandaOptions() {
  UrdfOptions o;
  o.end_effector_link = "panda_hand_tcp";
  return o;
}

void BM_ParsePandaUrdf(benchmark::State& state) {
  const std::string text(BuiltinSpatialArmUrdf("panda"));
  for (auto _ : state) {
    StatusOr<std::shared_ptr<const SpatialArm>> arm = SpatialArm::FromUrdf(text, PandaOptions());
    benchmark::DoNotOptimize(arm);
  }
}

void BM_UrdfCacheHitPanda(benchmark::State& state) {
  const std::string text(BuiltinSpatialArmUrdf("panda"));
  UrdfCache cache;
  if (!cache.Get(text, PandaOptions()).ok()) state.SkipWithError("parse failed");
  for (auto _ : state) {
    StatusOr<std::shared_ptr<const SpatialArm>> arm = cache.Get(text, PandaOptions());
    benchmark::DoNotOptimize(arm);
  }
  state.counters["hits"] = static_cast<double>(cache.stats().hits);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(text.size()));
}

}  // namespace

BENCHMARK_CAPTURE(BM_WeightedMetric, panda_M, std::string("panda"), 0, 0);
BENCHMARK_CAPTURE(BM_WeightedMetric, panda_M_dM, std::string("panda"), 1, 0);
BENCHMARK_CAPTURE(BM_WeightedMetric, panda_M_order2, std::string("panda"), 2, 0);
BENCHMARK_CAPTURE(BM_WeightedMetric, panda_arc_order1, std::string("panda"), 1, 1);
BENCHMARK_CAPTURE(BM_WeightedMetric, panda_all_order1, std::string("panda"), 1, 2);
BENCHMARK_CAPTURE(BM_WeightedMetric, panda_all_order2, std::string("panda"), 2, 2);
BENCHMARK_CAPTURE(BM_KdlJntToMass, panda, std::string("panda"));
BENCHMARK_CAPTURE(BM_GeodesicAccelerationGeneric, panda_kinetic, std::string("panda"), 0);
BENCHMARK_CAPTURE(BM_GeodesicForce, panda_kinetic, std::string("panda"), 0);
BENCHMARK_CAPTURE(BM_GeodesicAccelerationGeneric, panda_all, std::string("panda"), 2);
BENCHMARK_CAPTURE(BM_GeodesicForce, panda_all, std::string("panda"), 2);
BENCHMARK_CAPTURE(BM_WeightedMetric, iiwa14_M_dM, std::string("iiwa14"), 1, 0);
BENCHMARK_CAPTURE(BM_WeightedMetric, ur5e_M_dM, std::string("ur5e"), 1, 0);
BENCHMARK_CAPTURE(BM_KdlJntToMass, ur5e, std::string("ur5e"));
BENCHMARK(BM_ParsePandaUrdf);
BENCHMARK(BM_UrdfCacheHitPanda);

}  // namespace geodesic

BENCHMARK_MAIN();
