#pragma once
// The sphere collision checker: a robot's collision spheres against a scene's obstacles and
// against each other (self-collision), at one configuration.
//
// A CollisionChecker is built once per (robot, scene) and is immutable: share it between threads
// freely. Every query takes a CollisionWorkspace, which holds the per-call scratch; give each
// thread its own. Queries are allocation-free once the workspace (and a ProximityResult) has
// grown to the problem's size, which happens on the first call.
//
// What is checked:
//  - every robot sphere against every obstacle, except the (link, obstacle) pairs the scene
//    allows;
//  - with self-collision on (the default): every sphere against every sphere of another body,
//    except adjacent bodies (b, b + 1), the robot's allowed pairs (Robot::allowed_body_pairs),
//    the bodies of the scene's allowed (link, other link) pairs, and rigid sphere pairs (whose
//    distance does not depend on q; rigid_sphere_pairs()). Spheres on one body are never
//    checked against each other. Self-collision pairs keep the margin too, as obstacles do.
// The clearance of a configuration is the smallest signed distance (signed_distance.h) over the
// checked pairs; it keeps the margin when clearance >= margin.
//
// Broad phase: each body's spheres are enclosed in one bounding ball (in the body's frame), and
// each obstacle in one (precomputed; a half-space is tested exactly). A (body, obstacle) or
// (body, body) pair whose balls are farther apart than what the query needs (the best distance
// so far, or the threshold) costs one ball distance and no sphere pair. The clearance query
// evaluates the pair with the smallest ball distance first, then visits only the pairs whose
// ball distance is below the best so far, in increasing order, and stops at the first that
// cannot win.
// Because a signed distance function is 1-Lipschitz, the ball distance is a lower bound on the
// distance of every sphere it contains.

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "geodesic/robot.h"
#include "geodesic/scene.h"
#include "geodesic/signed_distance.h"
#include "geodesic/status.h"

namespace geodesic {

/// A robot sphere as the checker uses it: fixed to a body.
struct RobotSphere {
  std::string link;                                  ///< the link it was given on
  int body = 0;                                      ///< index into Robot::body_names()
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< in the body's frame, metres
  double radius = 0.0;                               ///< metres, > 0
};

/// The closest checked pair at one configuration.
struct Contact {
  /// Signed distance, metres (negative: penetration depth); +∞ when nothing is checked.
  double distance = std::numeric_limits<double>::infinity();
  int sphere = -1;        ///< index into CollisionChecker::spheres(); −1: nothing checked
  int obstacle = -1;      ///< index into CollisionChecker::obstacles(); −1 for self-collision
  int other_sphere = -1;  ///< self-collision: the other sphere; else −1
  /// The nearest (or deepest) points, base frame, metres: on the robot sphere, and on the
  /// obstacle or the other sphere.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d other_point = Eigen::Vector3d::Zero();

  bool found() const { return sphere >= 0; }
};

/// A checked pair closer than a threshold (CollisionChecker::Proximity).
struct ProximityPair {
  int sphere = -1;
  int obstacle = -1;      ///< −1 for a sphere–sphere pair
  int other_sphere = -1;  ///< −1 for a sphere–obstacle pair
  double distance = 0.0;  ///< signed, metres
};

/// The pairs of one Proximity query, and the gradient of each pair's distance with respect to q.
struct ProximityResult {
  std::vector<ProximityPair> pairs;
  /// dof × (at least pairs.size()): column k is ∂pairs[k].distance/∂q (1/rad, or 1 for prismatic
  /// joints). Columns past pairs.size() are stale capacity.
  Eigen::MatrixXd gradient;
};

/// Per-thread scratch of the queries. Default-constructible; sized on first use.
struct CollisionWorkspace {
  BodyKinematics kinematics;
  Eigen::Matrix3Xd centers;       ///< world sphere centres (valid for the bodies computed)
  std::vector<char> body_done;    ///< body's centres computed at this q
  Eigen::Matrix3Xd body_centers;  ///< world centres of the bodies' bounding balls
  struct Candidate {
    double bound;
    int a, b;  ///< body a and obstacle b (b >= 0), or checked_body_pairs()[−1 − b] (a its first)
  };
  std::vector<Candidate> candidates;
  std::vector<double> slack;  ///< per-sphere slack (path check)
};

/// An immutable checker for one robot and one scene.
class CollisionChecker {
 public:
  /// Builds the checker. Validates the scene (Scene::Validate with `limits`) and resolves the
  /// robot's geometry: the scene's robot_geometry.spheres (they replace the robot's own), or for
  /// a planar arm robot_geometry.planar_link_radii, else the robot's collision_spheres().
  /// Errors:
  ///  - kInvalidArgument: every Scene::Validate error; "scene.robot_geometry.spheres[i].link" for
  ///    a link the robot does not have; "scene.robot_geometry.planar_link_radii" with a count
  ///    other than dof() or on a robot that is not a planar arm; "scene.robot_geometry" when the
  ///    planar radii give more than limits.max_robot_spheres spheres; "scene.allowed[i].link" /
  ///    ".other_link" for an unknown link; "robot" for a null robot;
  ///  - kFailedPrecondition "scene.robot_geometry": the robot has no collision model and the
  ///    scene gives none ("ur5e has no collision model; send one in the request").
  /// Build only for requests that carry a scene: an empty scene still needs the geometry (for
  /// self-collision).
  static StatusOr<std::shared_ptr<const CollisionChecker>> Create(RobotPtr robot,
                                                                  const Scene& scene,
                                                                  const SceneLimits& limits = {});

  const Robot& robot() const { return *robot_; }
  const RobotPtr& robot_ptr() const { return robot_; }
  int dof() const { return robot_->dof(); }
  double margin() const { return margin_; }
  bool self_collision() const { return self_collision_; }

  /// The resolved spheres, sorted by body (stable within a body); Contact::sphere and
  /// RobotGeometryInfo.spheres index this list.
  const std::vector<RobotSphere>& spheres() const { return spheres_; }
  /// The scene's obstacles in its order, and their precomputed geometry.
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  const std::vector<ObstacleGeometry>& obstacle_geometry() const { return geometry_; }
  /// Body pairs (a < b) whose spheres are not checked against each other: adjacent bodies, the
  /// robot's allowed pairs and the scene's; empty when self-collision is off (as proto
  /// RobotGeometryInfo.allowed_body_pairs).
  const std::vector<std::pair<int, int>>& allowed_body_pairs() const { return allowed_pairs_; }
  /// Body pairs (a < b) that are checked against each other (both have spheres).
  const std::vector<std::pair<int, int>>& checked_body_pairs() const { return self_pairs_; }
  /// Sphere pairs (indices into spheres()) of checked body pairs that are left out because their
  /// distance does not depend on q (rigid: both centres on the axes between them, such as two of
  /// the Panda's link5–link7 pairs, 2.9 and 7.5 mm apart at every q). Such a pair is always or
  /// never within the margin; it is detected at build time by its distance being equal (1e-12 m)
  /// at six fixed configurations.
  const std::vector<std::pair<int, int>>& rigid_sphere_pairs() const { return rigid_pairs_; }
  /// Whether any pair is checked at all (obstacles with spheres, or a self-collision pair).
  bool has_pairs() const;

  /// The smallest signed distance over the checked pairs at q (dof() finite entries) and where.
  /// Contact::found() is false when nothing is checked.
  Contact Clearance(const VectorRef& q, CollisionWorkspace* ws) const;

  /// Every checked pair whose signed distance at q is below `threshold` (metres), with its
  /// distance and its exact gradient with respect to q (the optimizer's constraints). Pairs
  /// come in a deterministic order: sphere–obstacle pairs by body, obstacle, sphere; then
  /// sphere–sphere pairs by body pair and sphere indices.
  void Proximity(const VectorRef& q, double threshold, CollisionWorkspace* ws,
                 ProximityResult* out) const;

  /// The world centres of all spheres at q, 3 × spheres().size() (a view into ws).
  const Eigen::Matrix3Xd& SphereCenters(const VectorRef& q, CollisionWorkspace* ws) const;

  /// OK when the clearance at q keeps the margin; else kFailedPrecondition on `field` ("q0",
  /// "q1", "items[3].q0") naming the link, sphere, obstacle id (or other link and sphere) and
  /// the penetration depth (ContactStatus).
  Status CheckConfiguration(const VectorRef& q, const std::string& field,
                            CollisionWorkspace* ws) const;
  /// The kFailedPrecondition for a configuration whose closest pair is `c` (c.distance <
  /// margin), e.g. "q0 is in collision: sphere 41 on link 'panda_link7' penetrates obstacle
  /// 'box' by 0.0213 m (signed distance -0.0213 m; margin 0 m)".
  Status ContactStatus(const Contact& c, const std::string& field) const;
  /// "sphere 41 on link 'panda_link7' and obstacle 'box'" (or "... and sphere 3 on link 'x'").
  std::string DescribePair(const Contact& c) const;

  // For the path check (path_clearance.h): the clearance at q and the smallest d − slack over
  // the checked pairs, with slack[s] subtracted for every sphere s of a pair.
  Contact ClearanceWithSlack(const VectorRef& q, const double* slack, double* min_slackened,
                             Contact* slack_contact, CollisionWorkspace* ws) const;

 private:
  friend class CollisionCheckerBuilder;
  CollisionChecker() = default;

  // Body kinematics at q, and the bodies' bounding-ball centres; marks every body not done.
  void Prepare(const VectorRef& q, CollisionWorkspace* ws) const;
  // The world centres of body b's spheres (once per Prepare).
  void ComputeCenters(int b, CollisionWorkspace* ws) const;
  // Fills ws->candidates with every (body, obstacle) and checked (body, body) pair whose ball
  // bound is below `limit` (each bound lowered by the bodies' largest slack), unsorted.
  void CollectCandidates(double limit, const double* slack, CollisionWorkspace* ws) const;
  bool Excluded(int sphere, int obstacle) const;
  // Calls visit(sphere, obstacle or −1, other sphere or −1, distance, ∂d/∂c of `sphere`) for
  // every sphere pair of one candidate (defined in checker.cc, its only user).
  template <typename F>
  void ForEachPair(const CollisionWorkspace::Candidate& cand, CollisionWorkspace* ws,
                   F&& visit) const;
  // ∂d/∂q for a sphere with unit normal n at world centre c, added (times sign) into g.
  void AddSphereGradient(int sphere, const Eigen::Vector3d& c, const Eigen::Vector3d& n,
                         double sign, const BodyKinematics& kin,
                         Eigen::Ref<Eigen::VectorXd> g) const;

  RobotPtr robot_;
  double margin_ = 0.0;
  bool self_collision_ = true;
  std::vector<RobotSphere> spheres_;
  std::vector<int> body_begin_;  // spheres of body b: [body_begin_[b], body_begin_[b + 1])
  std::vector<Eigen::Vector3d> body_bound_center_;  // body frame
  std::vector<double> body_bound_radius_;           // 0 for a body without spheres
  std::vector<Obstacle> obstacles_;
  std::vector<ObstacleGeometry> geometry_;
  // Allowed (sphere, obstacle) pairs, sorted: the scene's allowed (link, obstacle) contacts.
  std::vector<std::pair<int, int>> excluded_;
  std::vector<std::pair<int, int>> allowed_pairs_;
  std::vector<std::pair<int, int>> self_pairs_;
  // The sphere pairs checked for self_pairs_[i]: self_spheres_[self_begin_[i] .. self_begin_[i+1]).
  std::vector<int> self_begin_;
  std::vector<std::pair<int, int>> self_spheres_;
  std::vector<std::pair<int, int>> rigid_pairs_;
  std::vector<char> prismatic_;
};

/// How DeriveAllowedBodyPairs samples: `samples` configurations uniform within the joint limits
/// ([−π, π] for joints without finite limits), from splitmix64 seeded with `seed` (the same
/// stream on every platform).
struct AllowedPairOptions {
  int samples = 10000;
  unsigned long long seed = 1;
};

/// One non-adjacent body pair of the derivation: how often its spheres overlapped.
struct BodyPairOverlap {
  int a = 0, b = 0;      ///< bodies, a < b
  int overlapping = 0;   ///< samples where some sphere of a overlaps some sphere of b
  bool at_zero = false;  ///< they overlap at q = 0 (or the limits' midpoint when 0 is outside)
};

/// The allowed self-collision pairs of a sphere model, as MoveIt's setup assistant makes them:
/// non-adjacent body pairs whose spheres overlap at every sampled configuration ("always") or
/// at none ("never"), over `options.samples` seeded configurations uniform within the joint
/// limits. Returns the allowed pairs (a < b, sorted) and, in *report (may be null), every
/// non-adjacent pair with spheres on both bodies and its counts. The built-in arms' lists are
/// this function's output with the default options (a test re-derives them). Errors:
/// kInvalidArgument for a sphere on an unknown link ("spheres[i].link") or samples < 1.
StatusOr<std::vector<std::pair<int, int>>> DeriveAllowedBodyPairs(
    const Robot& robot, const std::vector<CollisionSphere>& spheres,
    const AllowedPairOptions& options = {}, std::vector<BodyPairOverlap>* report = nullptr);

}  // namespace geodesic
