#include "service.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <grpc/grpc.h>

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

grpc::Status Busy(int cap) {
  return grpc::Status(
      grpc::StatusCode::RESOURCE_EXHAUSTED,
      fmt::format("server busy: all {} solve slots are in use; retry with backoff", cap));
}

grpc::Status ClientGone() {
  return grpc::Status(grpc::StatusCode::CANCELLED, "client went away while streaming");
}

grpc::Status PeerBusy(const std::string& address, int cap) {
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      fmt::format("client {} already has {} solve streams open, this server's "
                                  "per-client cap; retry with backoff when one has ended",
                                  address, cap));
}

grpc::Status OutputFull(std::int64_t used, std::int64_t capacity) {
  return grpc::Status(
      grpc::StatusCode::RESOURCE_EXHAUSTED,
      fmt::format("server busy: {} of its {} bytes of answer buffers are held by streams waiting "
                  "on their readers; retry with backoff",
                  used, capacity));
}

grpc::Status ShuttingDown() {
  return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                      "server shutting down; retry on another replica");
}

// Progress messages are thinned out after the first kProgressEvery iterations (then one at each
// power of two), so that the progress of a long solve fits in the stream's flow-control window
// and its Write never waits on a client that does not read while the solve holds its slot.
constexpr int kProgressEvery = 256;

bool ProgressDue(int iteration) {
  return iteration < kProgressEvery || (iteration & (iteration - 1)) == 0;
}

// Samples a stream may carry: the sampling's count, or its step's count over the span (when the
// span is known: `span` > 0), within the server's sample cap.
std::int64_t SampleCountBound(const Sampling& sampling, double span) {
  if (sampling.count > 0) return std::min<std::int64_t>(sampling.count, sampling.max_samples);
  if (sampling.step > 0 && span > 0 && span / sampling.step < 1e12) {
    return std::min<std::int64_t>(static_cast<std::int64_t>(span / sampling.step) + 2,
                                  sampling.max_samples);
  }
  return sampling.max_samples;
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
  std::atomic<bool> shutdown{false};  // stopped by StopAllSolves
  std::atomic<bool> writing{false};   // the computation has ended: the answer is being written
  grpc::ServerContext* call;

  StopPolicy(grpc::ServerContext* context, double max_solve_seconds)
      : server_cap_s(max_solve_seconds), call(context) {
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
    if (shutdown.load()) {
      return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                          fmt::format("server shutting down: solve stopped after {:.3f} s at the "
                                      "end of its grace period; retry on another replica",
                                      elapsed_s));
    }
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
  ~SolveSlot() { Release(); }
  bool acquired() const { return in_flight_ != nullptr; }
  /// Frees the slot when the computation ends, before the answer is written.
  void Release() {
    if (in_flight_ != nullptr) in_flight_->fetch_sub(1);
    in_flight_ = nullptr;
  }

 private:
  std::atomic<int>* in_flight_ = nullptr;
};

// A solve stream after its request was accepted: the stop policy, the slot (released when the
// computation ends), the stream's share of the output budget and the write deadline.
struct GeodesicServiceImpl::Stream {
  grpc::ServerContext* context;
  StopPolicy& stop;
  SolveSlot& slot;
  OutputReservation& output;
  WriteWatchdog& watchdog;
  bool write_deadline_passed = false;

  // The computation has ended: free the slot before writing.
  void ComputationDone() {
    slot.Release();
    stop.writing.store(true);
  }

  // One message under the write deadline; false when the client is gone or did not take it in
  // time.
  template <typename Response>
  bool Write(grpc::ServerWriter<Response>* writer, const Response& message) {
    WriteWatchdog::Scope scope(&watchdog, context);
    const bool ok = writer->Write(message);
    if (scope.fired()) write_deadline_passed = true;
    return ok && !write_deadline_passed;
  }

  // The samples in batches; each batch written gives its bytes back to the output budget.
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
      if (!Write(writer, response)) return false;
      output.Release(static_cast<std::int64_t>(response.ByteSizeLong()));
    }
    return true;
  }

  // The summary goes out together with the OK status (one transport operation), still under the
  // write deadline.
  template <typename Response>
  void WriteLast(grpc::ServerWriter<Response>* writer, const Response& message) {
    WriteWatchdog::Scope scope(&watchdog, context);
    writer->WriteLast(message, grpc::WriteOptions());
    if (scope.fired()) write_deadline_passed = true;
  }

  // The status of a stream whose Write failed.
  grpc::Status WriteFailed() const {
    if (write_deadline_passed) {
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                          fmt::format("write deadline: the client did not read the stream for "
                                      "{:.3g} s",
                                      std::chrono::duration<double>(watchdog.timeout()).count()));
    }
    if (stop.shutdown.load()) return ShuttingDown();
    return ClientGone();
  }
};

GeodesicServiceImpl::GeodesicServiceImpl(ServiceLimits limits)
    : limits_(limits),
      output_budget_(limits.max_pending_output_bytes),
      peer_limits_(limits.SolvesPerPeer()),
      watchdog_(std::make_unique<WriteWatchdog>(std::chrono::milliseconds(
          static_cast<long>(std::min(limits.write_timeout_seconds, 1e9) * 1e3)))),
      lender_(&in_flight_, limits.max_concurrent_solves) {}

void GeodesicServiceImpl::StopAllSolves() {
  std::lock_guard<std::mutex> lock(stops_mutex_);
  stopping_ = true;
  for (StopPolicy* stop : stops_) {
    stop->shutdown.store(true);
    stop->signal.RequestCancel();
    // A computing solve returns its UNAVAILABLE through the normal path (sent before the call
    // completes). A handler blocked in Write is unblocked by cancelling its call with the status
    // (the call is alive: its handler leaves stops_, under this mutex, before it returns).
    if (stop->writing.load()) {
      grpc_call_cancel_with_status(stop->call->c_call(), GRPC_STATUS_UNAVAILABLE,
                                   "server shutting down: the stream was cut at the end of the "
                                   "grace period; retry on another replica",
                                   nullptr);
    }
  }
}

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
  // (The interceptor has ended such a call already; this keeps any work from starting.)
  if (auth_ != nullptr && !auth_->Allows(context->client_metadata())) {
    return finish(Unauthenticated());
  }
  StatusOr<Model> model = ModelFromProto(robot, metric, limits_, &urdf_cache_);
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
    std::int64_t answer_bytes = 0;
    auto solver = prepare(call, &answer_bytes);
    if (!solver.ok()) return ToGrpcStatus(solver.status());
    if (answer_bytes > limits_.max_stream_output_bytes) {
      return ToGrpcStatus(InvalidArgumentError(
          "sampling", fmt::format("the answer would take up to {} bytes, more than this server's "
                                  "cap of {} bytes per stream; ask for fewer samples",
                                  answer_bytes, limits_.max_stream_output_bytes)));
    }
    PeerLimits::Slot peer(&peer_limits_, PeerAddress(context->peer()));
    if (!peer.acquired()) return PeerBusy(peer.address(), peer_limits_.cap());
    OutputReservation output(&output_budget_, answer_bytes);
    if (!output.acquired()) return OutputFull(output_budget_.used(), output_budget_.capacity());
    SolveSlot slot(&in_flight_, limits_.max_concurrent_solves);
    if (!slot.acquired()) return Busy(limits_.max_concurrent_solves);
    StopPolicy stop(context, limits_.max_solve_seconds);
    {
      std::lock_guard<std::mutex> lock(stops_mutex_);
      if (stopping_) return ShuttingDown();
      stops_.insert(&stop);
    }
    ++streams_open_;
    Stream stream{context, stop, slot, output, *watchdog_};
    grpc::Status status = run(call, *solver, stream);
    --streams_open_;
    std::lock_guard<std::mutex> lock(stops_mutex_);
    stops_.erase(&stop);
    return status;
  });
}

grpc::Status GeodesicServiceImpl::Shoot(grpc::ServerContext* context,
                                        const v1::ShootRequest* request,
                                        grpc::ServerWriter<v1::ShootResponse>* writer) {
  int batch = 0;
  const auto prepare = [&](Call& call, std::int64_t* answer_bytes) -> StatusOr<ShootingSolver> {
    StatusOr<int> b = BatchSizeFromProto(request->batch_size(), limits_);
    if (!b.ok()) return b.status();
    batch = *b;
    StatusOr<ShootInput> in = ShootFromProto(*request, limits_);
    if (!in.ok()) return in.status();
    *answer_bytes =
        EstimateAnswerBytes(SampleCountBound(in->problem.sampling, in->problem.t_final),
                            call.model.metric->dim(), in->problem.sampling.chain_points);
    return ShootingSolver::Create(*call.model.metric, std::move(in->problem), in->settings);
  };
  const auto run = [&](Call& call, const ShootingSolver& solver, Stream& stream) -> grpc::Status {
    ShootingResult result = solver.Run(&stream.stop.signal);
    stream.ComputationDone();
    call.log.Set("outcome", std::string(ShootingOutcomeName(result.outcome)));
    call.log.Set("steps", std::int64_t{result.steps});
    if (result.outcome == ShootingOutcome::kCancelled ||
        result.outcome == ShootingOutcome::kDeadline) {
      return stream.stop.Stopped(context, call.log.ElapsedSeconds());
    }
    call.log.Set("samples", static_cast<std::int64_t>(result.samples.size()));
    if (!stream.WriteSampleBatches(result.samples, batch, writer)) return stream.WriteFailed();
    v1::ShootResponse response;
    ShootSummaryToProto(result, response.mutable_summary());
    ChainInfoToProto(*call.model.robot, response.mutable_summary()->mutable_chain());
    response.mutable_summary()->set_server_seconds(call.log.ElapsedSeconds());
    stream.WriteLast(writer, response);
    if (stream.write_deadline_passed) return stream.WriteFailed();
    return grpc::Status::OK;
  };
  return HandleSolve(kShoot, context, request->robot(), request->metric(), prepare, run);
}

grpc::Status GeodesicServiceImpl::SolveTwoPoint(
    grpc::ServerContext* context, const v1::SolveTwoPointRequest* request,
    grpc::ServerWriter<v1::SolveTwoPointResponse>* writer) {
  int batch = 0;
  const auto prepare = [&](Call& call, std::int64_t* answer_bytes) -> StatusOr<TwoPointSolver> {
    StatusOr<int> b = BatchSizeFromProto(request->batch_size(), limits_);
    if (!b.ok()) return b.status();
    batch = *b;
    StatusOr<TwoPointInput> in = TwoPointFromProto(*request, *call.model.robot, limits_);
    if (!in.ok()) return in.status();
    call.log.Set("nodes", std::int64_t{in->problem.nodes});
    if (in->problem.sampling) {
      *answer_bytes = EstimateAnswerBytes(
          SampleCountBound(*in->problem.sampling, in->problem.time_scaling.duration),
          call.model.metric->dim(), in->problem.sampling->chain_points);
    } else {
      *answer_bytes = EstimateAnswerBytes(0, call.model.metric->dim(), false);
    }
    return TwoPointSolver::Create(*call.model.metric, std::move(in->problem), in->settings);
  };
  const auto run = [&](Call& call, const TwoPointSolver& solver, Stream& stream) -> grpc::Status {
    StopPolicy& stop = stream.stop;
    // The search's starts run on this thread and on the idle solve slots the lender finds.
    SolveControl control{&stop.signal, {}, &lender_};
    if (request->report_progress()) {
      control.progress = [&](const SolverProgress& p) {
        if (!ProgressDue(p.iteration)) return;
        v1::SolveTwoPointResponse response;
        v1::Progress* out = response.mutable_progress();
        out->set_iteration(p.iteration);
        out->set_objective(p.objective);
        out->set_inf_pr(p.inf_pr);
        out->set_inf_du(p.inf_du);
        out->set_elapsed_seconds(call.log.ElapsedSeconds());
        // A failed write means the client is gone: stop at the next iteration.
        if (!stream.Write(writer, response)) stop.signal.RequestCancel();
      };
    }
    StatusOr<TwoPointResult> result = solver.Solve(control);
    stream.ComputationDone();
    if (stream.write_deadline_passed) return stream.WriteFailed();
    if (!result.ok()) return ToGrpcStatus(result.status());
    call.log.Set("outcome", std::string(TwoPointOutcomeName(result->outcome)));
    call.log.Set("iterations", std::int64_t{result->iterations});
    if (result->outcome == TwoPointOutcome::kCancelled ||
        result->outcome == TwoPointOutcome::kDeadline) {
      return stop.Stopped(context, call.log.ElapsedSeconds());
    }
    call.log.Set("samples", static_cast<std::int64_t>(result->samples.size()));
    if (!stream.WriteSampleBatches(result->samples, batch, writer)) return stream.WriteFailed();
    v1::SolveTwoPointResponse response;
    v1::TwoPointSummary* summary = response.mutable_summary();
    TwoPointSummaryToProto(*result, summary);
    ChainInfoToProto(*call.model.robot, summary->mutable_chain());
    summary->mutable_timings()->set_server_seconds(call.log.ElapsedSeconds());
    stream.WriteLast(writer, response);
    if (stream.write_deadline_passed) return stream.WriteFailed();
    return grpc::Status::OK;
  };
  return HandleSolve(kSolveTwoPoint, context, request->robot(), request->metric(), prepare, run);
}

grpc::Status GeodesicServiceImpl::SolveTwoPointBatch(
    grpc::ServerContext* context, const v1::SolveTwoPointBatchRequest* request,
    grpc::ServerWriter<v1::SolveTwoPointBatchResponse>* writer) {
  const auto prepare = [&](Call& call, std::int64_t* answer_bytes) -> StatusOr<BatchInput> {
    StatusOr<BatchInput> in = BatchFromProto(*request, *call.model.robot, limits_);
    if (!in.ok()) return in;
    call.log.Set("items", static_cast<std::int64_t>(in->count));
    // Items are written as they complete, one message of at most batch_size items at a time
    // (Write blocks until the client takes it): that message is what waits on the reader.
    const std::int64_t samples =
        in->base.sampling ? SampleCountBound(*in->base.sampling, in->base.time_scaling.duration)
                          : 0;
    *answer_bytes = EstimateBatchMessageBytes(std::min<long>(in->count, in->batch_size), samples,
                                              call.model.metric->dim(),
                                              in->base.sampling && in->base.sampling->chain_points);
    return in;
  };
  const auto run = [&](Call& call, const BatchInput& batch, Stream& stream) -> grpc::Status {
    StopPolicy& stop = stream.stop;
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
      // A failed write means the client is gone or missed the write deadline: stop at the next
      // item or iteration.
      if (!stream.Write(writer, pending)) stop.signal.RequestCancel();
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
    stream.ComputationDone();
    std::lock_guard<std::mutex> lock(write_mutex);
    if (pending.items().items_size() > 0) write_pending();
    if (stream.write_deadline_passed) return stream.WriteFailed();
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
    stream.WriteLast(writer, response);
    if (stream.write_deadline_passed) return stream.WriteFailed();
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
        for (const Eigen::Vector3d& p : call.model.robot->ChainPoints(q)) {
          PointToProto(p, response->add_chain_points());
        }
        ChainInfoToProto(*call.model.robot, response->mutable_chain());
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
  if (auth_ != nullptr && !auth_->Allows(context->client_metadata())) {
    grpc::Status status = Unauthenticated();
    log.SetStatus(rpc::GrpcCodeName(status.error_code()), status.error_message());
    return status;
  }
  for (const BuiltinRobot& entry : BuiltinRobots()) {
    RobotInfoToProto(*entry.robot, entry.description, response->add_robots());
  }
  log.SetStatus(rpc::GrpcCodeName(grpc::StatusCode::OK), "");
  return grpc::Status::OK;
}

}  // namespace geodesic::server
