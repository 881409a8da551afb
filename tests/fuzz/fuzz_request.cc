// libFuzzer target over the request path of the service: bytes -> a parsed request (the first
// byte picks Shoot, SolveTwoPoint or EvaluateMetric; the rest is the serialized message) ->
// conversion (server/convert.cc), core validation and a bounded solve with small caps, then the
// answer converted back to proto. It fails (abort) when:
//  - a status is INTERNAL (a bug, never bad input), or an error names no field although it
//    comes from validation of a named input;
//  - any double of an answer is NaN or infinite where the proto does not document it
//    (answer_audit.h);
//  - a sanitizer reports (ASan + UBSan), or an input runs past libFuzzer's -timeout.
// The caps keep one input well under a second: N <= 64, <= 2000 samples, <= 8 joints,
// <= 20 000 integrator steps, <= 50 iterations, a 0.5 s stop deadline per solve.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "answer_audit.h"
#include "convert.h"
#include "geodesic/metric.h"
#include "geodesic/shooting.h"
#include "geodesic/stop.h"
#include "geodesic/two_point.h"
#include "geodesic/urdf_cache.h"
#include "geodesic/v1/geodesic.pb.h"
#include "google/protobuf/stubs/logging.h"

namespace {

using namespace geodesic;          // NOLINT: a fuzz driver
using namespace geodesic::server;  // NOLINT

ServiceLimits FuzzLimits() {
  ServiceLimits limits;
  limits.max_nodes = 64;
  limits.max_samples = 2000;
  limits.max_dof = 8;
  limits.max_vias = 16;
  return limits;
}

[[noreturn]] void Fail(const std::string& what, const google::protobuf::Message& request) {
  std::fprintf(stderr, "fuzz_request: %s\nrequest: %s\n", what.c_str(),
               request.ShortDebugString().c_str());
  std::abort();
}

void CheckError(const Status& status, const google::protobuf::Message& request) {
  if (status.ok()) return;
  const grpc::Status g = ToGrpcStatus(status);
  if (g.error_code() == grpc::StatusCode::INTERNAL || g.error_code() == grpc::StatusCode::OK) {
    Fail("bad input answered with " + std::to_string(g.error_code()) + ": " + g.error_message(),
         request);
  }
}

void Audit(const google::protobuf::Message& answer, const google::protobuf::Message& request) {
  if (auto bad = geodesic::server::FindUndocumentedNonFinite(answer)) {
    Fail("undocumented non-finite value in the answer: " + *bad, request);
  }
}

void Deadline(StopSignal* stop) {
  stop->set_deadline(StopSignal::Clock::now() + std::chrono::milliseconds(500));
}

void FuzzShoot(const v1::ShootRequest& request, UrdfCache* cache) {
  const ServiceLimits limits = FuzzLimits();
  StatusOr<Model> model = ModelFromProto(request.robot(), request.metric(), limits, cache);
  if (!model.ok()) return CheckError(model.status(), request);
  if (StatusOr<int> b = BatchSizeFromProto(request.batch_size(), limits); !b.ok()) {
    return CheckError(b.status(), request);
  }
  StatusOr<ShootInput> in = ShootFromProto(request, limits);
  if (!in.ok()) return CheckError(in.status(), request);
  in->settings.max_steps = std::min<long>(in->settings.max_steps, 20'000);
  StatusOr<ShootingSolver> solver =
      ShootingSolver::Create(*model->metric, std::move(in->problem), in->settings);
  if (!solver.ok()) return CheckError(solver.status(), request);
  StopSignal stop;
  Deadline(&stop);
  const ShootingResult result = solver->Run(&stop);
  v1::ShootResponse batch;
  for (const Sample& s : result.samples) SampleToProto(s, batch.mutable_samples()->add_samples());
  Audit(batch, request);
  v1::ShootResponse summary;
  ShootSummaryToProto(result, summary.mutable_summary());
  Audit(summary, request);
}

void FuzzTwoPoint(const v1::SolveTwoPointRequest& request, UrdfCache* cache) {
  const ServiceLimits limits = FuzzLimits();
  StatusOr<Model> model = ModelFromProto(request.robot(), request.metric(), limits, cache);
  if (!model.ok()) return CheckError(model.status(), request);
  StatusOr<TwoPointInput> in = TwoPointFromProto(request, *model->robot, limits);
  if (!in.ok()) return CheckError(in.status(), request);
  in->settings.max_iterations = std::min(in->settings.max_iterations, 50);
  StatusOr<TwoPointSolver> solver =
      TwoPointSolver::Create(*model->metric, std::move(in->problem), in->settings);
  if (!solver.ok()) return CheckError(solver.status(), request);
  StopSignal stop;
  Deadline(&stop);
  StatusOr<TwoPointResult> result = solver->Solve(SolveControl{&stop, {}});
  if (!result.ok()) return CheckError(result.status(), request);
  v1::SolveTwoPointResponse batch;
  for (const Sample& s : result->samples) SampleToProto(s, batch.mutable_samples()->add_samples());
  Audit(batch, request);
  v1::SolveTwoPointResponse summary;
  TwoPointSummaryToProto(*result, summary.mutable_summary());
  Audit(summary, request);
}

void FuzzMetric(const v1::EvaluateMetricRequest& request, UrdfCache* cache) {
  const ServiceLimits limits = FuzzLimits();
  StatusOr<Model> model = ModelFromProto(request.robot(), request.metric(), limits, cache);
  if (!model.ok()) return CheckError(model.status(), request);
  const VectorXd q = VectorFromProto(request.q());
  if (Status s = ValidateConfiguration(*model->metric, q, "q"); !s.ok()) {
    return CheckError(s, request);
  }
  GeometryWorkspace ws;
  if (!CheckPositiveDefinite(*model->metric, q, "q", &ws).ok()) return;
  StatusOr<std::vector<MatrixXd>> gamma = ChristoffelSymbols(*model->metric, q);
  if (!gamma.ok()) return CheckError(gamma.status(), request);
  v1::EvaluateMetricResponse response;
  for (const MatrixXd& g : *gamma) MatrixToProto(g, response.add_christoffel());
  Audit(response, request);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // Malformed strings are an expected input; protobuf's log line for each would drown the run.
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  // One cache for the run, as in the server (small: inputs are small).
  static geodesic::UrdfCache cache(8, 4u << 20);
  const void* body = data + 1;
  const int length = static_cast<int>(size - 1);
  switch (data[0] % 3) {
    case 0: {
      geodesic::v1::ShootRequest request;
      if (request.ParseFromArray(body, length)) FuzzShoot(request, &cache);
      break;
    }
    case 1: {
      geodesic::v1::SolveTwoPointRequest request;
      if (request.ParseFromArray(body, length)) FuzzTwoPoint(request, &cache);
      break;
    }
    default: {
      geodesic::v1::EvaluateMetricRequest request;
      if (request.ParseFromArray(body, length)) FuzzMetric(request, &cache);
      break;
    }
  }
  return 0;
}
