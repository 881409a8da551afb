// Operation: deadlines and cancellation stop a running solve and free its slot, the concurrency
// cap answers RESOURCE_EXHAUSTED, health and reflection serve generic tools, shutdown drains.

#include <chrono>
#include <future>
#include <thread>

#include <google/protobuf/descriptor.pb.h>
#include <gtest/gtest.h>

#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A request after a stopped one must succeed promptly: the worker and slot are free (and, for
// a two-point follow-up, core's Ipopt lock too).
void ExpectServerFree(TestServer& ts, bool two_point = true) {
  // Up to one iteration of the stopped solve may still run: ~1 s for the largest ones here on an
  // idle machine, 3–4 s under TSan or a loaded machine.
  ASSERT_TRUE(WaitForInFlight(*ts.server, 0, 10.0)) << "the stopped solve still holds its slot";
  const auto start = Clock::now();
  const grpc::Status status = two_point ? CallTwoPoint(ts.stub.get(), SmallTwoPoint(), 60).status
                                        : CallShoot(ts.stub.get(), PaperShoot('a'), 60).status;
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_LT(SecondsSince(start), 5.0 * kSlowdown);
}

TEST(Deadline, StopsAnEndlessShoot) {
  ServiceLimits limits;
  limits.max_concurrent_solves = 1;
  TestServer ts(limits);
  const auto start = Clock::now();
  const auto result = CallShoot(ts.stub.get(), EndlessShoot(), /*deadline_s=*/0.3);
  const double elapsed = SecondsSince(start);
  EXPECT_EQ(result.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED)
      << result.status.error_message();
  EXPECT_TRUE(result.messages.empty());
  EXPECT_LT(elapsed, 2.0 * kSlowdown);
  ExpectServerFree(ts);
}

TEST(Deadline, ServerSolveCapStopsAnEndlessShoot) {
  ServiceLimits limits;
  limits.max_solve_seconds = 0.2;
  TestServer ts(limits);
  const auto result = CallShoot(ts.stub.get(), EndlessShoot(), /*deadline_s=*/30);
  EXPECT_EQ(result.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_NE(result.status.error_message().find("server's limit"), std::string::npos)
      << result.status.error_message();
  ExpectServerFree(ts, /*two_point=*/false);  // a shoot fits in the 0.2 s cap even under TSan
}

TEST(Cancel, StopsAnEndlessShoot) {
  ServiceLimits limits;
  limits.max_concurrent_solves = 1;
  TestServer ts(limits);
  grpc::ClientContext context;
  SetDeadline(&context, 60);
  auto reader = ts.stub->Shoot(&context, EndlessShoot());
  ASSERT_TRUE(WaitForInFlight(*ts.server, 1, 5.0));
  const auto start = Clock::now();
  context.TryCancel();
  v1::ShootResponse response;
  while (reader->Read(&response)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  ASSERT_TRUE(WaitForInFlight(*ts.server, 0, 2.0));
  EXPECT_LT(SecondsSince(start), 1.0 * kSlowdown) << "the solve did not notice the cancellation";
  ExpectServerFree(ts);
}

// A two-point solve large enough to run for seconds, stopped by the deadline within one
// iteration, through each back end.
void ExpectDeadlineStopsTwoPoint(v1::SolverMethod method, int nodes) {
  ServiceLimits limits;
  limits.max_nodes = nodes;
  TestServer ts(limits);
  v1::SolveTwoPointRequest request = SmallTwoPoint(v1::METRIC_KIND_KINETIC, nodes);
  request.mutable_robot()->set_builtin_name("planar3r");
  request.clear_q0();
  request.clear_q1();
  for (double q : {0.1, 0.2, 0.3}) request.add_q0(q);
  for (double q : {2.9, -2.5, 2.0}) request.add_q1(q);
  request.mutable_options()->set_tolerance(1e-14);
  request.mutable_options()->set_method(method);
  // One descent at the full N: a multi-start search solves its starts at a small N and verifies
  // them by shooting, which takes milliseconds here.
  request.mutable_options()->set_search(v1::TWO_POINT_SEARCH_LOCAL);
  request.set_report_progress(true);
  const auto start = Clock::now();
  const auto result = CallTwoPoint(ts.stub.get(), request, /*deadline_s=*/0.5);
  EXPECT_EQ(result.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED)
      << result.status.error_message();
  for (const auto& m : result.messages) EXPECT_TRUE(m.has_progress());
  EXPECT_LT(SecondsSince(start), 3.0 * kSlowdown);
  ExpectServerFree(ts);
}

// Newton at N = 100000: ~0.15 s per iteration and ~1.5 s in all on an idle core.
TEST(Deadline, StopsALongNewtonSolve) {
  ExpectDeadlineStopsTwoPoint(v1::SOLVER_METHOD_AUTO, 100'000);
}

// Ipopt at N = 20000: ~0.7 s to the end of its first iteration (MUMPS analysis and
// factorization) and ~1.5 s in all on an idle core. The deadline falls inside the first
// iteration, which ends well within ExpectServerFree's wait even on a loaded machine.
TEST(Deadline, StopsALongIpoptSolve) {
  ExpectDeadlineStopsTwoPoint(v1::SOLVER_METHOD_IPOPT, 20'000);
}

TEST(ConcurrencyCap, RejectsBeyondTheCapAndRecovers) {
  ServiceLimits limits;
  limits.max_concurrent_solves = 1;
  TestServer ts(limits);
  grpc::ClientContext context;
  SetDeadline(&context, 60);
  auto reader = ts.stub->Shoot(&context, EndlessShoot());
  ASSERT_TRUE(WaitForInFlight(*ts.server, 1, 5.0));

  const auto start = Clock::now();
  const auto rejected = CallTwoPoint(ts.stub.get(), SmallTwoPoint(), 10);
  EXPECT_EQ(rejected.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << rejected.status.error_message();
  EXPECT_LT(SecondsSince(start), 1.0 * kSlowdown) << "must answer at once, not queue";
  const auto rejected_shoot = CallShoot(ts.stub.get(), PaperShoot('a'), 10);
  EXPECT_EQ(rejected_shoot.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);

  // Cheap unary RPCs hold no solve slot.
  grpc::ClientContext list_context;
  v1::ListRobotsResponse robots;
  EXPECT_TRUE(ts.stub->ListRobots(&list_context, v1::ListRobotsRequest(), &robots).ok());

  // Bad input is still INVALID_ARGUMENT at the cap: validation comes first.
  v1::ShootRequest bad = PaperShoot('a');
  bad.set_q0(0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(CallShoot(ts.stub.get(), bad).status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  context.TryCancel();
  v1::ShootResponse response;
  while (reader->Read(&response)) {
  }
  reader->Finish();
  ExpectServerFree(ts);
}

TEST(Health, ServingThenNotServingOnShutdown) {
  TestServer ts;
  grpc::Status status;
  EXPECT_EQ(HealthCheck(ts.channel.get(), "", &status), 1) << status.error_message();
  EXPECT_EQ(HealthCheck(ts.channel.get(), kServiceName, &status), 1) << status.error_message();
  EXPECT_EQ(HealthCheck(ts.channel.get(), "no.such.Service", &status), -1);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);

  // During the drain, health says NOT_SERVING while an in-flight call finishes.
  grpc::ClientContext context;
  SetDeadline(&context, 60);
  auto reader = ts.stub->Shoot(&context, EndlessShoot());
  ASSERT_TRUE(WaitForInFlight(*ts.server, 1, 5.0));
  auto shutdown =
      std::async(std::launch::async, [&] { ts.server->Shutdown(std::chrono::milliseconds(500)); });
  // The in-flight call keeps the server up for the grace period; the health service's state is
  // flipped first. New calls on an existing channel see NOT_SERVING or UNAVAILABLE.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const int during = HealthCheck(ts.channel.get(), "", &status);
  EXPECT_TRUE(during == 2 || status.error_code() == grpc::StatusCode::UNAVAILABLE)
      << during << " " << status.error_message();
  shutdown.get();
  v1::ShootResponse response;
  while (reader->Read(&response)) {
  }
  // Cancelled by the shutdown after the grace period.
  EXPECT_FALSE(reader->Finish().ok());
  EXPECT_EQ(ts.server->service().solves_in_flight(), 0);
}

TEST(Reflection, ListsTheServiceAndServesItsDescriptor) {
  TestServer ts;
  grpc::Status status;
  // ServerReflectionRequest.list_services = 7; response.list_services_response = 6,
  // ListServiceResponse.service = 1, ServiceResponse.name = 1.
  const std::string list = ReflectionExchange(ts.channel.get(), EncodeStringField(7, ""), &status);
  ASSERT_TRUE(status.ok()) << status.error_message();
  std::vector<std::string> names;
  for (const auto& response : SubMessages(list, 6)) {
    for (const auto& service : SubMessages(response, 1)) {
      for (const auto& name : SubMessages(service, 1)) names.push_back(name);
    }
  }
  EXPECT_NE(std::find(names.begin(), names.end(), kServiceName), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "grpc.health.v1.Health"), names.end());

  // file_containing_symbol = 4; response.file_descriptor_response = 4,
  // FileDescriptorResponse.file_descriptor_proto = 1 (serialized FileDescriptorProto).
  const std::string file =
      ReflectionExchange(ts.channel.get(), EncodeStringField(4, kServiceName), &status);
  ASSERT_TRUE(status.ok()) << status.error_message();
  bool found = false;
  for (const auto& response : SubMessages(file, 4)) {
    for (const auto& bytes : SubMessages(response, 1)) {
      google::protobuf::FileDescriptorProto descriptor;
      ASSERT_TRUE(descriptor.ParseFromString(bytes));
      if (descriptor.package() != "geodesic.v1" || descriptor.service_size() == 0) continue;
      found = true;
      std::vector<std::string> methods;
      for (const auto& m : descriptor.service(0).method()) methods.push_back(m.name());
      EXPECT_EQ(methods, (std::vector<std::string>{"Shoot", "SolveTwoPoint", "SolveTwoPointBatch",
                                                   "EvaluateMetric", "ListRobots"}));
    }
  }
  EXPECT_TRUE(found);
}

TEST(Limits, OversizedRequestIsResourceExhausted) {
  TestServer ts;  // 4 MiB default cap
  v1::SolveTwoPointRequest request = SmallTwoPoint();
  for (int i = 0; i < 600'000; ++i) request.add_q0(0.0);  // ~4.8 MB of doubles
  const auto result = CallTwoPoint(ts.stub.get(), request);
  EXPECT_EQ(result.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << result.status.error_message();
}

TEST(ServerOptions, InvalidOptionsAreRejected) {
  ServerOptions options;
  options.listen_address = "127.0.0.1:0";
  options.threads = 1;
  auto server = GeodesicServer::Start(options);
  ASSERT_FALSE(server.ok());
  EXPECT_EQ(server.status().field(), "threads");
  options.threads = 4;
  options.limits.max_nodes = 1'000'000;
  server = GeodesicServer::Start(options);
  ASSERT_FALSE(server.ok());
  EXPECT_EQ(server.status().field(), "max_nodes");
}

TEST(ServerOptions, PortInUseIsAnError) {
  TestServer ts;
  ServerOptions options;
  options.listen_address = "127.0.0.1:" + std::to_string(ts.server->port());
  auto second = GeodesicServer::Start(options);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().field(), "listen");
}

}  // namespace
}  // namespace geodesic::server::testing
