#pragma once
// Shared helpers of the server tests: an in-process server on a free loopback port, stream
// collection, rich-status decoding, the paper's requests, and raw calls to the health and
// reflection services (their C++ stubs are not installed on Debian, and compiling
// reflection.proto next to grpc++_reflection aborts at start, so requests are hand-encoded).

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <google/protobuf/unknown_field_set.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/impl/codegen/client_unary_call.h>
#include <grpcpp/impl/codegen/sync_stream.h>
#include <gtest/gtest.h>

#include "geodesic/v1/geodesic.grpc.pb.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "server.h"

namespace geodesic::server::testing {

namespace v1 = ::geodesic::v1;

/// A server on 127.0.0.1:<free port> and a stub connected to it over TCP.
struct TestServer {
  std::unique_ptr<GeodesicServer> server;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::GeodesicService::Stub> stub;

  explicit TestServer(ServiceLimits limits = {}, int threads = 16) {
    ServerOptions options;
    options.listen_address = "127.0.0.1:0";
    options.threads = threads;
    options.limits = limits;
    auto started = GeodesicServer::Start(options);
    if (!started.ok()) {
      ADD_FAILURE() << started.status().ToString();
      return;
    }
    server = std::move(*started);
    channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()),
                                  grpc::InsecureChannelCredentials());
    stub = v1::GeodesicService::NewStub(channel);
  }
};

template <typename Response>
struct StreamResult {
  grpc::Status status;
  std::vector<Response> messages;
};

inline void SetDeadline(grpc::ClientContext* context, double seconds) {
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::microseconds(static_cast<long>(seconds * 1e6)));
}

/// Reads a whole server stream started by `start(&context)`, under a deadline.
template <typename Response, typename Start>
StreamResult<Response> ReadStream(double deadline_s, Start start) {
  grpc::ClientContext context;
  SetDeadline(&context, deadline_s);
  StreamResult<Response> out;
  auto reader = start(&context);
  Response response;
  while (reader->Read(&response)) out.messages.push_back(response);
  out.status = reader->Finish();
  return out;
}

inline StreamResult<v1::ShootResponse> CallShoot(v1::GeodesicService::Stub* stub,
                                                 const v1::ShootRequest& request,
                                                 double deadline_s = 60) {
  return ReadStream<v1::ShootResponse>(
      deadline_s, [&](grpc::ClientContext* context) { return stub->Shoot(context, request); });
}

inline StreamResult<v1::SolveTwoPointResponse> CallTwoPoint(v1::GeodesicService::Stub* stub,
                                                            const v1::SolveTwoPointRequest& request,
                                                            double deadline_s = 60) {
  return ReadStream<v1::SolveTwoPointResponse>(deadline_s, [&](grpc::ClientContext* context) {
    return stub->SolveTwoPoint(context, request);
  });
}

/// The samples of a stream in order, checking that batches are contiguous.
template <typename Response>
std::vector<v1::Sample> CollectSamples(const std::vector<Response>& messages) {
  std::vector<v1::Sample> samples;
  for (const Response& m : messages) {
    if (!m.has_samples()) continue;
    EXPECT_EQ(m.samples().first_index(), static_cast<int>(samples.size()));
    for (const v1::Sample& s : m.samples().samples()) samples.push_back(s);
  }
  return samples;
}

/// (field, description) pairs of the google.rpc.BadRequest in a status' details.
inline std::vector<std::pair<std::string, std::string>> FieldViolations(const grpc::Status& s) {
  std::vector<std::pair<std::string, std::string>> out;
  google::rpc::Status rich;
  if (s.error_details().empty() || !rich.ParseFromString(s.error_details())) return out;
  EXPECT_EQ(rich.code(), static_cast<int>(s.error_code()));
  for (const auto& any : rich.details()) {
    google::rpc::BadRequest bad_request;
    if (!any.UnpackTo(&bad_request)) continue;
    for (const auto& v : bad_request.field_violations())
      out.emplace_back(v.field(), v.description());
  }
  return out;
}

// The paper's cases (brief: planar arm, unit lengths and tip masses).
inline v1::ShootRequest PaperShoot(char which) {
  v1::ShootRequest r;
  using std::numbers::pi;
  if (which == 'c') {
    r.mutable_robot()->set_builtin_name("planar3r");
    r.mutable_metric()->set_kind(v1::METRIC_KIND_COMBINED);
    r.mutable_metric()->set_c(1.0);
    r.mutable_metric()->set_d(1.0);
    for (int i = 0; i < 3; ++i) {
      r.add_q0(0.0);
      r.add_qd0(1.0);
    }
  } else {
    r.mutable_robot()->set_builtin_name("planar2r");
    r.mutable_metric()->set_kind(which == 'a' ? v1::METRIC_KIND_ARC_LENGTH
                                              : v1::METRIC_KIND_KINETIC);
    r.add_q0(pi / 6);
    r.add_q0(2 * pi / 3);
    r.add_qd0(1.0);
    r.add_qd0(1.0);
  }
  r.set_t_final(1.0);
  r.mutable_sampling()->set_count(101);
  return r;
}

/// A small 2R two-point request (the benchmark's size, N = 32).
inline v1::SolveTwoPointRequest SmallTwoPoint(v1::MetricKind kind = v1::METRIC_KIND_KINETIC,
                                              int nodes = 32) {
  v1::SolveTwoPointRequest r;
  using std::numbers::pi;
  r.mutable_robot()->set_builtin_name("planar2r");
  r.mutable_metric()->set_kind(kind);
  r.add_q0(pi / 6);
  r.add_q0(2 * pi / 3);
  r.add_q1(pi / 2);
  r.add_q1(pi / 4);
  r.set_nodes(nodes);
  r.mutable_sampling()->set_count(51);
  return r;
}

/// A Shoot that runs until stopped: 2R kinetic (definite everywhere) over a huge span.
inline v1::ShootRequest EndlessShoot() {
  v1::ShootRequest r = PaperShoot('b');
  r.set_t_final(1e6);  // ~45 steps per second of motion: minutes of work
  r.set_max_steps(std::int64_t{1} << 60);
  r.mutable_sampling()->set_count(2);
  return r;
}

/// A sanitizer build: timing and memory bounds of the uninstrumented server do not apply.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

/// Time allowances are this many times longer under ThreadSanitizer (5-15x slower code).
#if defined(__SANITIZE_THREAD__)
inline constexpr double kSlowdown = 10.0;
#else
inline constexpr double kSlowdown = 1.0;
#endif

/// Waits up to `timeout_s` for the server's in-flight solve count to reach `n`.
inline bool WaitForInFlight(const GeodesicServer& server, int n, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::microseconds(static_cast<long>(timeout_s * kSlowdown * 1e6));
  while (std::chrono::steady_clock::now() < end) {
    if (const_cast<GeodesicServer&>(server).service().solves_in_flight() == n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

// ---- raw protobuf wire helpers for the health and reflection services ----

inline std::string EncodeStringField(int field, const std::string& value) {
  std::string out;
  google::protobuf::UnknownFieldSet set;
  set.AddLengthDelimited(field, value);
  set.SerializeToString(&out);
  return out;
}

inline grpc::ByteBuffer ToByteBuffer(const std::string& bytes) {
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

inline std::string FromByteBuffer(const grpc::ByteBuffer& buffer) {
  std::vector<grpc::Slice> slices;
  std::string out;
  if (!buffer.Dump(&slices).ok()) return out;
  for (const grpc::Slice& s : slices)
    out.append(reinterpret_cast<const char*>(s.begin()), s.size());
  return out;
}

/// grpc.health.v1.Health/Check; returns the status enum (1 SERVING, 2 NOT_SERVING) or -1.
inline int HealthCheck(grpc::Channel* channel, const std::string& service, grpc::Status* status) {
  grpc::ClientContext context;
  SetDeadline(&context, 5);
  grpc::ByteBuffer response;
  const grpc::internal::RpcMethod method("/grpc.health.v1.Health/Check",
                                         grpc::internal::RpcMethod::NORMAL_RPC);
  *status = grpc::internal::BlockingUnaryCall<grpc::ByteBuffer, grpc::ByteBuffer>(
      channel, method, &context, ToByteBuffer(EncodeStringField(1, service)), &response);
  if (!status->ok()) return -1;
  google::protobuf::UnknownFieldSet fields;
  if (!fields.ParseFromString(FromByteBuffer(response))) return -1;
  for (int i = 0; i < fields.field_count(); ++i) {
    if (fields.field(i).number() == 1) return static_cast<int>(fields.field(i).varint());
  }
  return 0;  // proto3 default: UNKNOWN
}

/// One request/response exchange on grpc.reflection.v1alpha.ServerReflection/
/// ServerReflectionInfo. `request` is the encoded ServerReflectionRequest.
inline std::string ReflectionExchange(grpc::Channel* channel, const std::string& request,
                                      grpc::Status* status) {
  grpc::ClientContext context;
  SetDeadline(&context, 5);
  const grpc::internal::RpcMethod method(
      "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
      grpc::internal::RpcMethod::BIDI_STREAMING);
  std::unique_ptr<grpc::ClientReaderWriter<grpc::ByteBuffer, grpc::ByteBuffer>> stream(
      grpc::internal::ClientReaderWriterFactory<grpc::ByteBuffer, grpc::ByteBuffer>::Create(
          channel, method, &context));
  std::string out;
  if (stream->Write(ToByteBuffer(request))) {
    grpc::ByteBuffer response;
    if (stream->Read(&response)) out = FromByteBuffer(response);
  }
  stream->WritesDone();
  *status = stream->Finish();
  return out;
}

/// The length-delimited payloads of field `number` in an encoded message.
inline std::vector<std::string> SubMessages(const std::string& bytes, int number) {
  std::vector<std::string> out;
  google::protobuf::UnknownFieldSet fields;
  if (!fields.ParseFromString(bytes)) return out;
  for (int i = 0; i < fields.field_count(); ++i) {
    const auto& f = fields.field(i);
    if (f.number() == number && f.type() == google::protobuf::UnknownField::TYPE_LENGTH_DELIMITED) {
      out.push_back(f.length_delimited());
    }
  }
  return out;
}

}  // namespace geodesic::server::testing
