// The dense path check and the first contact (path_clearance.h gives the argument).

#include "geodesic/path_clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace geodesic {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Bisection tolerance of FindFirstContact, in s.
constexpr double kContactTolerance = 1e-9;

struct PathPoint {
  double s = 0.0;
  Eigen::VectorXd q, dq, ddq;
};

// Walks a path for both checks: path evaluation, the per-interval motion bounds δ (one per sphere,
// into slack()), and the step choice.
class PathWalker {
 public:
  PathWalker(const CollisionChecker& checker, const GeometricPath& path,
             const PathClearanceOptions& options)
      : checker_(checker), robot_(checker.robot()), path_(path), options_(options) {}

  // Chain constants at q = 0, the knots and the margin. Errors on a dimension mismatch.
  Status Init();
  double margin() const { return margin_; }
  const std::vector<double>& slack() const { return slack_; }

  // q, q', q'' at s (clamped to [0, 1]). Errors on non-finite values.
  Status Eval(double s, PathPoint* p) const;
  // δ of every sphere over [a.s, b.s] into slack(); returns the largest, the end effector's
  // included. Needs Reach(a) (Step calls it).
  double MotionBound(const PathPoint& a, const PathPoint& b);
  // The first interval end after a: as long as keeps every δ <= max_sphere_step (evaluating the
  // path there), short of the next knot and 1. Errors from Eval.
  Status Step(const PathPoint& a, PathPoint* b, double* delta);
  // Halves the interval [a, b] (not below min_step); false when it is already at min_step.
  StatusOr<bool> Halve(const PathPoint& a, PathPoint* b, double* delta);

 private:
  double NextKnot(double s) const;
  // |c − o_j| at a for every sphere and the end effector (point index spheres().size()) into
  // reach_, once per interval start (Step calls it; MotionBound reuses it).
  void Reach(const PathPoint& a);
  int Body(int point) const;
  // Speed bound Σ_j |q'_j|·|c − o_j| of point `point` (a sphere or the end effector) at a.
  double PointRate(int point, const Eigen::VectorXd& dq) const;
  // δ of point `point` (|c − body origin| = in_body) over the interval.
  double PointBound(int point, double in_body) const;

  const CollisionChecker& checker_;
  const Robot& robot_;
  const GeometricPath& path_;
  const PathClearanceOptions& options_;
  double margin_ = 0.0;
  std::vector<double> knots_;
  std::vector<char> prismatic_;
  Eigen::VectorXd ell0_;         // |P_{i+1} − P_i| at q = 0 (i = 1 .. n − 1; entry 0 unused)
  std::vector<double> in_body_;  // |c| in the sphere's body frame
  double ee_in_body_ = 0.0;      // |end effector − last body origin|
  BodyKinematics kin_;           // at the interval's start
  Eigen::VectorXd travel_;       // Δq_j of the interval
  Eigen::VectorXd suffix_;       // S_k = Σ_{i=k+1}^{n−1} ℓ_i
  Eigen::MatrixXd reach_;        // n × (spheres + 1): |c − o_j| at the interval's start
  std::vector<double> slack_;
};

Status PathWalker::Init() {
  const int n = robot_.dof();
  if (path_.dim() != n) {
    return InvalidArgumentError("path", "has dimension " + std::to_string(path_.dim()) +
                                            "; the robot has " + std::to_string(n) + " joints");
  }
  margin_ = std::isnan(options_.margin) ? checker_.margin() : options_.margin;
  for (const JointInfo& j : robot_.joints()) {
    prismatic_.push_back(j.type == JointType::kPrismatic ? 1 : 0);
  }
  knots_ = options_.knots;
  std::sort(knots_.begin(), knots_.end());
  robot_.ComputeBodyKinematics(Eigen::VectorXd::Zero(n), &kin_);
  ell0_ = Eigen::VectorXd::Zero(n);
  for (int i = 1; i < n; ++i) ell0_[i] = (kin_.position.col(i + 1) - kin_.position.col(i)).norm();
  ee_in_body_ =
      (robot_.EndEffectorPosition(Eigen::VectorXd::Zero(n)) - kin_.position.col(n)).norm();
  for (const RobotSphere& s : checker_.spheres()) in_body_.push_back(s.center.norm());
  slack_.assign(checker_.spheres().size(), 0.0);
  travel_.resize(n);
  suffix_.resize(n);
  reach_.setZero(n, static_cast<Eigen::Index>(checker_.spheres().size()) + 1);
  return OkStatus();
}

Status PathWalker::Eval(double s, PathPoint* p) const {
  const int n = path_.dim();
  p->s = std::clamp(s, 0.0, 1.0);
  p->q.resize(n);
  p->dq.resize(n);
  p->ddq.resize(n);
  path_.Evaluate(p->s, &p->q, &p->dq, &p->ddq);
  if (!p->q.allFinite() || !p->dq.allFinite() || !p->ddq.allFinite()) {
    return FailedPreconditionError("path", "is not finite at s = " + std::to_string(p->s));
  }
  return OkStatus();
}

double PathWalker::NextKnot(double s) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), s);
  return it == knots_.end() ? 1.0 : std::min(1.0, *it);
}

int PathWalker::Body(int point) const {
  const std::vector<RobotSphere>& spheres = checker_.spheres();
  return point < static_cast<int>(spheres.size()) ? spheres[point].body : robot_.dof();
}

void PathWalker::Reach(const PathPoint& a) {
  robot_.ComputeBodyKinematics(a.q, &kin_);
  const std::vector<RobotSphere>& spheres = checker_.spheres();
  const auto fill = [&](int point, const Eigen::Vector3d& c) {
    for (int j = 0; j < Body(point); ++j) {
      reach_(j, point) = (c - kin_.position.col(j + 1)).norm();
    }
  };
  for (size_t s = 0; s < spheres.size(); ++s) {
    const RobotSphere& sp = spheres[s];
    fill(static_cast<int>(s), kin_.rotation[sp.body] * sp.center + kin_.position.col(sp.body));
  }
  fill(static_cast<int>(spheres.size()), robot_.EndEffectorPosition(a.q));
}

double PathWalker::PointRate(int point, const Eigen::VectorXd& dq) const {
  double v = 0.0;
  for (int j = 0; j < Body(point); ++j) {
    v += std::abs(dq[j]) * (prismatic_[j] ? 1.0 : reach_(j, point));
  }
  return v;
}

double PathWalker::PointBound(int point, double in_body) const {
  const int body = Body(point);
  if (body == 0) return 0.0;
  // e_k = Δq_k·L_k with L_k = |c|_body + Σ_{i=k+1}^{B−1} ℓ_i; then the suffix sums E_j.
  double e_suffix = 0.0, delta = 0.0;
  for (int j = body - 1; j >= 0; --j) {
    const double r = prismatic_[j] ? 1.0 : reach_(j, point) + e_suffix;
    delta += travel_[j] * r;
    const double chain = in_body + suffix_[j] - suffix_[body - 1];
    e_suffix += travel_[j] * (prismatic_[j] ? 1.0 : chain);
  }
  return delta;
}

double PathWalker::MotionBound(const PathPoint& a, const PathPoint& b) {
  const int n = robot_.dof();
  const double h = b.s - a.s;
  for (int j = 0; j < n; ++j) {
    const double m = std::max(std::abs(a.ddq[j]), std::abs(b.ddq[j]));
    travel_[j] = 0.5 * h * (std::abs(a.dq[j]) + std::abs(b.dq[j]) + h * m);
  }
  // ℓ_i bounds |P_{i+1} − P_i| over the interval (prismatic joint i adds its travel).
  suffix_[n - 1] = 0.0;
  for (int k = n - 2; k >= 0; --k) {
    const int i = k + 1;
    const double ell = ell0_[i] + (prismatic_[i] ? std::abs(a.q[i]) + travel_[i] : 0.0);
    suffix_[k] = suffix_[k + 1] + ell;
  }
  double worst = 0.0;
  const int spheres = static_cast<int>(checker_.spheres().size());
  for (int s = 0; s < spheres; ++s) {
    slack_[s] = PointBound(s, in_body_[s]);
    worst = std::max(worst, slack_[s]);
  }
  return std::max(worst, PointBound(spheres, ee_in_body_));
}

Status PathWalker::Step(const PathPoint& a, PathPoint* b, double* delta) {
  const double target = options_.max_sphere_step;
  const double end = NextKnot(a.s);
  // First guess from the speeds at a.
  Reach(a);
  double rate = 0.0;
  for (int p = 0; p < reach_.cols(); ++p) rate = std::max(rate, PointRate(p, a.dq));
  double h = rate > 0.0 ? target / rate : end - a.s;
  h = std::clamp(h, std::min(options_.min_step, end - a.s), end - a.s);
  for (int tries = 0;; ++tries) {
    GEODESIC_RETURN_IF_ERROR(Eval(h >= end - a.s ? end : a.s + h, b));
    *delta = MotionBound(a, *b);
    if (*delta <= target || h <= options_.min_step || tries >= 30) return OkStatus();
    h = std::max(options_.min_step, h * std::clamp(0.9 * target / *delta, 0.1, 0.5));
  }
}

StatusOr<bool> PathWalker::Halve(const PathPoint& a, PathPoint* b, double* delta) {
  // (a.s + min_step) − a.s may round above min_step: the floor is anything below 1.5 min_step.
  const double h = b->s - a.s;
  if (h < 1.5 * options_.min_step) return false;
  const double half = std::max(0.5 * h, options_.min_step);
  GEODESIC_RETURN_IF_ERROR(Eval(a.s + half, b));
  *delta = MotionBound(a, *b);
  return true;
}

void Record(const Contact& c, double s, PathClearance* out) {
  if (c.found() && c.distance < out->min_distance) {
    out->min_distance = c.distance;
    out->s = s;
    out->contact = c;
  }
}

void Fail(double s, PathClearance* out) {
  if (out->margin_holds) {
    out->margin_holds = false;
    out->first_failure = s;
  }
}

}  // namespace

StatusOr<PathClearance> CheckPathClearance(const CollisionChecker& checker,
                                           const GeometricPath& path,
                                           const PathClearanceOptions& options,
                                           CollisionWorkspace* ws) {
  PathWalker walker(checker, path, options);
  GEODESIC_RETURN_IF_ERROR(walker.Init());
  PathClearance out;
  out.margin = walker.margin();
  out.margin_holds = true;
  if (!checker.has_pairs()) return out;
  PathPoint a, b;
  GEODESIC_RETURN_IF_ERROR(walker.Eval(0.0, &a));
  while (a.s < 1.0) {
    if (out.configurations_checked >= options.max_configurations) {
      out.complete = false;
      Fail(a.s, &out);
      return out;
    }
    double delta = 0.0, reduced = kInf;
    GEODESIC_RETURN_IF_ERROR(walker.Step(a, &b, &delta));
    const Contact c = checker.ClearanceWithSlack(a.q, walker.slack().data(), &reduced, nullptr, ws);
    ++out.configurations_checked;
    Record(c, a.s, &out);
    if (c.distance < out.margin) {
      Fail(a.s, &out);  // a violation: no subdivision, go on to find the minimum
    } else if (out.margin_holds) {
      // d(s_i) keeps the margin; halve until d(s_i) − δ does too, or the floor is reached.
      for (int halvings = 0; reduced < out.margin && halvings < options.max_halvings; ++halvings) {
        StatusOr<bool> halved = walker.Halve(a, &b, &delta);
        if (!halved.ok()) return halved.status();
        if (!*halved) break;
        checker.ClearanceWithSlack(a.q, walker.slack().data(), &reduced, nullptr, ws);
        ++out.configurations_checked;
      }
      if (reduced < out.margin) Fail(a.s, &out);
    }
    out.max_sphere_step = std::max(out.max_sphere_step, delta);
    a = b;
  }
  const Contact end = checker.Clearance(a.q, ws);
  ++out.configurations_checked;
  Record(end, 1.0, &out);
  if (end.distance < out.margin) Fail(1.0, &out);
  return out;
}

StatusOr<FirstContact> FindFirstContact(const CollisionChecker& checker, const GeometricPath& path,
                                        const PathClearanceOptions& options,
                                        CollisionWorkspace* ws) {
  PathWalker walker(checker, path, options);
  GEODESIC_RETURN_IF_ERROR(walker.Init());
  FirstContact out;
  if (!checker.has_pairs()) return out;
  const double margin = walker.margin();
  PathPoint a, b;
  GEODESIC_RETURN_IF_ERROR(walker.Eval(0.0, &a));
  Contact at_a = checker.Clearance(a.q, ws);
  ++out.configurations_checked;
  if (at_a.distance < margin) {
    out.found = true;
    out.s = out.s_before = 0.0;
    out.contact = at_a;
    return out;
  }
  while (a.s < 1.0) {
    if (out.configurations_checked >= options.max_configurations) {
      out.rigorous = false;
      return out;
    }
    double delta = 0.0, reduced = kInf;
    GEODESIC_RETURN_IF_ERROR(walker.Step(a, &b, &delta));
    checker.ClearanceWithSlack(a.q, walker.slack().data(), &reduced, nullptr, ws);
    ++out.configurations_checked;
    for (int halvings = 0; reduced < margin && halvings < options.max_halvings; ++halvings) {
      StatusOr<bool> halved = walker.Halve(a, &b, &delta);
      if (!halved.ok()) return halved.status();
      if (!*halved) break;
      checker.ClearanceWithSlack(a.q, walker.slack().data(), &reduced, nullptr, ws);
      ++out.configurations_checked;
    }
    const Contact at_b = checker.Clearance(b.q, ws);
    ++out.configurations_checked;
    if (at_b.distance < margin) {
      // Bisection on [a.s, b.s]: clearance >= margin at lo, < margin at hi.
      double lo = a.s, hi = b.s;
      Contact at_hi = at_b;
      Eigen::VectorXd q(path.dim());
      while (hi - lo > kContactTolerance) {
        const double mid = 0.5 * (lo + hi);
        path.Evaluate(mid, &q, nullptr, nullptr);
        const Contact c = checker.Clearance(q, ws);
        ++out.configurations_checked;
        if (c.distance < margin) {
          hi = mid;
          at_hi = c;
        } else {
          lo = mid;
        }
      }
      out.found = true;
      out.s = hi;
      out.s_before = lo;
      out.contact = at_hi;
      return out;
    }
    if (reduced < margin) out.rigorous = false;  // an unproven gap of min_step
    a = b;
  }
  return out;
}

}  // namespace geodesic
