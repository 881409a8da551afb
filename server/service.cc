#include "service.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "convert.h"
#include "geodesic/metric.h"
#include "geodesic/robots.h"
#include "geodesic/shooting.h"
#include "geodesic/stop.h"
#include "geodesic/trajectory.h"
#include "geodesic/two_point.h"
#include "logging.h"
#include "support/grpc_code_name.h"

namespace geodesic::server {
namespace {

constexpr std::string_view kShoot = "Shoot";
constexpr std::string_view kSolveTwoPoint = "SolveTwoPoint";
constexpr std::string_view kSolveTwoPointBatch = "SolveTwoPointBatch";
// A batch writes its pending items at least this often while items complete.
constexpr double kBatchFlushSeconds = 0.02;
constexpr std::string_view kEvaluateMetric = "EvaluateMetric";
constexpr std::string_view kListRobots = "ListRobots";

grpc::Status UnimplementedUrdf() {
  return grpc::Status(grpc::StatusCode::UNIMPLEMENTED,
                      "robot.urdf: URDF robots are reserved in geodesic.v1 but not served yet; "
                      "use robot.builtin_name or robot.planar");
}

grpc::Status Busy(int cap) {
  return grpc::Status(
      grpc::StatusCode::RESOURCE_EXHAUSTED,
      fmt::format("server busy: all {} solve slots are in use; retry with backoff", cap));
}

grpc::Status ClientGone() {
  return grpc::Status(grpc::StatusCode::CANCELLED, "client went away while streaming");
}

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

}  // namespace

// One RPC in flight: its log line and, once resolved, its robot and metric.
struct GeodesicServiceImpl::Call {
  Call(std::string_view rpc, std::string peer) : log(rpc, std::move(peer)) {}
  RequestLog log;
  Model model;
};

// Stops a solve when the client cancels (ServerContext::IsCancelled, polled at most once per
// millisecond from the integrator steps and solver iterations: one poll costs up to ~100 µs),
// at the client's deadline, or at the server's own solve time cap, whichever comes first.
struct GeodesicServiceImpl::StopPolicy {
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

template <typename Body>
grpc::Status GeodesicServiceImpl::Handle(std::string_view rpc, grpc::ServerContext* context,
                                         const v1::Robot& robot, const v1::Metric& metric,
                                         Body&& body) {
  ++served_;
  Call call(rpc, context->peer());
  const auto finish = [&call](grpc::Status status) {
    call.log.SetStatus(rpc::GrpcCodeName(status.error_code()), status.error_message());
    return status;
  };
  if (robot.has_urdf()) return finish(UnimplementedUrdf());
  StatusOr<Model> model = ModelFromProto(robot, metric, limits_);
  if (!model.ok()) return finish(ToGrpcStatus(model.status()));
  call.model = std::move(*model);
  call.log.Set("robot", call.model.robot_label);
  call.log.Set("dof", std::int64_t{call.model.robot->dof()});
  return finish(body(call));
}

template <typename Prepare, typename Run>
grpc::Status GeodesicServiceImpl::HandleSolve(std::string_view rpc, grpc::ServerContext* context,
                                              const v1::Robot& robot, const v1::Metric& metric,
                                              Prepare&& prepare, Run&& run) {
  return Handle(rpc, context, robot, metric, [&](Call& call) -> grpc::Status {
    // Malformed requests are INVALID_ARGUMENT even when the server is busy: validate first.
    auto solver = prepare(call);
    if (!solver.ok()) return ToGrpcStatus(solver.status());
    SolveSlot slot(&in_flight_, limits_.max_concurrent_solves);
    if (!slot.acquired()) return Busy(limits_.max_concurrent_solves);
    StopPolicy stop(context, limits_.max_solve_seconds);
    return run(call, *solver, stop);
  });
}

grpc::Status GeodesicServiceImpl::Shoot(grpc::ServerContext* context,
                                        const v1::ShootRequest* request,
                                        grpc::ServerWriter<v1::ShootResponse>* writer) {
  int batch = 0;
  const auto prepare = [&](Call& call) -> StatusOr<ShootingSolver> {
    StatusOr<int> b = BatchSizeFromProto(request->batch_size(), limits_);
    if (!b.ok()) return b.status();
    batch = *b;
    StatusOr<ShootInput> in = ShootFromProto(*request, limits_);
    if (!in.ok()) return in.status();
    return ShootingSolver::Create(*call.model.metric, std::move(in->problem), in->settings);
  };
  const auto run = [&](Call& call, const ShootingSolver& solver, StopPolicy& stop) -> grpc::Status {
    ShootingResult result = solver.Run(&stop.signal);
    call.log.Set("outcome", std::string(ShootingOutcomeName(result.outcome)));
    call.log.Set("steps", std::int64_t{result.steps});
    if (result.outcome == ShootingOutcome::kCancelled ||
        result.outcome == ShootingOutcome::kDeadline) {
      return stop.Stopped(context, call.log.ElapsedSeconds());
    }
    call.log.Set("samples", static_cast<std::int64_t>(result.samples.size()));
    if (!WriteSampleBatches(result.samples, batch, writer)) return ClientGone();
    v1::ShootResponse response;
    ShootSummaryToProto(result, response.mutable_summary());
    response.mutable_summary()->set_server_seconds(call.log.ElapsedSeconds());
    // The last message goes out together with the OK status (one transport operation).
    writer->WriteLast(response, grpc::WriteOptions());
    return grpc::Status::OK;
  };
  return HandleSolve(kShoot, context, request->robot(), request->metric(), prepare, run);
}

grpc::Status GeodesicServiceImpl::SolveTwoPoint(
    grpc::ServerContext* context, const v1::SolveTwoPointRequest* request,
    grpc::ServerWriter<v1::SolveTwoPointResponse>* writer) {
  int batch = 0;
  const auto prepare = [&](Call& call) -> StatusOr<TwoPointSolver> {
    StatusOr<int> b = BatchSizeFromProto(request->batch_size(), limits_);
    if (!b.ok()) return b.status();
    batch = *b;
    StatusOr<TwoPointInput> in = TwoPointFromProto(*request, *call.model.robot, limits_);
    if (!in.ok()) return in.status();
    call.log.Set("nodes", std::int64_t{in->problem.nodes});
    return TwoPointSolver::Create(*call.model.metric, std::move(in->problem), in->settings);
  };
  const auto run = [&](Call& call, const TwoPointSolver& solver, StopPolicy& stop) -> grpc::Status {
    // The search's starts run on this thread and on the idle solve slots the lender finds.
    SolveControl control{&stop.signal, {}, &lender_};
    if (request->report_progress()) {
      control.progress = [&](const SolverProgress& p) {
        v1::SolveTwoPointResponse response;
        v1::Progress* out = response.mutable_progress();
        out->set_iteration(p.iteration);
        out->set_objective(p.objective);
        out->set_inf_pr(p.inf_pr);
        out->set_inf_du(p.inf_du);
        out->set_elapsed_seconds(call.log.ElapsedSeconds());
        // A failed write means the client is gone: stop at the next iteration.
        if (!writer->Write(response)) stop.signal.RequestCancel();
      };
    }
    StatusOr<TwoPointResult> result = solver.Solve(control);
    if (!result.ok()) return ToGrpcStatus(result.status());
    call.log.Set("outcome", std::string(TwoPointOutcomeName(result->outcome)));
    call.log.Set("iterations", std::int64_t{result->iterations});
    if (result->outcome == TwoPointOutcome::kCancelled ||
        result->outcome == TwoPointOutcome::kDeadline) {
      return stop.Stopped(context, call.log.ElapsedSeconds());
    }
    call.log.Set("samples", static_cast<std::int64_t>(result->samples.size()));
    if (!WriteSampleBatches(result->samples, batch, writer)) return ClientGone();
    v1::SolveTwoPointResponse response;
    v1::TwoPointSummary* summary = response.mutable_summary();
    TwoPointSummaryToProto(*result, summary);
    summary->mutable_timings()->set_server_seconds(call.log.ElapsedSeconds());
    writer->WriteLast(response, grpc::WriteOptions());
    return grpc::Status::OK;
  };
  return HandleSolve(kSolveTwoPoint, context, request->robot(), request->metric(), prepare, run);
}

grpc::Status GeodesicServiceImpl::SolveTwoPointBatch(
    grpc::ServerContext* context, const v1::SolveTwoPointBatchRequest* request,
    grpc::ServerWriter<v1::SolveTwoPointBatchResponse>* writer) {
  const auto prepare = [&](Call& call) -> StatusOr<BatchInput> {
    StatusOr<BatchInput> in = BatchFromProto(*request, *call.model.robot, limits_);
    if (in.ok()) call.log.Set("items", static_cast<std::int64_t>(in->count));
    return in;
  };
  const auto run = [&](Call& call, const BatchInput& batch, StopPolicy& stop) -> grpc::Status {
    const Metric& metric = *call.model.metric;
    std::mutex write_mutex;  // guards everything below it and the writer
    v1::SolveTwoPointBatchResponse pending;
    long done = 0, converged = 0, not_converged = 0, failed = 0;
    bool stopped = false;
    auto last_write = std::chrono::steady_clock::now();
    const auto write_pending = [&] {  // with write_mutex held
      v1::BatchItems* items = pending.mutable_items();
      items->set_items_done(done);
      items->set_items_total(batch.count);
      // A failed write means the client is gone: stop at the next item or iteration.
      if (!writer->Write(pending)) stop.signal.RequestCancel();
      pending.Clear();
      last_write = std::chrono::steady_clock::now();
    };
    std::atomic<int> running{0}, max_running{0};
    lender_.ParallelFor(static_cast<int>(batch.count), [&](int k) {
      // A stopped batch starts no more items; the running ones stop within an iteration.
      if (stop.signal.Check() != StopReason::kNone) return;
      ++batch_items_started_;
      const int now_running = ++running;
      for (int seen = max_running.load();
           now_running > seen && !max_running.compare_exchange_weak(seen, now_running);) {
      }
      v1::BatchItem item;
      const long index = batch.first + k;
      item.set_index(index);
      bool solved = false, ok = false;
      const auto t0 = std::chrono::steady_clock::now();
      StatusOr<std::pair<int, int>> ij = batch.ItemAt(index);
      if (!ij.ok()) {
        ItemErrorToProto(ij.status(), item.mutable_error());
      } else {
        item.set_i(ij->first);
        item.set_j(ij->second);
        StatusOr<TwoPointSolver> solver = batch.SolverFor(metric, ij->first, ij->second);
        StatusOr<TwoPointResult> result =
            solver.ok() ? solver->Solve(SolveControl{&stop.signal, {}, nullptr})
                        : StatusOr<TwoPointResult>(solver.status());
        if (!result.ok()) {
          ItemErrorToProto(result.status(), item.mutable_error());
        } else if (result->outcome == TwoPointOutcome::kCancelled ||
                   result->outcome == TwoPointOutcome::kDeadline) {
          --running;
          std::lock_guard<std::mutex> lock(write_mutex);
          stopped = true;  // not an answer: the item did not complete
          return;
        } else {
          BatchItemToProto(*result, &item);
          solved = true;
          ok = result->outcome == TwoPointOutcome::kConverged;
        }
      }
      item.set_solve_seconds(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      --running;
      std::lock_guard<std::mutex> lock(write_mutex);
      ++done;
      (solved ? (ok ? converged : not_converged) : failed) += 1;
      *pending.mutable_items()->add_items() = std::move(item);
      const bool due =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_write).count() >=
          kBatchFlushSeconds;
      if (pending.items().items_size() >= batch.batch_size || due) write_pending();
    });
    std::lock_guard<std::mutex> lock(write_mutex);
    if (pending.items().items_size() > 0) write_pending();
    call.log.Set("items_done", static_cast<std::int64_t>(done));
    call.log.Set("items_failed", static_cast<std::int64_t>(failed));
    call.log.Set("parallelism", static_cast<std::int64_t>(max_running.load()));
    if (stopped || stop.signal.Check() != StopReason::kNone) {
      return stop.Stopped(context, call.log.ElapsedSeconds());
    }
    v1::SolveTwoPointBatchResponse response;
    v1::BatchSummary* summary = response.mutable_summary();
    summary->set_items_total(batch.count);
    summary->set_items_converged(converged);
    summary->set_items_not_converged(not_converged);
    summary->set_items_failed(failed);
    summary->set_max_parallelism(max_running.load());
    summary->set_server_seconds(call.log.ElapsedSeconds());
    writer->WriteLast(response, grpc::WriteOptions());
    return grpc::Status::OK;
  };
  return HandleSolve(kSolveTwoPointBatch, context, request->robot(), request->metric(), prepare,
                     run);
}

grpc::Status GeodesicServiceImpl::EvaluateMetric(grpc::ServerContext* context,
                                                 const v1::EvaluateMetricRequest* request,
                                                 v1::EvaluateMetricResponse* response) {
  return Handle(
      kEvaluateMetric, context, request->robot(), request->metric(),
      [&](Call& call) -> grpc::Status {
        const Metric& metric = *call.model.metric;
        const VectorXd q = VectorFromProto(request->q());
        if (Status s = ValidateConfiguration(metric, q, "q"); !s.ok()) {
          return ToGrpcStatus(s);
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
          if (!gamma.ok()) return ToGrpcStatus(gamma.status());
          for (const MatrixXd& g : *gamma) MatrixToProto(g, response->add_christoffel());
        } else {
          response->set_message(definite.message());
        }
        PointToProto(call.model.robot->EndEffectorPosition(q), response->mutable_end_effector());
        response->set_description(metric.Describe());
        call.log.Set("outcome", std::string(definite.ok() ? "POSITIVE_DEFINITE" : "SINGULAR"));
        return grpc::Status::OK;
      });
}

grpc::Status GeodesicServiceImpl::ListRobots(grpc::ServerContext* context,
                                             const v1::ListRobotsRequest* /*request*/,
                                             v1::ListRobotsResponse* response) {
  ++served_;
  RequestLog log(kListRobots, context->peer());
  for (const BuiltinRobot& entry : BuiltinRobots()) {
    RobotInfoToProto(*entry.robot, entry.description, response->add_robots());
  }
  log.SetStatus(rpc::GrpcCodeName(grpc::StatusCode::OK), "");
  return grpc::Status::OK;
}

}  // namespace geodesic::server
