// SpatialArm's evaluations allocate nothing once the caller's outputs are sized and the thread's
// workspace is warm: WeightedMetric at every order and weight mix, GeodesicForce, and core's
// generic GeodesicAcceleration on top of WeightedMetric.
//
// Counts malloc calls by this thread while armed, by interposing glibc's malloc family (the same
// machinery as test_allocation.cc); skipped under sanitizers, which interpose malloc themselves.

#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "geodesic/metric.h"
#include "geodesic/spatial_arm.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define GEODESIC_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define GEODESIC_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef GEODESIC_COUNT_ALLOCATIONS
#define GEODESIC_COUNT_ALLOCATIONS 1
#endif

namespace {
thread_local bool g_counting = false;
thread_local long g_allocations = 0;
}  // namespace

#if GEODESIC_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  if (g_counting) ++g_allocations;
  *out = __libc_memalign(alignment, size);
  return *out != nullptr ? 0 : 12;  // ENOMEM
}
}  // extern "C"
#endif

namespace geodesic {
namespace {

class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long count() const { return g_allocations; }
};

TEST(SpatialHotPath, CounterSeesEigenAllocations) {
  if (!GEODESIC_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under sanitizers";
  AllocationCounter counter;
  VectorXd v(1000);
  v.setZero();
  EXPECT_GE(counter.count(), 1);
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

TEST(SpatialHotPath, EvaluationsDoNotAllocateOnceWarm) {
  if (!GEODESIC_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under sanitizers";
  const MetricWeights weights[] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0.2, 0.5}};
  for (const std::string& name : BuiltinSpatialArmNames()) {
    const std::shared_ptr<const SpatialArm> arm = *BuiltinSpatialArm(name);
    const int n = arm->dof();
    const VectorXd q = VectorXd::LinSpaced(n, -0.4, 0.9);
    const VectorXd qd = VectorXd::LinSpaced(n, 1.0, -0.5);
    for (const MetricWeights& w : weights) {
      MetricEval e;
      MatrixXd g;
      VectorXd r, acc;
      const ArmMetric metric(arm, w);
      GeometryWorkspace ws;
      // Warm-up: sizes `e`, g, r, acc, ws and this thread's workspace.
      arm->WeightedMetric(q, w, 2, &e);
      arm->GeodesicForce(q, qd, w, &g, &r);
      GeodesicAcceleration(metric, q, qd, &ws, &acc);
      long allocations;
      {
        AllocationCounter counter;
        for (int i = 0; i < 20; ++i) {
          for (int order = 0; order <= 2; ++order) arm->WeightedMetric(q, w, order, &e);
          arm->GeodesicForce(q, qd, w, &g, &r);
          GeodesicAcceleration(metric, q, qd, &ws, &acc);
          arm->EndEffectorPosition(q);
        }
        allocations = counter.count();
      }
      EXPECT_EQ(allocations, 0) << name << " w = (" << w.arc_length << ", " << w.rotation << ", "
                                << w.kinetic << ")";
    }
  }
}

}  // namespace
}  // namespace geodesic
