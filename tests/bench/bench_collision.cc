// The sphere collision checker on the Panda (66 spheres) in the example shelf scene
// (examples/scenes/panda_shelf.json: the table, 10 shelf boxes and a crate), and in the same
// scene moved 100 m away (the broad phase rejects every body: the cost of a scene that is far),
// against an empty scene (self-collision only). Per configuration: Clearance (the smallest
// signed distance), Proximity (every pair within 5 cm with its gradient, the optimizer's
// query), and the dense check of a path.
//
//   ninja -C build bench_collision && build/tests/bench/bench_collision

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/scene_json.h"
#include "geodesic/collision.h"
#include "geodesic/geodesic_path.h"
#include "geodesic/path_clearance.h"
#include "geodesic/spatial_arm.h"

namespace geodesic {
namespace {

enum SceneKind { kShelf = 0, kFarAway = 1, kSelfOnly = 2, kShelfNoSelf = 3 };

Scene MakeScene(int kind) {
  Scene scene = testing::PandaShelfScene();
  if (kind == kFarAway) {
    const Eigen::Vector3d far(100.0, 0.0, 0.0);
    for (Obstacle& o : scene.obstacles) {
      if (auto* b = std::get_if<BoxShape>(&o.shape)) b->center += far;
      if (auto* h = std::get_if<HalfSpaceShape>(&o.shape)) h->point.z() -= 100.0;
    }
  } else if (kind == kSelfOnly) {
    scene.obstacles.clear();
    scene.allowed.clear();
  } else if (kind == kShelfNoSelf) {
    scene.disable_self_collision = true;
  }
  return scene;
}

std::vector<Eigen::VectorXd> Configurations(const Robot& robot, int count) {
  std::mt19937_64 rng(7);
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd q(robot.dof());
    for (int j = 0; j < robot.dof(); ++j) {
      q[j] = std::uniform_real_distribution<double>(robot.joints()[j].lower,
                                                    robot.joints()[j].upper)(rng);
    }
    out.push_back(q);
  }
  return out;
}

const char* Label(int kind) {
  switch (kind) {
    case kShelf:
      return "shelf";
    case kFarAway:
      return "shelf moved 100 m away";
    case kSelfOnly:
      return "empty scene (self-collision only)";
    default:
      return "shelf, self-collision off";
  }
}

void BM_Clearance(benchmark::State& state) {
  const auto panda = *BuiltinSpatialArm("panda");
  const auto checker =
      *CollisionChecker::Create(panda, MakeScene(static_cast<int>(state.range(0))));
  const std::vector<Eigen::VectorXd> qs = Configurations(*panda, 256);
  CollisionWorkspace ws;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(checker->Clearance(qs[i++ % qs.size()], &ws).distance);
  }
  state.SetLabel(Label(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_Clearance)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

void BM_Proximity5cm(benchmark::State& state) {
  const auto panda = *BuiltinSpatialArm("panda");
  const auto checker =
      *CollisionChecker::Create(panda, MakeScene(static_cast<int>(state.range(0))));
  const std::vector<Eigen::VectorXd> qs = Configurations(*panda, 256);
  CollisionWorkspace ws;
  ProximityResult out;
  size_t i = 0, pairs = 0;
  for (auto _ : state) {
    checker->Proximity(qs[i++ % qs.size()], 0.05, &ws, &out);
    pairs += out.pairs.size();
  }
  state.counters["pairs"] = benchmark::Counter(static_cast<double>(pairs) / state.iterations());
  state.SetLabel(Label(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_Proximity5cm)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// The dense check of a straight joint-space line (MakeNodePath, 16 nodes) from the ready pose
// to a free configuration beside the shelf: per path, with its configuration count.
void BM_DensePathCheck(benchmark::State& state) {
  const auto panda = *BuiltinSpatialArm("panda");
  const auto checker =
      *CollisionChecker::Create(panda, MakeScene(static_cast<int>(state.range(0))));
  Eigen::VectorXd a(7), b(7);
  a << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  b << 1.2, -0.3, 0.2, -1.8, 0.1, 1.9, 0.3;
  std::vector<Eigen::VectorXd> nodes;
  PathClearanceOptions options;
  for (int k = 0; k <= 16; ++k) {
    nodes.push_back(a + (b - a) * (k / 16.0));
    options.knots.push_back(k / 16.0);
  }
  const GeometricPathPtr path = *MakeNodePath(nodes);
  CollisionWorkspace ws;
  long configurations = 0;
  for (auto _ : state) {
    const StatusOr<PathClearance> r = CheckPathClearance(*checker, *path, options, &ws);
    configurations = r->configurations_checked;
    benchmark::DoNotOptimize(r->min_distance);
  }
  state.counters["configurations"] = static_cast<double>(configurations);
  state.SetLabel(Label(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_DensePathCheck)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace geodesic

BENCHMARK_MAIN();
