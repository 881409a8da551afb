#include "service.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "convert.h"
#include "geodesic/metric.h"
#include "geodesic/shooting.h"
#include "geodesic/stop.h"
#include "geodesic/trajectory.h"
#include "geodesic/two_point.h"
#include "logging.h"

namespace geodesic::server {
namespace {

constexpr std::string_view kShoot = "Shoot";
constexpr std::string_view kSolveTwoPoint = "SolveTwoPoint";
constexpr std::string_view kEvaluateMetric = "EvaluateMetric";
constexpr std::string_view kListRobots = "ListRobots";

const char* GrpcCodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return "UNKNOWN";
  }
}

grpc::Status Finish(RequestLog* log, grpc::Status status) {
  log->SetStatus(GrpcCodeName(status.error_code()), status.error_message());
  return status;
}

grpc::Status UnimplementedUrdf() {
  return grpc::Status(grpc::StatusCode::UNIMPLEMENTED,
                      "robot.urdf: URDF robots are reserved in geodesic.v1 but not served yet; "
                      "use robot.builtin_name or robot.planar");
}

// Stops a solve when the client cancels (ServerContext::IsCancelled, polled at most once per
// millisecond from the integrator steps and solver iterations: one poll costs up to ~100 µs),
// at the client's deadline, or at the server's own solve time cap, whichever comes first.
struct StopPolicy {
  StopSignal signal;
  bool server_cap_binds = false;
  double server_cap_s = 0;

  StopPolicy(grpc::ServerContext* context, double max_solve_seconds)
      : server_cap_s(max_solve_seconds) {
    using std::chrono::duration_cast;
    const auto now_steady = StopSignal::Clock::now();
    auto budget = std::chrono::duration<double>(max_solve_seconds);
    const auto client_deadline = context->deadline();
    if (client_deadline != std::chrono::system_clock::time_point::max()) {
      const std::chrono::duration<double> client_budget =
          client_deadline - std::chrono::system_clock::now();
      server_cap_binds = client_budget > budget;
      budget = std::min(budget, client_budget);
    } else {
      server_cap_binds = true;
    }
    signal.set_deadline(now_steady + duration_cast<StopSignal::Clock::duration>(budget));
    signal.set_cancel_poll([context] { return context->IsCancelled(); });
  }

  // The status for a solve that core reports as stopped.
  grpc::Status Stopped(grpc::ServerContext* context, double elapsed_s) const {
    const bool client_deadline_passed =
        context->deadline() != std::chrono::system_clock::time_point::max() &&
        std::chrono::system_clock::now() >= context->deadline();
    if (client_deadline_passed) {
      return grpc::Status(
          grpc::StatusCode::DEADLINE_EXCEEDED,
          fmt::format("client deadline exceeded; solve stopped after {:.3f} s", elapsed_s));
    }
    if (context->IsCancelled()) {
      return grpc::Status(grpc::StatusCode::CANCELLED,
                          fmt::format("cancelled by the client after {:.3f} s", elapsed_s));
    }
    if (server_cap_binds) {
      return grpc::Status(
          grpc::StatusCode::DEADLINE_EXCEEDED,
          fmt::format("solve stopped at this server's limit of {} s per solve", server_cap_s));
    }
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        fmt::format("deadline exceeded; solve stopped after {:.3f} s", elapsed_s));
  }
};

template <typename Response>
bool WriteSampleBatches(const std::vector<Sample>& samples, int batch_size,
                        grpc::ServerWriter<Response>* writer) {
  Response response;
  const size_t batch = static_cast<size_t>(batch_size);
  for (size_t first = 0; first < samples.size(); first += batch) {
    response.Clear();
    v1::SampleBatch* out = response.mutable_samples();
    out->set_first_index(static_cast<int>(first));
    const size_t end = std::min(samples.size(), first + batch);
    out->mutable_samples()->Reserve(static_cast<int>(end - first));
    for (size_t i = first; i < end; ++i) SampleToProto(samples[i], out->add_samples());
    // (No buffer_hint here: combined with WriteLast below it hangs the stream in gRPC 1.51.)
    if (!writer->Write(response)) return false;
  }
  return true;
}

grpc::Status ClientGone() {
  return grpc::Status(grpc::StatusCode::CANCELLED, "client went away while streaming");
}

}  // namespace

// Holds one of the server's solve slots for the lifetime of a call.
class GeodesicServiceImpl::SolveSlot {
 public:
  SolveSlot(std::atomic<int>* in_flight, int cap) {
    int current = in_flight->load();
    while (current < cap) {
      if (in_flight->compare_exchange_weak(current, current + 1)) {
        in_flight_ = in_flight;
        return;
      }
    }
  }
  SolveSlot(const SolveSlot&) = delete;
  SolveSlot& operator=(const SolveSlot&) = delete;
  ~SolveSlot() {
    if (in_flight_ != nullptr) in_flight_->fetch_sub(1);
  }
  bool acquired() const { return in_flight_ != nullptr; }

 private:
  std::atomic<int>* in_flight_ = nullptr;
};

namespace {
grpc::Status Busy(int cap) {
  return grpc::Status(
      grpc::StatusCode::RESOURCE_EXHAUSTED,
      fmt::format("server busy: all {} solve slots are in use; retry with backoff", cap));
}
}  // namespace

grpc::Status GeodesicServiceImpl::Shoot(grpc::ServerContext* context,
                                        const v1::ShootRequest* request,
                                        grpc::ServerWriter<v1::ShootResponse>* writer) {
  ++served_;
  RequestLog log(kShoot, context->peer());
  if (request->robot().has_urdf()) return Finish(&log, UnimplementedUrdf());
  StatusOr<Model> model = ModelFromProto(request->robot(), request->metric(), limits_);
  if (!model.ok()) return Finish(&log, ToGrpcStatus(kShoot, model.status()));
  log.Set("robot", model->robot_label);
  log.Set("dof", std::int64_t{model->robot->dof()});
  StatusOr<ShootingOptions> options = ShootingOptionsFromProto(*request, limits_);
  if (!options.ok()) return Finish(&log, ToGrpcStatus(kShoot, options.status()));
  StatusOr<int> batch = BatchSizeFromProto(request->batch_size(), limits_);
  if (!batch.ok()) return Finish(&log, ToGrpcStatus(kShoot, batch.status()));

  // Malformed vectors are INVALID_ARGUMENT even when the server is busy (core checks again).
  const VectorXd q0 = VectorFromProto(request->q0());
  const VectorXd qd0 = VectorFromProto(request->qd0());
  if (Status s = ValidateConfiguration(*model->metric, q0, "q0"); !s.ok()) {
    return Finish(&log, ToGrpcStatus(kShoot, s));
  }
  if (Status s = ValidateFiniteVector(qd0, model->metric->dim(), "qd0"); !s.ok()) {
    return Finish(&log, ToGrpcStatus(kShoot, s));
  }

  SolveSlot slot(&in_flight_, limits_.max_concurrent_solves);
  if (!slot.acquired()) return Finish(&log, Busy(limits_.max_concurrent_solves));
  StopPolicy stop(context, limits_.max_solve_seconds);
  options->stop = &stop.signal;
  StatusOr<ShootingResult> result = geodesic::Shoot(*model->metric, q0, qd0, *options);
  if (!result.ok()) return Finish(&log, ToGrpcStatus(kShoot, result.status()));
  log.Set("outcome", std::string(ShootingOutcomeName(result->outcome)));
  log.Set("steps", std::int64_t{result->steps});
  if (result->outcome == ShootingOutcome::kCancelled ||
      result->outcome == ShootingOutcome::kDeadline) {
    return Finish(&log, stop.Stopped(context, log.ElapsedSeconds()));
  }
  AttachEndEffector(*model->robot, &result->samples);
  log.Set("samples", static_cast<std::int64_t>(result->samples.size()));
  if (!WriteSampleBatches(result->samples, *batch, writer)) return Finish(&log, ClientGone());
  v1::ShootResponse response;
  ShootSummaryToProto(*result, response.mutable_summary());
  response.mutable_summary()->set_server_seconds(log.ElapsedSeconds());
  // The last message goes out together with the OK status (one transport operation).
  writer->WriteLast(response, grpc::WriteOptions());
  return Finish(&log, grpc::Status::OK);
}

grpc::Status GeodesicServiceImpl::SolveTwoPoint(
    grpc::ServerContext* context, const v1::SolveTwoPointRequest* request,
    grpc::ServerWriter<v1::SolveTwoPointResponse>* writer) {
  ++served_;
  RequestLog log(kSolveTwoPoint, context->peer());
  if (request->robot().has_urdf()) return Finish(&log, UnimplementedUrdf());
  StatusOr<Model> model = ModelFromProto(request->robot(), request->metric(), limits_);
  if (!model.ok()) return Finish(&log, ToGrpcStatus(kSolveTwoPoint, model.status()));
  log.Set("robot", model->robot_label);
  log.Set("dof", std::int64_t{model->robot->dof()});
  StatusOr<TwoPointOptions> options = TwoPointOptionsFromProto(*request, *model->robot, limits_);
  if (!options.ok()) return Finish(&log, ToGrpcStatus(kSolveTwoPoint, options.status()));
  log.Set("nodes", std::int64_t{options->nodes});
  StatusOr<int> batch = BatchSizeFromProto(request->batch_size(), limits_);
  if (!batch.ok()) return Finish(&log, ToGrpcStatus(kSolveTwoPoint, batch.status()));
  const TimeScaling scaling = TimeScalingFromProto(request->time_scaling());
  if (Status s = scaling.Validate(); !s.ok()) return Finish(&log, ToGrpcStatus(kSolveTwoPoint, s));
  // With a metric speed the duration is known only after the solve: check the sampling against
  // a unit span now (shape, count cap) and against the real span before sampling.
  const double known_duration = scaling.duration > 0 ? scaling.duration : 1.0;
  StatusOr<Sampling> sampling =
      SamplingFromProto(request->sampling(), known_duration, limits_, "sampling");
  if (!sampling.ok()) return Finish(&log, ToGrpcStatus(kSolveTwoPoint, sampling.status()));

  const VectorXd q0 = VectorFromProto(request->q0());
  const VectorXd q1 = VectorFromProto(request->q1());
  for (const auto& [q, field] : {std::pair{&q0, "q0"}, std::pair{&q1, "q1"}}) {
    if (Status s = ValidateConfiguration(*model->metric, *q, field); !s.ok()) {
      return Finish(&log, ToGrpcStatus(kSolveTwoPoint, s));
    }
  }

  SolveSlot slot(&in_flight_, limits_.max_concurrent_solves);
  if (!slot.acquired()) return Finish(&log, Busy(limits_.max_concurrent_solves));
  StopPolicy stop(context, limits_.max_solve_seconds);
  options->stop = &stop.signal;
  ProgressCallback progress;
  if (request->report_progress()) {
    progress = [&](const SolverProgress& p) {
      v1::SolveTwoPointResponse response;
      v1::Progress* out = response.mutable_progress();
      out->set_iteration(p.iteration);
      out->set_objective(p.objective);
      out->set_inf_pr(p.inf_pr);
      out->set_inf_du(p.inf_du);
      out->set_elapsed_seconds(log.ElapsedSeconds());
      // A failed write means the client is gone: stop at the next iteration.
      if (!writer->Write(response)) stop.signal.RequestCancel();
    };
  }
  StatusOr<TwoPointResult> result =
      geodesic::SolveTwoPoint(*model->metric, q0, q1, *options, progress);
  if (!result.ok()) return Finish(&log, ToGrpcStatus(kSolveTwoPoint, result.status()));
  log.Set("outcome", std::string(TwoPointOutcomeName(result->outcome)));
  log.Set("iterations", std::int64_t{result->iterations});
  if (result->outcome == TwoPointOutcome::kCancelled ||
      result->outcome == TwoPointOutcome::kDeadline) {
    return Finish(&log, stop.Stopped(context, log.ElapsedSeconds()));
  }

  // Core's baseline knows only the metric; the end-effector path (the paper's Fig. 3b) needs
  // the robot.
  if (result->baseline.ee_path.empty()) {
    for (const VectorXd& q : result->baseline.path) {
      result->baseline.ee_path.push_back(model->robot->EndEffectorPosition(q));
    }
  }
  v1::SolveTwoPointResponse response;
  v1::TwoPointSummary* summary = response.mutable_summary();
  TwoPointSummaryToProto(*result, summary);
  const auto sampling_start = std::chrono::steady_clock::now();
  std::vector<Sample> samples;
  if (!result->nodes.empty()) {
    const double duration =
        scaling.duration > 0 ? scaling.duration : result->length / scaling.metric_speed;
    Status sampled = OkStatus();
    if (std::isfinite(duration) && duration > 0) {
      StatusOr<Sampling> final_sampling =
          SamplingFromProto(request->sampling(), duration, limits_, "sampling");
      sampled = final_sampling.status();
      if (final_sampling.ok()) sampling = std::move(final_sampling);
    }
    if (sampled.ok()) {
      StatusOr<std::vector<Sample>> s =
          SampleTwoPoint(*model->metric, *result, q0, scaling, *sampling);
      sampled = s.status();
      if (s.ok()) samples = std::move(*s);
    }
    if (!sampled.ok()) {
      // An answer that converged but cannot be sampled as asked is the caller's error; an
      // unconverged one still gets its summary (the outcome is the news).
      if (result->outcome == TwoPointOutcome::kConverged) {
        return Finish(&log, ToGrpcStatus(kSolveTwoPoint, sampled));
      }
      summary->set_message(summary->message() + "; not sampled: " + sampled.ToString());
    }
  }
  AttachEndEffector(*model->robot, &samples);
  summary->set_sample_count(static_cast<int>(samples.size()));
  summary->set_duration(samples.empty() ? 0.0 : samples.back().t);
  summary->mutable_timings()->set_sampling_seconds(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sampling_start).count());
  log.Set("samples", static_cast<std::int64_t>(samples.size()));
  if (!WriteSampleBatches(samples, *batch, writer)) return Finish(&log, ClientGone());
  summary->mutable_timings()->set_server_seconds(log.ElapsedSeconds());
  writer->WriteLast(response, grpc::WriteOptions());
  return Finish(&log, grpc::Status::OK);
}

grpc::Status GeodesicServiceImpl::EvaluateMetric(grpc::ServerContext* context,
                                                 const v1::EvaluateMetricRequest* request,
                                                 v1::EvaluateMetricResponse* response) {
  ++served_;
  RequestLog log(kEvaluateMetric, context->peer());
  if (request->robot().has_urdf()) return Finish(&log, UnimplementedUrdf());
  StatusOr<Model> model = ModelFromProto(request->robot(), request->metric(), limits_);
  if (!model.ok()) return Finish(&log, ToGrpcStatus(kEvaluateMetric, model.status()));
  log.Set("robot", model->robot_label);
  log.Set("dof", std::int64_t{model->robot->dof()});
  const Metric& metric = *model->metric;
  const VectorXd q = VectorFromProto(request->q());
  if (Status s = ValidateConfiguration(metric, q, "q"); !s.ok()) {
    return Finish(&log, ToGrpcStatus(kEvaluateMetric, s));
  }
  MetricEval eval;
  const int order = request->include_derivatives() ? 1 : 0;
  eval.Resize(metric.dim(), order);
  metric.Evaluate(q, order, &eval);
  MatrixToProto(eval.g, response->mutable_g());
  if (request->include_derivatives()) {
    for (const MatrixXd& dg : eval.dg) MatrixToProto(dg, response->add_dg());
  }
  GeometryWorkspace ws;
  const Status definite = CheckPositiveDefinite(metric, q, "q", &ws);
  response->set_positive_definite(definite.ok());
  if (definite.ok()) {
    const Eigen::LLT<MatrixXd> llt(eval.g);
    response->set_rcond(CholeskyRcond(llt));
    MatrixToProto(llt.solve(MatrixXd::Identity(metric.dim(), metric.dim())),
                  response->mutable_g_inv());
    StatusOr<std::vector<MatrixXd>> gamma = ChristoffelSymbols(metric, q);
    if (!gamma.ok()) return Finish(&log, ToGrpcStatus(kEvaluateMetric, gamma.status()));
    for (const MatrixXd& g : *gamma) MatrixToProto(g, response->add_christoffel());
  } else {
    response->set_message(definite.message());
  }
  PointToProto(model->robot->EndEffectorPosition(q), response->mutable_end_effector());
  response->set_description(metric.Describe());
  log.Set("outcome", std::string(definite.ok() ? "POSITIVE_DEFINITE" : "SINGULAR"));
  return Finish(&log, grpc::Status::OK);
}

grpc::Status GeodesicServiceImpl::ListRobots(grpc::ServerContext* context,
                                             const v1::ListRobotsRequest* /*request*/,
                                             v1::ListRobotsResponse* response) {
  ++served_;
  RequestLog log(kListRobots, context->peer());
  for (const auto& arm : BuiltinRobots()) {
    v1::RobotInfo* info = response->add_robots();
    info->set_name(arm->name());
    info->set_dof(arm->dof());
    info->set_description(fmt::format(
        "planar {}R arm of the paper: unit link lengths, unit point masses at the link tips, "
        "relative joint angles, unbounded revolute joints",
        arm->dof()));
    PlanarArmToProto(*arm, info->mutable_planar());
  }
  return Finish(&log, grpc::Status::OK);
}

}  // namespace geodesic::server
