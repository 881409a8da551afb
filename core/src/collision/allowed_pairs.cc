// DeriveAllowedBodyPairs: MoveIt setup assistant's "never" and "always" rules by seeded sampling.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geodesic/collision.h"

namespace geodesic {

namespace {

// splitmix64 (Steele, Lea & Flood 2014): the same stream on every platform and standard library.
class SplitMix64 {
 public:
  explicit SplitMix64(unsigned long long seed) : state_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() {
    unsigned long long z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }

 private:
  unsigned long long state_;
};

struct PlacedSphere {
  int body;
  Eigen::Vector3d center;  // body frame
  double radius;
};

// Whether some sphere of body a overlaps some sphere of body b (world centres in `world`).
bool Overlap(const std::vector<PlacedSphere>& spheres, const std::vector<int>& begin,
             const Eigen::Matrix3Xd& world, int a, int b) {
  for (int s = begin[a]; s < begin[a + 1]; ++s) {
    for (int t = begin[b]; t < begin[b + 1]; ++t) {
      const double reach = spheres[s].radius + spheres[t].radius;
      if ((world.col(s) - world.col(t)).squaredNorm() < reach * reach) return true;
    }
  }
  return false;
}

}  // namespace

StatusOr<std::vector<std::pair<int, int>>> DeriveAllowedBodyPairs(
    const Robot& robot, const std::vector<CollisionSphere>& spheres,
    const AllowedPairOptions& options, std::vector<BodyPairOverlap>* report) {
  if (options.samples < 1) return InvalidArgumentError("samples", "must be >= 1");
  const int bodies = robot.body_count(), n = robot.dof();
  std::vector<PlacedSphere> placed;
  for (size_t i = 0; i < spheres.size(); ++i) {
    const std::optional<LinkFrame> f = robot.FindLink(spheres[i].link);
    if (!f) {
      return InvalidArgumentError("spheres[" + std::to_string(i) + "].link",
                                  "'" + spheres[i].link + "' is not a link of " + robot.name());
    }
    placed.push_back({f->body, f->rotation * spheres[i].center + f->position, spheres[i].radius});
  }
  std::stable_sort(placed.begin(), placed.end(),
                   [](const PlacedSphere& a, const PlacedSphere& b) { return a.body < b.body; });
  std::vector<int> begin(static_cast<size_t>(bodies) + 1, 0);
  for (const PlacedSphere& s : placed) ++begin[static_cast<size_t>(s.body) + 1];
  for (int b = 0; b < bodies; ++b) begin[b + 1] += begin[b];

  std::vector<BodyPairOverlap> pairs;
  for (int a = 0; a < bodies; ++a) {
    for (int b = a + 2; b < bodies; ++b) {
      if (begin[a] == begin[a + 1] || begin[b] == begin[b + 1]) continue;
      pairs.push_back({a, b, 0, false});
    }
  }
  // Joint ranges: the limits, or [−π, π] where a limit is infinite.
  Eigen::VectorXd lo(n), hi(n);
  for (int j = 0; j < n; ++j) {
    const JointInfo& info = robot.joints()[j];
    const bool bounded = std::isfinite(info.lower) && std::isfinite(info.upper);
    lo[j] = bounded ? info.lower : -std::numbers::pi;
    hi[j] = bounded ? info.upper : std::numbers::pi;
  }
  BodyKinematics kin;
  Eigen::Matrix3Xd world(3, static_cast<Eigen::Index>(placed.size()));
  const auto place = [&](const Eigen::VectorXd& q) {
    robot.ComputeBodyKinematics(q, &kin);
    for (size_t s = 0; s < placed.size(); ++s) {
      world.col(static_cast<Eigen::Index>(s)) =
          kin.rotation[placed[s].body] * placed[s].center + kin.position.col(placed[s].body);
    }
  };
  // The reference configuration (reported only): q = 0, or the limits' midpoint where 0 is out.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) {
    if (q[j] < lo[j] || q[j] > hi[j]) q[j] = 0.5 * (lo[j] + hi[j]);
  }
  place(q);
  for (BodyPairOverlap& p : pairs) p.at_zero = Overlap(placed, begin, world, p.a, p.b);

  SplitMix64 rng(options.seed);
  for (int k = 0; k < options.samples; ++k) {
    for (int j = 0; j < n; ++j) q[j] = lo[j] + (hi[j] - lo[j]) * rng.Uniform();
    place(q);
    for (BodyPairOverlap& p : pairs) p.overlapping += Overlap(placed, begin, world, p.a, p.b);
  }
  std::vector<std::pair<int, int>> allowed;
  for (const BodyPairOverlap& p : pairs) {
    if (p.overlapping == 0 || p.overlapping == options.samples) allowed.emplace_back(p.a, p.b);
  }
  if (report != nullptr) *report = std::move(pairs);
  return allowed;
}

}  // namespace geodesic
