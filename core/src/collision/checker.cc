// CollisionChecker: building it from (robot, scene) and its queries.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "common/format.h"
#include "geodesic/collision.h"
#include "geodesic/planar_arm.h"

namespace geodesic {

using internal::FormatDouble;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A planar arm's link radii as spheres (scene.h's covering rule): m = ceil(2 l / r) + 1 spheres
// of radius r from joint i (x = 0) to the tip (x = l), spacing l / (m − 1) <= r / 2.
Status PlanarSpheres(const PlanarArm& arm, const std::vector<double>& radii, int max_spheres,
                     std::vector<CollisionSphere>* out) {
  const std::string field = "scene.robot_geometry.planar_link_radii";
  if (static_cast<int>(radii.size()) != arm.dof()) {
    return InvalidArgumentError(field, "expected " + std::to_string(arm.dof()) +
                                           " entries (one per link), got " +
                                           std::to_string(radii.size()));
  }
  double total = 0.0;
  for (int i = 0; i < arm.dof(); ++i) {
    if (radii[i] > 0.0) total += std::ceil(2.0 * arm.lengths()[i] / radii[i]) + 1.0;
  }
  if (total > max_spheres) {
    return InvalidArgumentError("scene.robot_geometry",
                                "the planar link radii make " + FormatDouble(total) +
                                    " spheres; at most " + std::to_string(max_spheres) +
                                    " are accepted");
  }
  for (int i = 0; i < arm.dof(); ++i) {
    const double r = radii[i], l = arm.lengths()[i];
    if (!(r > 0.0)) continue;
    const int m = static_cast<int>(std::ceil(2.0 * l / r)) + 1;
    for (int k = 0; k < m; ++k) {
      out->push_back(
          {"link" + std::to_string(i + 1), Eigen::Vector3d(l * k / (m - 1), 0.0, 0.0), r});
    }
  }
  return OkStatus();
}

}  // namespace

// Builds a CollisionChecker; friend of it. Create() runs these steps in order.
class CollisionCheckerBuilder {
 public:
  static StatusOr<std::shared_ptr<const CollisionChecker>> Build(RobotPtr robot, const Scene& scene,
                                                                 const SceneLimits& limits);

 private:
  // The spheres the scene or the robot gives, link frames, with the field that names each
  // (empty for the robot's own).
  static Status SourceSpheres(const Robot& robot, const Scene& scene, const SceneLimits& limits,
                              std::vector<CollisionSphere>* spheres, std::string* field);
  // The spheres on their bodies, sorted by body; body ranges and bounding balls.
  static Status PlaceSpheres(const std::vector<CollisionSphere>& source, const std::string& field,
                             CollisionChecker* c);
  // The scene's allowed contacts: excluded (sphere, obstacle) pairs and allowed body pairs.
  static Status AllowContacts(const Scene& scene, CollisionChecker* c,
                              std::vector<std::pair<int, int>>* allowed_bodies);
  // The body pairs checked for self-collision and the allowed list the answer reports.
  static void PairBodies(std::vector<std::pair<int, int>> allowed, CollisionChecker* c);
  // The sphere pairs of each checked body pair, less the rigid ones (distance independent of q).
  static void PairSpheres(CollisionChecker* c);
};

Status CollisionCheckerBuilder::SourceSpheres(const Robot& robot, const Scene& scene,
                                              const SceneLimits& limits,
                                              std::vector<CollisionSphere>* spheres,
                                              std::string* field) {
  const RobotGeometry& g = scene.robot_geometry;
  if (!g.spheres.empty()) {
    *spheres = g.spheres;
    *field = "scene.robot_geometry.spheres";
    return OkStatus();
  }
  if (!g.planar_link_radii.empty()) {
    const auto* planar = dynamic_cast<const PlanarArm*>(&robot);
    if (planar == nullptr) {
      return InvalidArgumentError(
          "scene.robot_geometry.planar_link_radii",
          "is for planar arms; '" + robot.name() + "' takes spheres by link");
    }
    field->clear();
    return PlanarSpheres(*planar, g.planar_link_radii, limits.max_robot_spheres, spheres);
  }
  if (robot.collision_spheres().empty()) {
    const std::string& note = robot.collision_note();
    return FailedPreconditionError(
        "scene.robot_geometry",
        robot.name() + " has no collision model; send one in the request (spheres by link)" +
            (note.empty() ? "" : " (" + note + ")"));
  }
  *spheres = robot.collision_spheres();
  field->clear();
  return OkStatus();
}

Status CollisionCheckerBuilder::PlaceSpheres(const std::vector<CollisionSphere>& source,
                                             const std::string& field, CollisionChecker* c) {
  const Robot& robot = *c->robot_;
  const int bodies = robot.body_count();
  std::vector<RobotSphere> placed;
  placed.reserve(source.size());
  for (size_t i = 0; i < source.size(); ++i) {
    const CollisionSphere& s = source[i];
    const std::optional<LinkFrame> frame = robot.FindLink(s.link);
    if (!frame || frame->body < 0 || frame->body >= bodies) {
      if (field.empty()) {
        return InternalError("collision sphere on unknown link '" + s.link + "'");
      }
      return InvalidArgumentError(field + "[" + std::to_string(i) + "].link",
                                  "'" + s.link + "' is not a link of " + robot.name());
    }
    placed.push_back({s.link, frame->body, frame->rotation * s.center + frame->position, s.radius});
  }
  std::stable_sort(placed.begin(), placed.end(),
                   [](const RobotSphere& a, const RobotSphere& b) { return a.body < b.body; });
  c->spheres_ = std::move(placed);
  c->body_begin_.assign(static_cast<size_t>(bodies) + 1, 0);
  for (const RobotSphere& s : c->spheres_) ++c->body_begin_[static_cast<size_t>(s.body) + 1];
  for (int b = 0; b < bodies; ++b) c->body_begin_[b + 1] += c->body_begin_[b];
  // Each body's bounding ball: centred at the mean of its centres, enclosing every sphere.
  c->body_bound_center_.assign(bodies, Eigen::Vector3d::Zero());
  c->body_bound_radius_.assign(bodies, 0.0);
  for (int b = 0; b < bodies; ++b) {
    const int begin = c->body_begin_[b], end = c->body_begin_[b + 1];
    if (begin == end) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int s = begin; s < end; ++s) mean += c->spheres_[s].center;
    mean /= end - begin;
    double radius = 0.0;
    for (int s = begin; s < end; ++s) {
      radius = std::max(radius, (c->spheres_[s].center - mean).norm() + c->spheres_[s].radius);
    }
    c->body_bound_center_[b] = mean;
    c->body_bound_radius_[b] = radius;
  }
  return OkStatus();
}

Status CollisionCheckerBuilder::AllowContacts(const Scene& scene, CollisionChecker* c,
                                              std::vector<std::pair<int, int>>* allowed_bodies) {
  const Robot& robot = *c->robot_;
  std::unordered_map<std::string, int> obstacle_index;
  for (size_t o = 0; o < c->obstacles_.size(); ++o) {
    obstacle_index.emplace(c->obstacles_[o].id, static_cast<int>(o));
  }
  for (size_t i = 0; i < scene.allowed.size(); ++i) {
    const AllowedContact& a = scene.allowed[i];
    const std::string field = "scene.allowed[" + std::to_string(i) + "]";
    if (!robot.FindLink(a.link)) {
      return InvalidArgumentError(field + ".link",
                                  "'" + a.link + "' is not a link of " + robot.name());
    }
    if (!a.obstacle_id.empty()) {
      const int o = obstacle_index.at(a.obstacle_id);  // Scene::Validate checked it exists
      for (size_t s = 0; s < c->spheres_.size(); ++s) {
        if (c->spheres_[s].link == a.link) c->excluded_.emplace_back(static_cast<int>(s), o);
      }
      continue;
    }
    const std::optional<LinkFrame> other = robot.FindLink(a.other_link);
    if (!other) {
      return InvalidArgumentError(field + ".other_link",
                                  "'" + a.other_link + "' is not a link of " + robot.name());
    }
    const int ba = robot.FindLink(a.link)->body, bb = other->body;
    if (ba != bb) allowed_bodies->emplace_back(std::min(ba, bb), std::max(ba, bb));
  }
  std::sort(c->excluded_.begin(), c->excluded_.end());
  c->excluded_.erase(std::unique(c->excluded_.begin(), c->excluded_.end()), c->excluded_.end());
  return OkStatus();
}

void CollisionCheckerBuilder::PairBodies(std::vector<std::pair<int, int>> allowed,
                                         CollisionChecker* c) {
  if (!c->self_collision_) return;
  const int bodies = c->robot_->body_count();
  for (int b = 0; b + 1 < bodies; ++b) allowed.emplace_back(b, b + 1);
  for (const std::pair<int, int>& p : c->robot_->allowed_body_pairs()) allowed.push_back(p);
  std::sort(allowed.begin(), allowed.end());
  allowed.erase(std::unique(allowed.begin(), allowed.end()), allowed.end());
  c->allowed_pairs_ = allowed;
  for (int a = 0; a < bodies; ++a) {
    if (c->body_begin_[a] == c->body_begin_[a + 1]) continue;
    for (int b = a + 1; b < bodies; ++b) {
      if (c->body_begin_[b] == c->body_begin_[b + 1]) continue;
      if (std::binary_search(allowed.begin(), allowed.end(), std::make_pair(a, b))) continue;
      c->self_pairs_.emplace_back(a, b);
    }
  }
}

void CollisionCheckerBuilder::PairSpheres(CollisionChecker* c) {
  // A pair whose distance is the same at kRigidProbes fixed configurations (within 1e-12 m) is
  // rigid: its distance is an analytic function of q, so it is constant. Such a pair is either
  // always or never within the margin, whatever the path (the Panda's link5 and link7 have two,
  // 2.9 and 7.5 mm apart through joint 6's axis), so it is left out, as MoveIt leaves out link
  // pairs that always or never collide.
  constexpr int kRigidProbes = 6;
  const Robot& robot = *c->robot_;
  const int n = robot.dof();
  std::vector<Eigen::Matrix3Xd> probes;
  BodyKinematics kin;
  for (int k = 0; k < kRigidProbes; ++k) {
    Eigen::VectorXd q(n);
    for (int j = 0; j < n; ++j) {
      const JointInfo& info = robot.joints()[j];
      const double lo = std::isfinite(info.lower) ? info.lower : -3.0;
      const double hi = std::isfinite(info.upper) ? info.upper : 3.0;
      // Fixed, irrational fractions of the range (the golden ratio's multiples mod 1).
      const double t = std::fmod(0.5 + 0.6180339887498949 * (k * n + j + 1), 1.0);
      q[j] = lo + (hi - lo) * t;
    }
    robot.ComputeBodyKinematics(q, &kin);
    Eigen::Matrix3Xd world(3, static_cast<Eigen::Index>(c->spheres_.size()));
    for (size_t s = 0; s < c->spheres_.size(); ++s) {
      const RobotSphere& sp = c->spheres_[s];
      world.col(static_cast<Eigen::Index>(s)) =
          kin.rotation[sp.body] * sp.center + kin.position.col(sp.body);
    }
    probes.push_back(std::move(world));
  }
  c->self_begin_.assign(1, 0);
  for (const auto& [a, b] : c->self_pairs_) {
    for (int s = c->body_begin_[a]; s < c->body_begin_[a + 1]; ++s) {
      for (int t = c->body_begin_[b]; t < c->body_begin_[b + 1]; ++t) {
        double lo = kInf, hi = -kInf;
        for (const Eigen::Matrix3Xd& w : probes) {
          const double d = (w.col(s) - w.col(t)).norm();
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
        if (hi - lo <= 1e-12) {
          c->rigid_pairs_.emplace_back(s, t);
        } else {
          c->self_spheres_.emplace_back(s, t);
        }
      }
    }
    c->self_begin_.push_back(static_cast<int>(c->self_spheres_.size()));
  }
}

StatusOr<std::shared_ptr<const CollisionChecker>> CollisionCheckerBuilder::Build(
    RobotPtr robot, const Scene& scene, const SceneLimits& limits) {
  if (!robot) return InvalidArgumentError("robot", "is required");
  GEODESIC_RETURN_IF_ERROR(scene.Validate(limits));
  auto c = std::shared_ptr<CollisionChecker>(new CollisionChecker());
  c->robot_ = std::move(robot);
  c->margin_ = scene.margin;
  c->self_collision_ = !scene.disable_self_collision;
  c->obstacles_ = scene.obstacles;
  for (const Obstacle& o : scene.obstacles) c->geometry_.push_back(ObstacleGeometry::From(o.shape));
  for (const JointInfo& j : c->robot_->joints()) {
    c->prismatic_.push_back(j.type == JointType::kPrismatic ? 1 : 0);
  }
  std::vector<CollisionSphere> source;
  std::string field;
  GEODESIC_RETURN_IF_ERROR(SourceSpheres(*c->robot_, scene, limits, &source, &field));
  GEODESIC_RETURN_IF_ERROR(PlaceSpheres(source, field, c.get()));
  std::vector<std::pair<int, int>> allowed;
  GEODESIC_RETURN_IF_ERROR(AllowContacts(scene, c.get(), &allowed));
  PairBodies(std::move(allowed), c.get());
  PairSpheres(c.get());
  return std::shared_ptr<const CollisionChecker>(std::move(c));
}

StatusOr<std::shared_ptr<const CollisionChecker>> CollisionChecker::Create(
    RobotPtr robot, const Scene& scene, const SceneLimits& limits) {
  return CollisionCheckerBuilder::Build(std::move(robot), scene, limits);
}

// ---------------------------------------------------------------------------------------------
// Queries.

bool CollisionChecker::has_pairs() const {
  return (!spheres_.empty() && !obstacles_.empty()) || !self_pairs_.empty();
}

bool CollisionChecker::Excluded(int sphere, int obstacle) const {
  return !excluded_.empty() &&
         std::binary_search(excluded_.begin(), excluded_.end(), std::make_pair(sphere, obstacle));
}

void CollisionChecker::Prepare(const VectorRef& q, CollisionWorkspace* ws) const {
  robot_->ComputeBodyKinematics(q, &ws->kinematics);
  const int bodies = robot_->body_count();
  if (ws->centers.cols() != static_cast<Eigen::Index>(spheres_.size())) {
    ws->centers.resize(3, static_cast<Eigen::Index>(spheres_.size()));
  }
  if (ws->body_centers.cols() != bodies) ws->body_centers.resize(3, bodies);
  ws->body_done.assign(bodies, 0);
  for (int b = 0; b < bodies; ++b) {
    ws->body_centers.col(b) =
        ws->kinematics.rotation[b] * body_bound_center_[b] + ws->kinematics.position.col(b);
  }
}

void CollisionChecker::ComputeCenters(int b, CollisionWorkspace* ws) const {
  if (ws->body_done[b]) return;
  const Eigen::Matrix3d& r = ws->kinematics.rotation[b];
  const Eigen::Vector3d p = ws->kinematics.position.col(b);
  for (int s = body_begin_[b]; s < body_begin_[b + 1]; ++s) {
    ws->centers.col(s) = r * spheres_[s].center + p;
  }
  ws->body_done[b] = 1;
}

const Eigen::Matrix3Xd& CollisionChecker::SphereCenters(const VectorRef& q,
                                                        CollisionWorkspace* ws) const {
  Prepare(q, ws);
  for (int b = 0; b < robot_->body_count(); ++b) ComputeCenters(b, ws);
  return ws->centers;
}

void CollisionChecker::CollectCandidates(double limit, const double* slack,
                                         CollisionWorkspace* ws) const {
  ws->candidates.clear();
  const int bodies = robot_->body_count();
  // The largest slack of each body's spheres lowers its bound (the path check).
  const auto body_slack = [&](int b) {
    double m = 0.0;
    if (slack != nullptr) {
      for (int s = body_begin_[b]; s < body_begin_[b + 1]; ++s) m = std::max(m, slack[s]);
    }
    return m;
  };
  for (int b = 0; b < bodies; ++b) {
    if (body_begin_[b] == body_begin_[b + 1]) continue;
    const Eigen::Vector3d c = ws->body_centers.col(b);
    const double lower = body_slack(b);
    for (size_t o = 0; o < geometry_.size(); ++o) {
      const double bound = BoundDistance(c, body_bound_radius_[b], geometry_[o]) - lower;
      if (bound < limit) ws->candidates.push_back({bound, b, static_cast<int>(o)});
    }
  }
  for (int index = 0; index < static_cast<int>(self_pairs_.size()); ++index) {
    const std::pair<int, int>& p = self_pairs_[index];
    const double bound = (ws->body_centers.col(p.first) - ws->body_centers.col(p.second)).norm() -
                         body_bound_radius_[p.first] - body_bound_radius_[p.second] -
                         body_slack(p.first) - body_slack(p.second);
    if (bound < limit) ws->candidates.push_back({bound, p.first, -1 - index});
  }
}

namespace {

bool ByBound(const CollisionWorkspace::Candidate& x, const CollisionWorkspace::Candidate& y) {
  if (x.bound != y.bound) return x.bound < y.bound;
  if (x.a != y.a) return x.a < y.a;
  return x.b < y.b;
}

}  // namespace

template <typename F>
void CollisionChecker::ForEachPair(const CollisionWorkspace::Candidate& cand,
                                   CollisionWorkspace* ws, F&& visit) const {
  const int a = cand.a;
  ComputeCenters(a, ws);
  Eigen::Vector3d normal;
  if (cand.b >= 0) {
    const ObstacleGeometry& g = geometry_[cand.b];
    for (int s = body_begin_[a]; s < body_begin_[a + 1]; ++s) {
      if (Excluded(s, cand.b)) continue;
      const double d = SphereObstacleDistance(ws->centers.col(s), spheres_[s].radius, g, &normal);
      visit(s, cand.b, -1, d, normal);
    }
    return;
  }
  const int index = -1 - cand.b;
  ComputeCenters(self_pairs_[index].second, ws);
  for (int k = self_begin_[index]; k < self_begin_[index + 1]; ++k) {
    const auto [s, t] = self_spheres_[k];
    const double d = SphereSphereDistance(ws->centers.col(s), spheres_[s].radius,
                                          ws->centers.col(t), spheres_[t].radius, &normal);
    visit(s, -1, t, d, normal);
  }
}

Contact CollisionChecker::ClearanceWithSlack(const VectorRef& q, const double* slack,
                                             double* min_slackened, Contact* slack_contact,
                                             CollisionWorkspace* ws) const {
  Prepare(q, ws);
  CollectCandidates(kInf, slack, ws);
  Contact best;
  double best_slack = kInf;
  // Records pair (s, obstacle o or sphere t) with distance d and normal n at centre c.
  const auto record = [&](double d, int s, int o, int t, const Eigen::Vector3d& n) {
    const double reduced = slack == nullptr ? d : d - slack[s] - (t >= 0 ? slack[t] : 0.0);
    const bool raw_wins = d < best.distance, slack_wins = reduced < best_slack;
    if (!raw_wins && !slack_wins) return;
    Contact c;
    c.distance = d;
    c.sphere = s;
    c.obstacle = o;
    c.other_sphere = t;
    const Eigen::Vector3d center = ws->centers.col(s);
    c.point = SpherePoint(center, spheres_[s].radius, n);
    c.other_point = ObstaclePoint(center, spheres_[s].radius, d, n);
    if (raw_wins) best = c;
    if (slack_wins) {
      best_slack = reduced;
      if (slack_contact != nullptr) *slack_contact = c;
    }
  };
  const auto narrow = [&](const CollisionWorkspace::Candidate& cand) {
    ForEachPair(cand, ws, [&](int s, int o, int t, double d, const Eigen::Vector3d& n) {
      record(d, s, o, t, n);
    });
  };
  // The candidate with the smallest bound first: its exact distance is what the others must
  // beat, so only those with a lower bound are sorted and visited, nearest first.
  std::vector<CollisionWorkspace::Candidate>& cands = ws->candidates;
  if (cands.empty()) {
    if (min_slackened != nullptr) *min_slackened = best_slack;
    return best;
  }
  std::iter_swap(cands.begin(), std::min_element(cands.begin(), cands.end(), ByBound));
  narrow(cands.front());
  const auto end = std::partition(cands.begin() + 1, cands.end(), [&](const auto& c) {
    return c.bound < best.distance || c.bound < best_slack;
  });
  std::sort(cands.begin() + 1, end, ByBound);
  for (auto it = cands.begin() + 1; it != end; ++it) {
    if (it->bound >= best.distance && it->bound >= best_slack) break;
    narrow(*it);
  }
  if (min_slackened != nullptr) *min_slackened = best_slack;
  return best;
}

Contact CollisionChecker::Clearance(const VectorRef& q, CollisionWorkspace* ws) const {
  return ClearanceWithSlack(q, nullptr, nullptr, nullptr, ws);
}

void CollisionChecker::AddSphereGradient(int sphere, const Eigen::Vector3d& c,
                                         const Eigen::Vector3d& n, double sign,
                                         const BodyKinematics& kin,
                                         Eigen::Ref<Eigen::VectorXd> g) const {
  // The sphere moves with joints 0 .. body − 1: column j of its Jacobian is a_j × (c − o_j)
  // (revolute; o_j = origin of body j + 1, on the axis) or a_j (prismatic), and n·(a × r) =
  // a·(r × n).
  const int body = spheres_[sphere].body;
  for (int j = 0; j < body; ++j) {
    const Eigen::Vector3d a = kin.axis.col(j);
    if (prismatic_[j]) {
      g[j] += sign * a.dot(n);
    } else {
      g[j] += sign * a.dot((c - kin.position.col(j + 1)).cross(n));
    }
  }
}

void CollisionChecker::Proximity(const VectorRef& q, double threshold, CollisionWorkspace* ws,
                                 ProximityResult* out) const {
  Prepare(q, ws);
  CollectCandidates(threshold, nullptr, ws);
  // The output order must not depend on the bounds: sort candidates by kind, then bodies.
  std::sort(ws->candidates.begin(), ws->candidates.end(),
            [](const CollisionWorkspace::Candidate& x, const CollisionWorkspace::Candidate& y) {
              const bool xo = x.b >= 0, yo = y.b >= 0;
              if (xo != yo) return xo;
              if (x.a != y.a) return x.a < y.a;
              return xo ? x.b < y.b : x.b > y.b;
            });
  out->pairs.clear();
  const int n = dof();
  const auto add = [&](const ProximityPair& p) {
    const Eigen::Index k = static_cast<Eigen::Index>(out->pairs.size());
    if (out->gradient.rows() != n || out->gradient.cols() <= k) {
      // Grow geometrically, keeping the columns already written.
      Eigen::MatrixXd grown(n, std::max<Eigen::Index>(16, 2 * (k + 1)));
      if (out->gradient.rows() == n && k > 0) grown.leftCols(k) = out->gradient.leftCols(k);
      out->gradient.swap(grown);
    }
    out->pairs.push_back(p);
    out->gradient.col(k).setZero();
    return k;
  };
  for (const CollisionWorkspace::Candidate& cand : ws->candidates) {
    ForEachPair(cand, ws, [&](int s, int o, int t, double d, const Eigen::Vector3d& normal) {
      if (!(d < threshold)) return;
      const Eigen::Index k = add({s, o, t, d});
      AddSphereGradient(s, ws->centers.col(s), normal, 1.0, ws->kinematics, out->gradient.col(k));
      if (t >= 0) {
        AddSphereGradient(t, ws->centers.col(t), normal, -1.0, ws->kinematics,
                          out->gradient.col(k));
      }
    });
  }
}

std::string CollisionChecker::DescribePair(const Contact& c) const {
  if (!c.found()) return "nothing";
  const auto sphere = [&](int s) {
    return "sphere " + std::to_string(s) + " on link '" + spheres_[s].link + "'";
  };
  std::string out = sphere(c.sphere) + " and ";
  if (c.obstacle >= 0) return out + "obstacle '" + obstacles_[c.obstacle].id + "'";
  return out + sphere(c.other_sphere);
}

Status CollisionChecker::ContactStatus(const Contact& c, const std::string& field) const {
  const std::string pair = DescribePair(c);
  if (c.distance < 0.0) {
    return FailedPreconditionError(
        field, field + " is in collision: " + pair + " overlap by " + FormatDouble(-c.distance) +
                   " m (penetration depth; signed distance " + FormatDouble(c.distance) +
                   " m, margin " + FormatDouble(margin_) + " m)");
  }
  return FailedPreconditionError(
      field, field + " violates the margin: " + pair + " are " + FormatDouble(c.distance) +
                 " m apart, " + FormatDouble(margin_ - c.distance) + " m inside the margin of " +
                 FormatDouble(margin_) + " m");
}

Status CollisionChecker::CheckConfiguration(const VectorRef& q, const std::string& field,
                                            CollisionWorkspace* ws) const {
  const Contact c = Clearance(q, ws);
  if (!c.found() || c.distance >= margin_) return OkStatus();
  return ContactStatus(c, field);
}

}  // namespace geodesic
