// The hot path allocates nothing once its workspace is warm: GeodesicAcceleration for every
// metric, and the Dopri5 step loop (allocations do not grow with the number of steps).
//
// Counts calls to malloc (used by Eigen and by the global operator new) made by this thread
// while a counter is armed, by interposing glibc's malloc family. Sanitizers interpose malloc
// themselves, so under ASan/TSan the tests are skipped.

#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "geodesic/integrator.h"
#include "geodesic/manifolds.h"
#include "geodesic/metric.h"
#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"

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

TEST(HotPath, CounterSeesEigenAllocations) {
  if (!GEODESIC_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under sanitizers";
  AllocationCounter counter;
  VectorXd v(1000);
  v.setZero();
  EXPECT_GE(counter.count(), 1);
}

TEST(HotPath, GeodesicAccelerationDoesNotAllocate) {
  if (!GEODESIC_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under sanitizers";
  const auto arm5 = *PlanarArm::Create("arm5", {1, 1, 1, 1, 1}, {1, 2, 3, 4, 5});
  const MetricPtr metrics[] = {
      *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kArcLength}),
      *MakeRobotMetric(PaperPlanar2R(), {MetricKind::kKinetic}),
      *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1, 1}),
      *MakeRobotMetric(arm5, {MetricKind::kCombined, 0.5, 2}),
      MakeSphereMetric(),
      MakePoincareMetric(),
  };
  for (const MetricPtr& m : metrics) {
    const int n = m->dim();
    const VectorXd q = VectorXd::LinSpaced(n, 0.4, 1.1);
    const VectorXd qd = VectorXd::Ones(n);
    GeometryWorkspace ws;
    VectorXd acc;
    ASSERT_TRUE(GeodesicAcceleration(*m, q, qd, &ws, &acc));  // warm-up sizes the workspace
    MetricSpeedSquared(*m, q, qd, &ws);
    long allocations;
    {
      AllocationCounter counter;
      for (int i = 0; i < 100; ++i) {
        GeodesicAcceleration(*m, q, qd, &ws, &acc);
        MetricSpeedSquared(*m, q, qd, &ws);
      }
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << m->Describe();
  }
}

TEST(HotPath, Dopri5AllocationsDoNotGrowWithSteps) {
  if (!GEODESIC_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under sanitizers";
  const MetricPtr m = *MakeRobotMetric(PaperPlanar3R(), {MetricKind::kCombined, 1, 1});
  GeometryWorkspace ws;
  VectorXd acc;
  const OdeRhs rhs = [&](double, const VectorXd& y, VectorXd* ydot) {
    if (!GeodesicAcceleration(*m, y.head(3), y.tail(3), &ws, &acc)) return false;
    ydot->resize(6);
    ydot->head(3) = y.tail(3);
    ydot->tail(3) = acc;
    return true;
  };
  VectorXd y0(6);
  y0 << 0, 0, 0, 1, 1, 1;
  const auto count = [&](double t_final, long* steps) {
    Dopri5Options o;
    AllocationCounter counter;
    const Dopri5Result r =
        IntegrateDopri5(rhs, 0.0, y0, t_final, o, [](const Dopri5Step&) { return true; });
    *steps = r.steps;
    return counter.count();
  };
  long short_steps = 0, long_steps = 0;
  count(0.1, &short_steps);  // first-use effects (static storage) are not per-step costs
  const long a = count(0.5, &short_steps);
  const long b = count(5.0, &long_steps);
  EXPECT_GT(long_steps, 5 * short_steps);
  EXPECT_LT(a, 40);  // the integrator's fixed set of state vectors
  EXPECT_EQ(a, b) << "allocations grew with steps: " << short_steps << " steps -> " << a << ", "
                  << long_steps << " steps -> " << b;
}

}  // namespace
}  // namespace geodesic
