#include "convert.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "geodesic/planar_arm.h"
#include "geodesic/robot_metric.h"
#include "geodesic/robots.h"
#include "geodesic/spatial_arm.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace geodesic::server {
namespace {

std::vector<double> StdVector(const google::protobuf::RepeatedField<double>& values) {
  return std::vector<double>(values.begin(), values.end());
}

// Limits of a request (n joints); errors are relative to the limits message ("lower[2]").
StatusOr<JointLimits> LimitsFromProto(const v1::JointLimits& limits, int n) {
  if (limits.lower_size() == 0 && limits.upper_size() == 0) return JointLimits::Unbounded(n, true);
  JointLimits out;
  out.lower = VectorFromProto(limits.lower());
  out.upper = VectorFromProto(limits.upper());
  out.periodic.assign(static_cast<size_t>(std::max(n, 0)), false);
  // A joint with both bounds infinite stays a free revolute joint (periodic).
  for (int i = 0; i < n && i < out.lower.size() && i < out.upper.size(); ++i) {
    out.periodic[static_cast<size_t>(i)] = std::isinf(out.lower[i]) && out.lower[i] < 0 &&
                                           std::isinf(out.upper[i]) && out.upper[i] > 0;
  }
  GEODESIC_RETURN_IF_ERROR(out.Validate(n));
  return out;
}

StatusOr<RobotPtr> PlanarFromProto(const v1::PlanarChain& chain, const ServiceLimits& limits,
                                   std::string* label) {
  const int n = chain.link_lengths_size();
  if (n > limits.max_dof) {
    return InvalidArgumentError(
        "link_lengths",
        fmt::format("has {} links, more than this server's cap of {}", n, limits.max_dof));
  }
  *label = fmt::format("planar{}", n);
  JointLimits joint_limits = JointLimits::Unbounded(n, /*periodic=*/true);
  if (chain.has_limits()) {
    StatusOr<JointLimits> l = LimitsFromProto(chain.limits(), n);
    if (!l.ok()) return l.status().WithFieldPrefix("limits");
    joint_limits = std::move(*l);
  }
  StatusOr<std::shared_ptr<const PlanarArm>> arm =
      PlanarArm::Create(*label, StdVector(chain.link_lengths()), StdVector(chain.tip_masses()),
                        std::move(joint_limits));
  if (!arm.ok()) return arm.status();
  return RobotPtr(std::move(*arm));
}

// Errors are relative to the request's robot.urdf message.
StatusOr<RobotPtr> UrdfFromProto(const v1::UrdfModel& urdf, const ServiceLimits& limits,
                                 UrdfCache* cache, std::string* label) {
  UrdfOptions options;
  options.end_effector_link = urdf.end_effector_link();
  options.base_link = urdf.base_link();
  options.max_bytes = static_cast<size_t>(limits.max_urdf_bytes);
  options.max_links = limits.max_urdf_links;
  StatusOr<std::shared_ptr<const SpatialArm>> arm = cache->Get(urdf.urdf_xml(), options);
  if (!arm.ok()) return arm.status();
  if ((*arm)->dof() > limits.max_dof) {
    return InvalidArgumentError(
        "end_effector_link", fmt::format("the chain to it has {} joints, more than this server's "
                                         "cap of {}",
                                         (*arm)->dof(), limits.max_dof));
  }
  *label = "urdf:" + (*arm)->name();
  return RobotPtr(*arm);
}

// Errors are relative to the request's robot message.
StatusOr<RobotPtr> RobotFromProto(const v1::Robot& robot, const ServiceLimits& limits,
                                  UrdfCache* urdf_cache, std::string* label) {
  switch (robot.model_case()) {
    case v1::Robot::kBuiltinName:
      *label = robot.builtin_name();
      return FindBuiltinRobot(robot.builtin_name());
    case v1::Robot::kPlanar: {
      StatusOr<RobotPtr> arm = PlanarFromProto(robot.planar(), limits, label);
      if (!arm.ok()) return arm.status().WithFieldPrefix("planar");
      return arm;
    }
    case v1::Robot::kUrdf: {
      StatusOr<RobotPtr> arm = UrdfFromProto(robot.urdf(), limits, urdf_cache, label);
      if (!arm.ok()) return arm.status().WithFieldPrefix("urdf");
      return arm;
    }
    case v1::Robot::MODEL_NOT_SET:
      break;
  }
  return InvalidArgumentError("", "is required: set builtin_name, planar or urdf");
}

StatusOr<MetricSpec> MetricSpecFromProto(const v1::Metric& metric) {
  MetricSpec spec;
  switch (metric.kind()) {
    case v1::METRIC_KIND_ARC_LENGTH:
      spec.kind = MetricKind::kArcLength;
      break;
    case v1::METRIC_KIND_KINETIC:
      spec.kind = MetricKind::kKinetic;
      break;
    case v1::METRIC_KIND_COMBINED:
      spec.kind = MetricKind::kCombined;
      spec.c = metric.has_c() ? metric.c() : 1.0;
      spec.d = metric.has_d() ? metric.d() : 1.0;
      break;
    case v1::METRIC_KIND_POSE:
      spec.kind = MetricKind::kPose;
      spec.rho = metric.has_rho() ? metric.rho() : 1.0;
      break;
    case v1::METRIC_KIND_UNSPECIFIED:
      return InvalidArgumentError("metric.kind",
                                  "is required: METRIC_KIND_ARC_LENGTH, METRIC_KIND_KINETIC, "
                                  "METRIC_KIND_COMBINED or METRIC_KIND_POSE");
    default:
      return InvalidArgumentError("metric.kind",
                                  fmt::format("unknown value {}", static_cast<int>(metric.kind())));
  }
  spec.armature = VectorFromProto(metric.armature());
  return spec;
}

v1::JointType JointTypeToProto(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return v1::JOINT_TYPE_REVOLUTE;
    case JointType::kContinuous:
      return v1::JOINT_TYPE_CONTINUOUS;
    case JointType::kPrismatic:
      return v1::JOINT_TYPE_PRISMATIC;
  }
  return v1::JOINT_TYPE_UNSPECIFIED;
}

// Sampling from a request (unset: 101 samples), capped at this server's sample cap.
StatusOr<Sampling> SamplingFromProto(const v1::Sampling& sampling, const ServiceLimits& limits) {
  Sampling out = Sampling::Count(101);
  switch (sampling.spec_case()) {
    case v1::Sampling::kCount:
      // Sampling's own convention (count == 0 means "use step") cannot express "count = 0 given".
      if (sampling.count() <= 0) {
        return InvalidArgumentError("sampling.count",
                                    fmt::format("must be >= 2, got {}", sampling.count()));
      }
      out = Sampling::Count(sampling.count());
      break;
    case v1::Sampling::kStep:
      if (!(sampling.step() > 0)) return InvalidArgumentError("sampling.step", "must be > 0");
      out = Sampling::Step(sampling.step());
      break;
    case v1::Sampling::SPEC_NOT_SET:
      break;
  }
  out.max_samples = limits.max_samples;
  out.chain_points = sampling.include_chain_points();
  return out;
}

TimeScaling TimeScalingFromProto(const v1::TimeScaling& scaling) {
  switch (scaling.spec_case()) {
    case v1::TimeScaling::kDuration:
      return TimeScaling::Duration(scaling.duration());
    case v1::TimeScaling::kMetricSpeed:
      return TimeScaling::MetricSpeed(scaling.metric_speed());
    case v1::TimeScaling::kTimeOptimal: {
      const v1::TimeOptimal& t = scaling.time_optimal();
      TimeOptimalSpec spec;
      spec.limits.max_velocity = VectorFromProto(t.max_velocity());
      spec.limits.max_acceleration = VectorFromProto(t.max_acceleration());
      spec.limits.max_jerk = VectorFromProto(t.max_jerk());
      spec.options.start_path_speed = t.start_path_speed();
      spec.options.end_path_speed = t.end_path_speed();
      if (t.grid_intervals() != 0) spec.options.grid_intervals = t.grid_intervals();
      spec.phase_plane = t.include_phase_plane();
      return TimeScaling::TimeOptimal(std::move(spec));
    }
    case v1::TimeScaling::SPEC_NOT_SET:
      break;
  }
  return TimeScaling::Duration(1.0);
}

v1::TimeLawOutcome TimeLawOutcomeToProto(const TimeLawReport& report) {
  if (report.law != "time_optimal") return v1::TIME_LAW_OUTCOME_OK;
  switch (report.outcome) {
    case TimeOptimalOutcome::kOptimal:
      return v1::TIME_LAW_OUTCOME_OK;
    case TimeOptimalOutcome::kJerkLimited:
      return v1::TIME_LAW_OUTCOME_JERK_LIMITED;
    case TimeOptimalOutcome::kInfeasibleStartSpeed:
      return v1::TIME_LAW_OUTCOME_INFEASIBLE_START_SPEED;
    case TimeOptimalOutcome::kInfeasibleEndSpeed:
      return v1::TIME_LAW_OUTCOME_INFEASIBLE_END_SPEED;
    case TimeOptimalOutcome::kNotControllable:
      return v1::TIME_LAW_OUTCOME_NOT_CONTROLLABLE;
    case TimeOptimalOutcome::kJerkLimitNotMet:
      return v1::TIME_LAW_OUTCOME_JERK_LIMIT_NOT_MET;
    case TimeOptimalOutcome::kCancelled:
    case TimeOptimalOutcome::kDeadline:
      break;  // reported as the call's status, never in a summary
  }
  return v1::TIME_LAW_OUTCOME_UNSPECIFIED;
}

v1::ConstraintKind ConstraintKindToProto(ConstraintKind kind) {
  switch (kind) {
    case ConstraintKind::kNone:
      return v1::CONSTRAINT_KIND_NONE;
    case ConstraintKind::kVelocity:
      return v1::CONSTRAINT_KIND_VELOCITY;
    case ConstraintKind::kAcceleration:
      return v1::CONSTRAINT_KIND_ACCELERATION;
    case ConstraintKind::kJerk:
      return v1::CONSTRAINT_KIND_JERK;
  }
  return v1::CONSTRAINT_KIND_NONE;
}

// NaN marks "not applicable" in core; the proto says 0.
double Finite(double v) { return std::isfinite(v) ? v : 0.0; }

void TimeLawToProto(const TimeLawReport& report, v1::TimeLaw* out) {
  out->set_law(report.law);
  out->set_outcome(TimeLawOutcomeToProto(report));
  out->set_message(report.message);
  out->set_duration(report.duration);
  if (report.law != "time_optimal") return;
  out->set_optimal_duration(Finite(report.optimal_duration));
  out->set_jerk_slowdown(Finite(report.jerk_slowdown));
  out->set_peak_velocity_ratio(Finite(report.peaks.velocity));
  out->set_peak_acceleration_ratio(Finite(report.peaks.acceleration));
  out->set_peak_jerk_ratio(Finite(report.peaks.jerk));
  out->set_peak_velocity_joint(report.peaks.velocity_joint);
  out->set_peak_acceleration_joint(report.peaks.acceleration_joint);
  out->set_peak_jerk_joint(report.peaks.jerk_joint);
  for (const ActiveSegment& a : report.active) {
    v1::ActiveConstraint* c = out->add_active();
    c->set_s0(a.s0);
    c->set_s1(a.s1);
    c->set_t0(Finite(a.t0));
    c->set_t1(Finite(a.t1));
    c->set_kind(ConstraintKindToProto(a.kind));
    c->set_joint(a.joint);
  }
  out->set_grid_intervals(report.grid_intervals);
  const KinematicLimits& l = report.limits;
  out->mutable_max_velocity()->Add(l.max_velocity.data(),
                                   l.max_velocity.data() + l.max_velocity.size());
  out->mutable_max_acceleration()->Add(l.max_acceleration.data(),
                                       l.max_acceleration.data() + l.max_acceleration.size());
  out->mutable_max_jerk()->Add(l.max_jerk.data(), l.max_jerk.data() + l.max_jerk.size());
  const PhasePlane& phase = report.phase_plane;
  if (phase.s.empty()) return;
  v1::PhasePlane* p = out->mutable_phase_plane();
  p->mutable_s()->Add(phase.s.begin(), phase.s.end());
  p->mutable_sdot()->Add(phase.sdot.begin(), phase.sdot.end());
  p->mutable_grid_s()->Add(phase.grid_s.begin(), phase.grid_s.end());
  p->mutable_velocity_limit()->Add(phase.velocity_limit.begin(), phase.velocity_limit.end());
  p->mutable_controllable_limit()->Add(phase.controllable_limit.begin(),
                                       phase.controllable_limit.end());
}

StatusOr<TwoPointSearch> SearchFromProto(v1::TwoPointSearch search) {
  switch (search) {
    case v1::TWO_POINT_SEARCH_UNSPECIFIED:
    case v1::TWO_POINT_SEARCH_MULTI_START:
      return TwoPointSearch::kMultiStart;
    case v1::TWO_POINT_SEARCH_LOCAL:
      return TwoPointSearch::kLocal;
    case v1::TWO_POINT_SEARCH_EXHAUSTIVE:
      return TwoPointSearch::kExhaustive;
    default:
      return InvalidArgumentError("options.search",
                                  fmt::format("unknown search {}", static_cast<int>(search)));
  }
}

v1::TwoPointSearch SearchToProto(TwoPointSearch search) {
  switch (search) {
    case TwoPointSearch::kLocal:
      return v1::TWO_POINT_SEARCH_LOCAL;
    case TwoPointSearch::kMultiStart:
      return v1::TWO_POINT_SEARCH_MULTI_START;
    case TwoPointSearch::kExhaustive:
      return v1::TWO_POINT_SEARCH_EXHAUSTIVE;
  }
  return v1::TWO_POINT_SEARCH_UNSPECIFIED;
}

// Which baselines a request asks for; `joint` is what it asked for before baseline_kind.
struct BaselineChoice {
  bool joint = false;
  bool pinv = false;
};
StatusOr<BaselineChoice> BaselineKindFromProto(v1::BaselineKind kind, bool joint) {
  switch (kind) {
    case v1::BASELINE_KIND_UNSPECIFIED:
      return BaselineChoice{joint, false};
    case v1::BASELINE_KIND_JOINT:
      return BaselineChoice{true, false};
    case v1::BASELINE_KIND_PINV:
      return BaselineChoice{joint, true};
    case v1::BASELINE_KIND_ALL:
      return BaselineChoice{true, true};
    default:
      return InvalidArgumentError("baseline_kind",
                                  fmt::format("unknown baseline kind {}", static_cast<int>(kind)));
  }
}

StatusOr<TwoPointMethod> MethodFromProto(v1::SolverMethod method) {
  switch (method) {
    case v1::SOLVER_METHOD_UNSPECIFIED:
    case v1::SOLVER_METHOD_AUTO:
      return TwoPointMethod::kAuto;
    case v1::SOLVER_METHOD_IPOPT:
      return TwoPointMethod::kIpopt;
    case v1::SOLVER_METHOD_NEWTON:
      return TwoPointMethod::kNewton;
    default:
      return InvalidArgumentError(
          "options.method", fmt::format("unknown solver method {}", static_cast<int>(method)));
  }
}

StatusOr<TwoPointSettings> SettingsFromProto(const v1::TwoPointSolverOptions& o) {
  TwoPointSettings s;
  if (o.has_tolerance()) s.tolerance = o.tolerance();
  if (o.has_max_iterations()) s.max_iterations = o.max_iterations();
  if (o.has_polish()) s.polish = o.polish();
  if (o.has_polish_tolerance()) s.polish_tolerance = o.polish_tolerance();
  if (o.has_try_wraparound()) s.try_wraparound = o.try_wraparound();
  StatusOr<TwoPointMethod> method = MethodFromProto(o.method());
  if (!method.ok()) return method.status();
  s.method = *method;
  StatusOr<TwoPointSearch> search = SearchFromProto(o.search());
  if (!search.ok()) return search.status();
  s.search = *search;
  if (o.has_search_seed()) s.search_seed = o.search_seed();
  return s;
}

// "q0[1]" -> "configurations[7].q[1]" (and "q0" -> "configurations[7].q").
Status RenameConfigurationField(const Status& status, int i, int j) {
  const std::string& field = status.field();
  for (const auto& [name, index] : {std::pair<std::string, int>{"q0", i}, {"q1", j}}) {
    if (field.rfind(name, 0) == 0 && (field.size() == name.size() || field[name.size()] == '[')) {
      return Status(status.code(),
                    fmt::format("configurations[{}].q{}", index, field.substr(name.size())),
                    status.message());
    }
  }
  return status;
}

// Joint-space distance with periodic joints wrapped into (-π, π].
double WrappedDistance(const VectorXd& a, const VectorXd& b, const JointLimits* limits) {
  double sum = 0.0;
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    double d = b[k] - a[k];
    if (limits != nullptr && limits->IsPeriodic(static_cast<int>(k))) {
      d = std::remainder(d, 2.0 * std::numbers::pi);
    }
    sum += d * d;
  }
  return std::sqrt(sum);
}

}  // namespace

StatusOr<Model> ModelFromProto(const v1::Robot& robot, const v1::Metric& metric,
                               const ServiceLimits& limits, UrdfCache* urdf_cache) {
  Model model;
  StatusOr<RobotPtr> r = RobotFromProto(robot, limits, urdf_cache, &model.robot_label);
  if (!r.ok()) return r.status().WithFieldPrefix("robot");
  model.robot = std::move(*r);
  StatusOr<MetricSpec> spec = MetricSpecFromProto(metric);
  if (!spec.ok()) return spec.status();
  StatusOr<MetricPtr> m = MakeRobotMetric(model.robot, *spec);
  if (!m.ok()) return m.status();
  model.metric = std::move(*m);
  return model;
}

VectorXd VectorFromProto(const google::protobuf::RepeatedField<double>& values) {
  VectorXd v(values.size());
  for (int i = 0; i < values.size(); ++i) v[i] = values[i];
  return v;
}

StatusOr<int> BatchSizeFromProto(int requested, const ServiceLimits& limits) {
  if (requested == 0) return limits.default_batch_size;
  if (requested < 0 || requested > limits.max_batch_size) {
    return InvalidArgumentError("batch_size",
                                fmt::format("must be 0 (server default) or 1..{}, got {}",
                                            limits.max_batch_size, requested));
  }
  return requested;
}

StatusOr<ShootInput> ShootFromProto(const v1::ShootRequest& request, const ServiceLimits& limits) {
  ShootInput in;
  in.problem.q0 = VectorFromProto(request.q0());
  in.problem.qd0 = VectorFromProto(request.qd0());
  if (request.has_t_final()) in.problem.t_final = request.t_final();
  StatusOr<Sampling> sampling = SamplingFromProto(request.sampling(), limits);
  if (!sampling.ok()) return sampling.status();
  in.problem.sampling = *sampling;
  StatusOr<BaselineChoice> baselines =
      BaselineKindFromProto(request.baseline_kind(), request.include_baseline());
  if (!baselines.ok()) return baselines.status();
  in.problem.baseline_samples = baselines->joint ? 101 : 0;
  in.problem.pinv_baseline_samples = baselines->pinv ? 101 : 0;
  if (request.has_time_scaling()) {
    in.problem.time_scaling = TimeScalingFromProto(request.time_scaling());
  }
  if (request.has_rtol()) in.settings.rtol = request.rtol();
  if (request.has_atol()) in.settings.atol = request.atol();
  if (request.has_max_steps()) in.settings.max_steps = request.max_steps();
  if (request.has_min_rcond()) in.settings.min_rcond = request.min_rcond();
  return in;
}

StatusOr<TwoPointInput> TwoPointFromProto(const v1::SolveTwoPointRequest& request,
                                          const Robot& robot, const ServiceLimits& limits) {
  TwoPointInput in;
  TwoPointProblem& p = in.problem;
  p.q0 = VectorFromProto(request.q0());
  p.q1 = VectorFromProto(request.q1());
  if (request.nodes() != 0) p.nodes = request.nodes();
  if (p.nodes > limits.max_nodes) {
    return InvalidArgumentError(
        "nodes", fmt::format("N = {} exceeds this server's cap of {}", p.nodes, limits.max_nodes));
  }
  if (request.has_limits()) {
    StatusOr<JointLimits> joint_limits = LimitsFromProto(request.limits(), robot.dof());
    if (!joint_limits.ok()) return joint_limits.status().WithFieldPrefix("limits");
    p.limits = std::move(*joint_limits);
  } else {
    p.limits = robot.limits();
  }
  if (request.vias_size() > limits.max_vias) {
    return InvalidArgumentError("vias",
                                fmt::format("has {} entries, more than this server's cap of {}",
                                            request.vias_size(), limits.max_vias));
  }
  for (const v1::ViaPoint& via : request.vias()) {
    p.vias.push_back(ViaPoint{via.node(), VectorFromProto(via.q())});
  }
  for (const v1::Configuration& c : request.initial_guess()) {
    p.initial_guess.push_back(VectorFromProto(c.q()));
  }
  p.time_scaling = TimeScalingFromProto(request.time_scaling());
  StatusOr<Sampling> sampling = SamplingFromProto(request.sampling(), limits);
  if (!sampling.ok()) return sampling.status();
  p.sampling = *sampling;
  // The joint baseline is always on here (p.baseline's default).
  StatusOr<BaselineChoice> baselines = BaselineKindFromProto(request.baseline_kind(), true);
  if (!baselines.ok()) return baselines.status();
  p.pinv_baseline = baselines->pinv;

  StatusOr<TwoPointSettings> settings = SettingsFromProto(request.options());
  if (!settings.ok()) return settings.status();
  in.settings = *settings;
  return in;
}

namespace {
v1::TwoPointOutcome TwoPointOutcomeToProto(TwoPointOutcome outcome);
}  // namespace

StatusOr<std::pair<int, int>> BatchInput::ItemAt(long index) const {
  const int n = static_cast<int>(configurations.size());
  switch (items) {
    case Items::kPairs: {
      const auto [i, j] = pairs[static_cast<size_t>(index)];
      const std::string field = fmt::format("pairs[{}]", index);
      if (i < 0 || i >= n) {
        return InvalidArgumentError(field + ".i", fmt::format("must be in [0, {}), got {}", n, i));
      }
      if (j < 0 || j >= n) {
        return InvalidArgumentError(field + ".j", fmt::format("must be in [0, {}), got {}", n, j));
      }
      return std::pair<int, int>{i, j};
    }
    case Items::kAllPairs: {
      // Row i starts at S(i) = i·n − i(i+1)/2: invert by the quadratic formula, then correct
      // for its rounding.
      const auto row_start = [n](long i) { return i * n - i * (i + 1) / 2; };
      const double b = 2.0 * n - 1.0;
      long i = static_cast<long>(
          (b - std::sqrt(std::max(0.0, b * b - 8.0 * static_cast<double>(index)))) / 2.0);
      i = std::clamp(i, 0L, static_cast<long>(std::max(n - 2, 0)));
      while (i > 0 && row_start(i) > index) --i;
      while (i + 1 < n - 1 && row_start(i + 1) <= index) ++i;
      return std::pair<int, int>{static_cast<int>(i),
                                 static_cast<int>(i + 1 + (index - row_start(i)))};
    }
    case Items::kNearest: {
      const int i = static_cast<int>(index / knn), r = static_cast<int>(index % knn);
      const std::vector<int>& near = nearest[static_cast<size_t>(i)];
      // A bad configuration has no neighbours: its items fail on its own field, named by
      // SolverFor ("configurations[2].q[1]: is NaN").
      if (!valid[static_cast<size_t>(i)]) return std::pair<int, int>{i, i};
      if (r >= static_cast<int>(near.size())) {
        return InvalidArgumentError(
            "knn", fmt::format("configuration {} has only {} valid neighbours", i, near.size()));
      }
      return std::pair<int, int>{i, near[static_cast<size_t>(r)]};
    }
  }
  return InvalidArgumentError("", "unknown item list");
}

StatusOr<TwoPointSolver> BatchInput::SolverFor(const Metric& metric, int i, int j) const {
  TwoPointProblem p = base;
  p.q0 = configurations[static_cast<size_t>(i)];
  p.q1 = configurations[static_cast<size_t>(j)];
  StatusOr<TwoPointSolver> solver = TwoPointSolver::Create(metric, std::move(p), settings);
  if (!solver.ok()) return RenameConfigurationField(solver.status(), i, j);
  return solver;
}

StatusOr<BatchInput> BatchFromProto(const v1::SolveTwoPointBatchRequest& request,
                                    const Robot& robot, const ServiceLimits& limits) {
  BatchInput in;
  const int n = request.configurations_size();
  if (n > limits.max_batch_configurations) {
    return InvalidArgumentError("configurations",
                                fmt::format("has {} entries, more than this server's cap of {}", n,
                                            limits.max_batch_configurations));
  }
  for (const v1::Configuration& c : request.configurations()) {
    in.configurations.push_back(VectorFromProto(c.q()));
  }
  TwoPointProblem& p = in.base;
  if (request.nodes() != 0) p.nodes = request.nodes();
  if (p.nodes < 2 || p.nodes > limits.max_nodes) {
    return InvalidArgumentError(
        "nodes",
        fmt::format("must be in [2, {}] (this server's cap), got {}", limits.max_nodes, p.nodes));
  }
  if (request.has_limits()) {
    StatusOr<JointLimits> joint_limits = LimitsFromProto(request.limits(), robot.dof());
    if (!joint_limits.ok()) return joint_limits.status().WithFieldPrefix("limits");
    p.limits = std::move(*joint_limits);
  } else {
    p.limits = robot.limits();
  }
  p.time_scaling = TimeScalingFromProto(request.time_scaling());
  GEODESIC_RETURN_IF_ERROR(p.time_scaling.Validate());
  p.sampling.reset();
  p.baseline = false;
  if (request.has_sampling()) {
    StatusOr<Sampling> sampling = SamplingFromProto(request.sampling(), limits);
    if (!sampling.ok()) return sampling.status();
    const double span = p.time_scaling.duration > 0.0 ? p.time_scaling.duration : 1.0;
    GEODESIC_RETURN_IF_ERROR(sampling->Validate(span, "sampling"));
    p.sampling = *sampling;
  }
  StatusOr<TwoPointSettings> settings = SettingsFromProto(request.options());
  if (!settings.ok()) return settings.status();
  in.settings = *settings;
  GEODESIC_RETURN_IF_ERROR(in.settings.Validate());

  const int requested = request.batch_size();
  if (requested < 0 || requested > limits.max_batch_size) {
    return InvalidArgumentError("batch_size",
                                fmt::format("must be 0 (server default) or 1..{}, got {}",
                                            limits.max_batch_size, requested));
  }
  in.batch_size = requested > 0 ? requested : (p.sampling ? 1 : 64);

  if (request.pairs_size() > 0) {
    if (request.knn() != 0) return InvalidArgumentError("knn", "must be 0 when pairs are given");
    in.items = BatchInput::Items::kPairs;
    for (const v1::ConfigurationPair& pair : request.pairs())
      in.pairs.emplace_back(pair.i(), pair.j());
    in.total = request.pairs_size();
  } else if (request.knn() != 0) {
    if (request.knn() < 0 || request.knn() >= std::max(n, 1)) {
      return InvalidArgumentError("knn",
                                  fmt::format("must be in [0, {}), got {}", n, request.knn()));
    }
    in.items = BatchInput::Items::kNearest;
    in.knn = request.knn();
    in.total = static_cast<long>(n) * in.knn;
    // Valid configurations only can be neighbours (an invalid one fails its own items).
    std::vector<bool>& valid = in.valid;
    valid.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const VectorXd& q = in.configurations[static_cast<size_t>(i)];
      valid[static_cast<size_t>(i)] = q.size() == robot.dof() && q.allFinite();
    }
    const JointLimits* joint_limits = p.limits ? &*p.limits : nullptr;
    in.nearest.resize(static_cast<size_t>(n));
    std::vector<std::pair<double, int>> by;
    for (int i = 0; i < n; ++i) {
      if (!valid[static_cast<size_t>(i)]) continue;
      by.clear();
      for (int j = 0; j < n; ++j) {
        if (j == i || !valid[static_cast<size_t>(j)]) continue;
        by.emplace_back(WrappedDistance(in.configurations[static_cast<size_t>(i)],
                                        in.configurations[static_cast<size_t>(j)], joint_limits),
                        j);
      }
      const size_t k = std::min(by.size(), static_cast<size_t>(in.knn));
      std::partial_sort(by.begin(), by.begin() + static_cast<long>(k), by.end());
      for (size_t r = 0; r < k; ++r) in.nearest[static_cast<size_t>(i)].push_back(by[r].second);
    }
  } else {
    in.items = BatchInput::Items::kAllPairs;
    in.total = static_cast<long>(n) * (n - 1) / 2;
  }
  if (request.first_item() < 0 || request.first_item() > in.total) {
    return InvalidArgumentError(
        "first_item", fmt::format("must be in [0, {}], got {}", in.total, request.first_item()));
  }
  if (request.item_count() < 0) return InvalidArgumentError("item_count", "must be >= 0");
  in.first = request.first_item();
  in.count = request.item_count() == 0 ? in.total - in.first
                                       : std::min(request.item_count(), in.total - in.first);
  if (in.count > limits.max_batch_items) {
    return InvalidArgumentError(
        in.items == BatchInput::Items::kPairs ? "pairs" : "item_count",
        fmt::format("{} items, more than this server's cap of {} per request (send chunks: "
                    "first_item, item_count)",
                    in.count, limits.max_batch_items));
  }
  return in;
}

void ItemErrorToProto(const Status& status, v1::ItemError* out) {
  out->set_code(static_cast<int>(GrpcCode(status.code())));
  out->set_field(status.field());
  out->set_message(status.message());
}

void BatchItemToProto(const TwoPointResult& r, v1::BatchItem* out) {
  out->set_outcome(TwoPointOutcomeToProto(r.outcome));
  out->set_message(r.message);
  out->set_length(r.length);
  out->set_energy(r.energy);
  out->mutable_v0()->Add(r.v0.data(), r.v0.data() + r.v0.size());
  out->mutable_wrap()->Add(r.wrap.begin(), r.wrap.end());
  out->set_endpoint_residual(r.endpoint_residual);
  out->set_polish_succeeded(r.polish_succeeded);
  out->set_iterations(r.iterations);
  SearchReportToProto(r.search, out->mutable_search());
  out->mutable_samples()->Reserve(static_cast<int>(r.samples.size()));
  for (const Sample& sample : r.samples) SampleToProto(sample, out->add_samples());
  out->set_duration(r.time_law.duration);
  if (!r.time_law.law.empty()) TimeLawToProto(r.time_law, out->mutable_time_law());
  out->set_solve_seconds(r.timings.solve_s + r.timings.sampling_s);
}

void PointToProto(const Eigen::Vector3d& p, v1::Point3* out) {
  out->set_x(p.x());
  out->set_y(p.y());
  out->set_z(p.z());
}

void SampleToProto(const Sample& sample, v1::Sample* out) {
  out->set_t(sample.t);
  out->mutable_q()->Add(sample.q.data(), sample.q.data() + sample.q.size());
  out->mutable_qd()->Add(sample.qd.data(), sample.qd.data() + sample.qd.size());
  out->mutable_qdd()->Add(sample.qdd.data(), sample.qdd.data() + sample.qdd.size());
  PointToProto(sample.ee, out->mutable_ee());
  out->set_speed_sq(sample.speed_sq);
  out->mutable_chain_points()->Reserve(static_cast<int>(sample.chain_points.size()));
  for (const Eigen::Vector3d& p : sample.chain_points) PointToProto(p, out->add_chain_points());
}

void MatrixToProto(const MatrixXd& m, v1::Matrix* out) {
  out->set_rows(static_cast<int>(m.rows()));
  out->set_cols(static_cast<int>(m.cols()));
  out->mutable_data()->Reserve(static_cast<int>(m.size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out->add_data(m(i, j));
  }
}

void ChainInfoToProto(const Robot& robot, v1::ChainInfo* out) {
  out->set_robot(robot.name());
  out->set_dof(robot.dof());
  for (const JointInfo& joint : robot.joints()) {
    v1::Joint* j = out->add_joints();
    j->set_name(joint.name);
    j->set_type(JointTypeToProto(joint.type));
    j->set_lower(joint.lower);
    j->set_upper(joint.upper);
    j->set_max_velocity(joint.max_velocity);
    j->set_max_acceleration(joint.max_acceleration);
    j->set_max_jerk(joint.max_jerk);
  }
  if (const auto* arm = dynamic_cast<const SpatialArm*>(&robot)) {
    out->set_base_link(arm->base_link());
    out->set_end_effector_link(arm->end_effector_link());
    for (const std::string& name : arm->locked_joints()) out->add_locked_joints(name);
  }
}

void RobotInfoToProto(const Robot& robot, const std::string& description, v1::RobotInfo* out) {
  out->set_name(robot.name());
  out->set_dof(robot.dof());
  out->set_description(description);
  ChainInfoToProto(robot, out->mutable_chain());
  const auto* arm = dynamic_cast<const PlanarArm*>(&robot);
  if (arm == nullptr) return;
  out->mutable_planar()->mutable_link_lengths()->Add(arm->lengths().begin(), arm->lengths().end());
  out->mutable_planar()->mutable_tip_masses()->Add(arm->masses().begin(), arm->masses().end());
  bool bounded = false;
  for (int i = 0; i < arm->dof(); ++i) bounded = bounded || arm->limits().IsBounded(i);
  if (bounded) {
    const JointLimits& l = arm->limits();
    v1::JointLimits* limits = out->mutable_planar()->mutable_limits();
    limits->mutable_lower()->Add(l.lower.data(), l.lower.data() + l.lower.size());
    limits->mutable_upper()->Add(l.upper.data(), l.upper.data() + l.upper.size());
  }
}

namespace {

v1::ShootOutcome ShootOutcomeToProto(ShootingOutcome outcome) {
  switch (outcome) {
    case ShootingOutcome::kCompleted:
      return v1::SHOOT_OUTCOME_COMPLETED;
    case ShootingOutcome::kSingularity:
      return v1::SHOOT_OUTCOME_SINGULARITY;
    case ShootingOutcome::kStepLimit:
      return v1::SHOOT_OUTCOME_STEP_LIMIT;
    case ShootingOutcome::kCancelled:
      return v1::SHOOT_OUTCOME_CANCELLED;
    case ShootingOutcome::kDeadline:
      return v1::SHOOT_OUTCOME_DEADLINE_EXCEEDED;
    case ShootingOutcome::kNumericalFailure:
      return v1::SHOOT_OUTCOME_NUMERICAL_FAILURE;
  }
  return v1::SHOOT_OUTCOME_UNSPECIFIED;
}

v1::TwoPointOutcome TwoPointOutcomeToProto(TwoPointOutcome outcome) {
  switch (outcome) {
    case TwoPointOutcome::kConverged:
      return v1::TWO_POINT_OUTCOME_CONVERGED;
    case TwoPointOutcome::kIterationLimit:
      return v1::TWO_POINT_OUTCOME_ITERATION_LIMIT;
    case TwoPointOutcome::kInfeasible:
      return v1::TWO_POINT_OUTCOME_INFEASIBLE;
    case TwoPointOutcome::kCancelled:
      return v1::TWO_POINT_OUTCOME_CANCELLED;
    case TwoPointOutcome::kDeadline:
      return v1::TWO_POINT_OUTCOME_DEADLINE_EXCEEDED;
    case TwoPointOutcome::kNumericalFailure:
      return v1::TWO_POINT_OUTCOME_NUMERICAL_FAILURE;
  }
  return v1::TWO_POINT_OUTCOME_UNSPECIFIED;
}

void BaselineToProto(const BaselineResult& in, v1::Baseline* out) {
  out->set_length(in.length);
  out->set_energy(in.energy);
  for (const VectorXd& q : in.path)
    out->add_path()->mutable_q()->Add(q.data(), q.data() + q.size());
  for (const Eigen::Vector3d& p : in.ee_path) PointToProto(p, out->add_ee_path());
}

v1::PinvBaselineOutcome PinvOutcomeToProto(PinvBaselineOutcome outcome) {
  switch (outcome) {
    case PinvBaselineOutcome::kCompleted:
      return v1::PINV_BASELINE_OUTCOME_COMPLETED;
    case PinvBaselineOutcome::kSingular:
      return v1::PINV_BASELINE_OUTCOME_SINGULAR;
    case PinvBaselineOutcome::kStepLimit:
      return v1::PINV_BASELINE_OUTCOME_STEP_LIMIT;
    case PinvBaselineOutcome::kStopped:
      return v1::PINV_BASELINE_OUTCOME_STOPPED;
    case PinvBaselineOutcome::kNumericalFailure:
      return v1::PINV_BASELINE_OUTCOME_NUMERICAL_FAILURE;
  }
  return v1::PINV_BASELINE_OUTCOME_UNSPECIFIED;
}

void PinvBaselineToProto(const PinvBaselineResult& in, v1::PinvBaseline* out) {
  out->set_outcome(PinvOutcomeToProto(in.outcome));
  out->set_message(in.message);
  out->set_s_reached(in.s_reached);
  out->set_length(in.length);
  out->set_energy(in.energy);
  out->set_end_distance(in.end_distance);
  out->set_max_line_error(in.max_line_error);
  for (const VectorXd& q : in.path)
    out->add_path()->mutable_q()->Add(q.data(), q.data() + q.size());
  for (const Eigen::Vector3d& p : in.ee_path) PointToProto(p, out->add_ee_path());
  out->set_steps(in.steps);
}

}  // namespace

void ShootSummaryToProto(const ShootingResult& result, v1::ShootSummary* out) {
  out->set_outcome(ShootOutcomeToProto(result.outcome));
  out->set_message(result.message);
  out->set_t_reached(result.t_reached);
  out->set_sample_count(static_cast<int>(result.samples.size()));
  out->set_steps(result.steps);
  out->set_rejected_steps(result.rejected_steps);
  out->set_metric_evaluations(result.metric_evaluations);
  out->set_solve_seconds(result.seconds);
  if (!result.baseline.path.empty()) BaselineToProto(result.baseline, out->mutable_baseline());
  if (!result.time_law.law.empty()) TimeLawToProto(result.time_law, out->mutable_time_law());
  if (result.pinv_baseline)
    PinvBaselineToProto(*result.pinv_baseline, out->mutable_pinv_baseline());
}

void TwoPointSummaryToProto(const TwoPointResult& result, v1::TwoPointSummary* out) {
  out->set_outcome(TwoPointOutcomeToProto(result.outcome));
  out->set_message(result.message);
  out->set_solver_status(result.solver_status);
  out->set_solver(result.solver);
  out->set_iterations(result.iterations);
  out->set_length(result.length);
  out->set_energy(result.energy);
  out->set_endpoint_residual(result.endpoint_residual);
  out->mutable_v0()->Add(result.v0.data(), result.v0.data() + result.v0.size());
  out->mutable_q1_target()->Add(result.q1_target.data(),
                                result.q1_target.data() + result.q1_target.size());
  out->mutable_wrap()->Add(result.wrap.begin(), result.wrap.end());
  out->set_polished(result.polished);
  out->set_polish_succeeded(result.polish_succeeded);
  out->set_polish_iterations(result.polish_iterations);
  out->set_constrained(result.constrained);
  out->set_discretization_error(result.discretization_error);
  out->set_nodes(result.nodes.empty() ? 0 : static_cast<int>(result.nodes.size()) - 1);
  BaselineToProto(result.baseline, out->mutable_baseline());
  if (result.pinv_baseline)
    PinvBaselineToProto(*result.pinv_baseline, out->mutable_pinv_baseline());
  out->set_sample_count(static_cast<int>(result.samples.size()));
  out->set_duration(result.time_law.duration);
  if (!result.time_law.law.empty()) TimeLawToProto(result.time_law, out->mutable_time_law());
  v1::TwoPointTimings* timings = out->mutable_timings();
  timings->set_setup_seconds(result.timings.setup_s);
  timings->set_ipopt_seconds(result.timings.ipopt_s);
  timings->set_newton_seconds(result.timings.newton_s);
  timings->set_polish_seconds(result.timings.polish_s);
  timings->set_solve_seconds(result.timings.solve_s);
  timings->set_sampling_seconds(result.timings.sampling_s);
  SearchReportToProto(result.search, out->mutable_search());
}

void SearchReportToProto(const TwoPointSearchReport& r, v1::SearchReport* out) {
  out->set_mode(SearchToProto(r.mode));
  out->set_seed(r.seed);
  out->set_starts(r.starts);
  out->set_polished(r.polished);
  out->set_images_searched(r.images_searched);
  out->set_images_excluded(r.images_excluded);
  for (const FoundGeodesic& g : r.geodesics) {
    v1::FoundGeodesic* f = out->add_geodesics();
    f->set_length(g.length);
    f->mutable_wrap()->Add(g.wrap.begin(), g.wrap.end());
    f->mutable_v0()->Add(g.v0.data(), g.v0.data() + g.v0.size());
    f->set_verified(g.verified);
    f->set_endpoint_residual(g.endpoint_residual);
    f->set_start(g.start);
  }
  out->set_geodesics_found(r.geodesics_found);
  out->set_missed_lower_bound(r.missed_lower_bound);
  out->set_bound_factor(r.bound_factor);
  out->set_note(r.note);
}

grpc::StatusCode GrpcCode(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return grpc::StatusCode::OK;
    case StatusCode::kInvalidArgument:
      return grpc::StatusCode::INVALID_ARGUMENT;
    case StatusCode::kFailedPrecondition:
      return grpc::StatusCode::FAILED_PRECONDITION;
    case StatusCode::kOutOfRange:
      return grpc::StatusCode::OUT_OF_RANGE;
    case StatusCode::kResourceExhausted:
      return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case StatusCode::kCancelled:
      return grpc::StatusCode::CANCELLED;
    case StatusCode::kDeadlineExceeded:
      return grpc::StatusCode::DEADLINE_EXCEEDED;
    case StatusCode::kInternal:
      return grpc::StatusCode::INTERNAL;
  }
  return grpc::StatusCode::INTERNAL;
}

grpc::Status ToGrpcStatus(const Status& status) {
  if (status.ok()) return grpc::Status::OK;
  const grpc::StatusCode code = GrpcCode(status.code());
  const std::string& field = status.field();
  const std::string message = field.empty() ? status.message() : field + ": " + status.message();
  if (field.empty()) return grpc::Status(code, message);
  google::rpc::BadRequest bad_request;
  google::rpc::BadRequest::FieldViolation* violation = bad_request.add_field_violations();
  violation->set_field(field);
  violation->set_description(status.message());
  google::rpc::Status rich;
  rich.set_code(static_cast<int>(code));
  rich.set_message(message);
  rich.add_details()->PackFrom(bad_request);
  return grpc::Status(code, message, rich.SerializeAsString());
}

}  // namespace geodesic::server
