#include "convert.h"

#include <cmath>
#include <limits>
#include <regex>

#include <fmt/format.h>

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace geodesic::server {
namespace {

// True if `path` is `prefix` or starts with it followed by '.' or '['.
bool HasPathPrefix(std::string_view path, std::string_view prefix) {
  if (path.substr(0, prefix.size()) != prefix) return false;
  return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

std::string ReplacePathPrefix(const std::string& path, std::string_view from, std::string_view to) {
  return std::string(to) + path.substr(from.size());
}

// Core's field paths that differ from the proto's, per RPC. First match wins.
struct PathRewrite {
  std::string_view from, to;
};
constexpr PathRewrite kShootRewrites[] = {{"options", ""}};
constexpr PathRewrite kTwoPointRewrites[] = {{"options.nodes", "nodes"},
                                             {"options.limits", "limits"},
                                             {"options.vias", "vias"},
                                             {"options.initial_guess", "initial_guess"},
                                             {"duration", "time_scaling.duration"},
                                             {"metric_speed", "time_scaling.metric_speed"},
                                             {"scaling", "time_scaling"}};
constexpr PathRewrite kRobotRewrites[] = {{"lengths", "robot.planar.link_lengths"},
                                          {"masses", "robot.planar.tip_masses"}};

std::string Rewrite(const std::string& path, const PathRewrite* begin, const PathRewrite* end) {
  for (const PathRewrite* r = begin; r != end; ++r) {
    if (HasPathPrefix(path, r->from)) {
      std::string out = ReplacePathPrefix(path, r->from, r->to);
      if (r->to.empty() && !out.empty() && out[0] == '.') out.erase(0, 1);
      return out;
    }
  }
  return path;
}

Status RobotError(const Status& status) {
  return Status(status.code(),
                Rewrite(status.field(), std::begin(kRobotRewrites), std::end(kRobotRewrites)),
                status.message());
}

std::vector<double> StdVector(const google::protobuf::RepeatedField<double>& values) {
  return std::vector<double>(values.begin(), values.end());
}

StatusOr<JointLimits> LimitsFromProto(const v1::JointLimits& limits, int n,
                                      const std::string& field) {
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
  GEODESIC_RETURN_IF_ERROR(out.Validate(n, field));
  return out;
}

StatusOr<RobotPtr> RobotFromProto(const v1::Robot& robot, const ServiceLimits& limits,
                                  std::string* label) {
  switch (robot.model_case()) {
    case v1::Robot::kBuiltinName: {
      for (const auto& arm : BuiltinRobots()) {
        if (arm->name() == robot.builtin_name()) {
          *label = arm->name();
          return RobotPtr(arm);
        }
      }
      std::string known;
      for (const auto& arm : BuiltinRobots()) known += (known.empty() ? "" : ", ") + arm->name();
      return InvalidArgumentError(
          "robot.builtin_name",
          fmt::format("unknown robot \"{}\"; built-in robots: {}", robot.builtin_name(), known));
    }
    case v1::Robot::kPlanar: {
      const v1::PlanarChain& chain = robot.planar();
      const int n = chain.link_lengths_size();
      if (n > limits.max_dof) {
        return InvalidArgumentError(
            "robot.planar.link_lengths",
            fmt::format("has {} links, more than this server's cap of {}", n, limits.max_dof));
      }
      if (chain.tip_masses_size() != n) {
        return InvalidArgumentError(
            "robot.planar.tip_masses",
            fmt::format("expected {} entries (one per link), got {}", n, chain.tip_masses_size()));
      }
      *label = fmt::format("planar{}", n);
      StatusOr<std::shared_ptr<const PlanarArm>> arm = [&]() {
        if (!chain.has_limits()) {
          return PlanarArm::Create(*label, StdVector(chain.link_lengths()),
                                   StdVector(chain.tip_masses()));
        }
        StatusOr<JointLimits> joint_limits =
            LimitsFromProto(chain.limits(), n, "robot.planar.limits");
        if (!joint_limits.ok())
          return StatusOr<std::shared_ptr<const PlanarArm>>(joint_limits.status());
        return PlanarArm::Create(*label, StdVector(chain.link_lengths()),
                                 StdVector(chain.tip_masses()), std::move(*joint_limits));
      }();
      if (!arm.ok()) return RobotError(arm.status());
      return RobotPtr(std::move(*arm));
    }
    case v1::Robot::kUrdf:  // The service handler answers UNIMPLEMENTED before getting here.
      return InvalidArgumentError("robot.urdf", "URDF robots are not supported yet");
    case v1::Robot::MODEL_NOT_SET:
      break;
  }
  return InvalidArgumentError("robot", "is required: set builtin_name or planar");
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
    case v1::METRIC_KIND_UNSPECIFIED:
      return InvalidArgumentError(
          "metric.kind",
          "is required: METRIC_KIND_ARC_LENGTH, METRIC_KIND_KINETIC or METRIC_KIND_COMBINED");
    default:
      return InvalidArgumentError("metric.kind",
                                  fmt::format("unknown value {}", static_cast<int>(metric.kind())));
  }
  GEODESIC_RETURN_IF_ERROR(spec.Validate());
  return spec;
}

Status CheckSampleCap(const Sampling& sampling, double t_final, const ServiceLimits& limits,
                      const std::string& field) {
  const double count = sampling.count > 0 ? sampling.count : std::ceil(t_final / sampling.step) + 1;
  if (count > static_cast<double>(limits.max_samples)) {
    return InvalidArgumentError(
        field + (sampling.count > 0 ? ".count" : ".step"),
        fmt::format("asks for {:.0f} samples, more than this server's cap of {}", count,
                    limits.max_samples));
  }
  return OkStatus();
}

}  // namespace

std::vector<std::shared_ptr<const PlanarArm>> BuiltinRobots() {
  static const auto* const kRobots =
      new std::vector<std::shared_ptr<const PlanarArm>>{PaperPlanar2R(), PaperPlanar3R()};
  return *kRobots;
}

StatusOr<Model> ModelFromProto(const v1::Robot& robot, const v1::Metric& metric,
                               const ServiceLimits& limits) {
  Model model;
  StatusOr<RobotPtr> r = RobotFromProto(robot, limits, &model.robot_label);
  if (!r.ok()) return r.status();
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

StatusOr<Sampling> SamplingFromProto(const v1::Sampling& sampling, double t_final,
                                     const ServiceLimits& limits, const std::string& field) {
  Sampling out = Sampling::Count(101);
  if (sampling.spec_case() == v1::Sampling::kCount) out = Sampling::Count(sampling.count());
  if (sampling.spec_case() == v1::Sampling::kStep) out = Sampling::Step(sampling.step());
  if (sampling.spec_case() == v1::Sampling::kStep && !(sampling.step() > 0)) {
    // Sampling's own convention (count == 0 means "use step") cannot express "step = 0 given".
    return InvalidArgumentError(field + ".step", "must be > 0");
  }
  if (sampling.spec_case() == v1::Sampling::kCount && sampling.count() <= 0) {
    return InvalidArgumentError(field + ".count",
                                fmt::format("must be >= 2, got {}", sampling.count()));
  }
  // The server's cap first: it is below core's, and a cap is INVALID_ARGUMENT here.
  if (std::isfinite(t_final) && t_final > 0) {
    GEODESIC_RETURN_IF_ERROR(CheckSampleCap(out, t_final, limits, field));
  }
  GEODESIC_RETURN_IF_ERROR(out.Validate(t_final, field));
  return out;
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

StatusOr<ShootingOptions> ShootingOptionsFromProto(const v1::ShootRequest& request,
                                                   const ServiceLimits& limits) {
  ShootingOptions options;
  if (request.has_t_final()) options.t_final = request.t_final();
  if (request.has_rtol()) options.rtol = request.rtol();
  if (request.has_atol()) options.atol = request.atol();
  if (request.has_max_steps()) options.max_steps = request.max_steps();
  if (request.has_min_rcond()) options.min_rcond = request.min_rcond();
  // Validate the span first: the sampling is checked against it.
  options.sampling = Sampling::Count(2);
  Status status = options.Validate();
  if (!status.ok()) {
    return Status(status.code(), ProtoFieldPath("Shoot", status.field()), status.message());
  }
  StatusOr<Sampling> sampling =
      SamplingFromProto(request.sampling(), options.t_final, limits, "sampling");
  if (!sampling.ok()) return sampling.status();
  options.sampling = *sampling;
  return options;
}

StatusOr<TwoPointOptions> TwoPointOptionsFromProto(const v1::SolveTwoPointRequest& request,
                                                   const Robot& robot,
                                                   const ServiceLimits& limits) {
  TwoPointOptions options;
  if (request.nodes() != 0) options.nodes = request.nodes();
  if (options.nodes > limits.max_nodes) {
    return InvalidArgumentError("nodes", fmt::format("N = {} exceeds this server's cap of {}",
                                                     options.nodes, limits.max_nodes));
  }
  if (request.has_limits()) {
    StatusOr<JointLimits> joint_limits = LimitsFromProto(request.limits(), robot.dof(), "limits");
    if (!joint_limits.ok()) return joint_limits.status();
    options.limits = std::move(*joint_limits);
  } else {
    options.limits = robot.limits();
  }
  if (request.vias_size() > limits.max_vias) {
    return InvalidArgumentError("vias",
                                fmt::format("has {} entries, more than this server's cap of {}",
                                            request.vias_size(), limits.max_vias));
  }
  for (const v1::ViaPoint& via : request.vias()) {
    options.vias.push_back(ViaPoint{via.node(), VectorFromProto(via.q())});
  }
  if (request.initial_guess_size() > 0 && request.initial_guess_size() != options.nodes + 1) {
    return InvalidArgumentError("initial_guess",
                                fmt::format("expected nodes + 1 = {} configurations, got {}",
                                            options.nodes + 1, request.initial_guess_size()));
  }
  for (const v1::Configuration& c : request.initial_guess()) {
    options.initial_guess.push_back(VectorFromProto(c.q()));
  }
  const v1::TwoPointSolverOptions& o = request.options();
  if (o.has_tolerance()) options.tolerance = o.tolerance();
  if (o.has_max_iterations()) options.max_iterations = o.max_iterations();
  if (o.has_polish()) options.polish = o.polish();
  if (o.has_polish_tolerance()) options.polish_tolerance = o.polish_tolerance();
  if (o.has_try_wraparound()) options.try_wraparound = o.try_wraparound();
  switch (o.method()) {
    case v1::SOLVER_METHOD_UNSPECIFIED:
    case v1::SOLVER_METHOD_AUTO:
      options.method = TwoPointMethod::kAuto;
      break;
    case v1::SOLVER_METHOD_IPOPT:
      options.method = TwoPointMethod::kIpopt;
      break;
    case v1::SOLVER_METHOD_NEWTON:
      options.method = TwoPointMethod::kNewton;
      break;
    default:
      return InvalidArgumentError(
          "options.method", fmt::format("unknown solver method {}", static_cast<int>(o.method())));
  }
  Status status = options.Validate(robot.dof());
  if (!status.ok()) {
    return Status(status.code(), ProtoFieldPath("SolveTwoPoint", status.field()), status.message());
  }
  return options;
}

TimeScaling TimeScalingFromProto(const v1::TimeScaling& scaling) {
  TimeScaling out;
  switch (scaling.spec_case()) {
    case v1::TimeScaling::kDuration:
      out.duration = scaling.duration();
      break;
    case v1::TimeScaling::kMetricSpeed:
      out.metric_speed = scaling.metric_speed();
      break;
    case v1::TimeScaling::SPEC_NOT_SET:
      out.duration = 1.0;
      break;
  }
  return out;
}

std::string ProtoFieldPath(std::string_view rpc, const std::string& core_field) {
  if (rpc == "Shoot") {
    return Rewrite(core_field, std::begin(kShootRewrites), std::end(kShootRewrites));
  }
  if (rpc == "SolveTwoPoint") {
    std::string path =
        Rewrite(core_field, std::begin(kTwoPointRewrites), std::end(kTwoPointRewrites));
    // Core indexes a guess as initial_guess[i][j]; the proto nests it as initial_guess[i].q[j].
    static const std::regex kGuess(R"(^initial_guess\[(\d+)\](\[\d+\])?$)");
    return std::regex_replace(path, kGuess, "initial_guess[$1].q$2");
  }
  return core_field;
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
  PointToProto(sample.ee, out->mutable_ee());
  out->set_speed_sq(sample.speed_sq);
}

void MatrixToProto(const MatrixXd& m, v1::Matrix* out) {
  out->set_rows(static_cast<int>(m.rows()));
  out->set_cols(static_cast<int>(m.cols()));
  out->mutable_data()->Reserve(static_cast<int>(m.size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out->add_data(m(i, j));
  }
}

void PlanarArmToProto(const PlanarArm& arm, v1::PlanarChain* out) {
  out->mutable_link_lengths()->Add(arm.lengths().begin(), arm.lengths().end());
  out->mutable_tip_masses()->Add(arm.masses().begin(), arm.masses().end());
  bool bounded = false;
  for (int i = 0; i < arm.dof(); ++i) bounded = bounded || arm.limits().IsBounded(i);
  if (bounded) {
    const JointLimits& l = arm.limits();
    out->mutable_limits()->mutable_lower()->Add(l.lower.data(), l.lower.data() + l.lower.size());
    out->mutable_limits()->mutable_upper()->Add(l.upper.data(), l.upper.data() + l.upper.size());
  }
}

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

void ShootSummaryToProto(const ShootingResult& result, v1::ShootSummary* out) {
  out->set_outcome(ShootOutcomeToProto(result.outcome));
  out->set_message(result.message);
  out->set_t_reached(result.t_reached);
  out->set_sample_count(static_cast<int>(result.samples.size()));
  out->set_steps(result.steps);
  out->set_rejected_steps(result.rejected_steps);
  out->set_metric_evaluations(result.metric_evaluations);
  out->set_solve_seconds(result.seconds);
}

void TwoPointSummaryToProto(const TwoPointResult& result, v1::TwoPointSummary* out) {
  out->set_outcome(TwoPointOutcomeToProto(result.outcome));
  out->set_message(result.message);
  out->set_ipopt_status(result.ipopt_status_name);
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
  v1::Baseline* baseline = out->mutable_baseline();
  baseline->set_length(result.baseline.length);
  baseline->set_energy(result.baseline.energy);
  for (const VectorXd& q : result.baseline.path) {
    baseline->add_path()->mutable_q()->Add(q.data(), q.data() + q.size());
  }
  for (const Eigen::Vector3d& p : result.baseline.ee_path) PointToProto(p, baseline->add_ee_path());
  v1::TwoPointTimings* timings = out->mutable_timings();
  timings->set_setup_seconds(result.timings.setup_s);
  timings->set_ipopt_seconds(result.timings.ipopt_s);
  timings->set_newton_seconds(result.timings.newton_s);
  timings->set_polish_seconds(result.timings.polish_s);
  timings->set_solve_seconds(result.timings.total_s);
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

grpc::Status ToGrpcStatus(std::string_view rpc, const Status& status) {
  if (status.ok()) return grpc::Status::OK;
  const grpc::StatusCode code = GrpcCode(status.code());
  const std::string field = ProtoFieldPath(rpc, status.field());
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
