// Slow and dead clients (issue 11): a client that does not read its stream must not hold a solve
// slot, output waiting on readers is bounded per stream and in total, a stream whose reader
// takes nothing for the write timeout ends with DEADLINE_EXCEEDED, one client address cannot
// take every slot, and a peer that stops answering pings is dropped.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "peer_limits.h"
#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

using Clock = std::chrono::steady_clock;

// The request: 2R kinetic over 3 s with 100 000 samples, an answer of about 9 MB.
v1::ShootRequest BigAnswerShoot() {
  v1::ShootRequest r = PaperShoot('b');
  r.set_t_final(3.0);
  r.mutable_sampling()->set_count(100'000);
  return r;
}

// A client on its own connection that starts a Shoot and reads nothing until told to.
struct NonReader {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::GeodesicService::Stub> stub;
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<v1::ShootResponse>> reader;

  NonReader(int port, const v1::ShootRequest& request) {
    grpc::ChannelArguments args;
    args.SetInt("grpc.use_local_subchannel_pool", 1);  // a connection of its own
    channel = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(port),
                                        grpc::InsecureChannelCredentials(), args);
    stub = v1::GeodesicService::NewStub(channel);
    SetDeadline(&context, 300);
    reader = stub->Shoot(&context, request);
  }
  // Reads the rest of the stream and returns its status.
  grpc::Status Drain() {
    v1::ShootResponse response;
    while (reader->Read(&response)) {
    }
    return reader->Finish();
  }
};

template <typename Predicate>
bool WaitFor(double timeout_s, Predicate done) {
  const auto end =
      Clock::now() + std::chrono::microseconds(static_cast<long>(timeout_s * kSlowdown * 1e6));
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

// Defect 1: four connections that never read their 9 MB answers held all four solve slots (the
// slot was held while the handler was blocked in Write), and every other client got
// RESOURCE_EXHAUSTED for as long as they stayed open. Now the slot is freed when the computation
// ends: the four streams stay open, writing, and the others are served.
TEST(SlowClients, NonReadingStreamsDoNotHoldSolveSlots) {
  ServiceLimits limits;
  limits.max_concurrent_solves = 4;
  limits.max_solves_per_peer = 8;  // every client here is 127.0.0.1: the global cap is under test
  TestServer ts(limits);
  std::vector<std::unique_ptr<NonReader>> stuck;
  for (int i = 0; i < 4; ++i) {
    stuck.push_back(std::make_unique<NonReader>(ts.server->port(), BigAnswerShoot()));
  }
  GeodesicServiceImpl& service = ts.server->service();
  ASSERT_TRUE(WaitFor(30, [&] { return service.streams_open() == 4; }))
      << service.streams_open() << " streams open";
  // Computation is ~0.1 s; what is left is writing to readers that do not read.
  EXPECT_TRUE(WaitFor(30, [&] { return service.solves_in_flight() == 0; }))
      << service.solves_in_flight() << " slots still held by streams blocked in Write";
  EXPECT_EQ(service.streams_open(), 4);

  const auto shoot = CallShoot(ts.stub.get(), PaperShoot('b'));
  EXPECT_EQ(shoot.status.error_code(), grpc::StatusCode::OK) << shoot.status.error_message();
  EXPECT_EQ(CollectSamples(shoot.messages).size(), 101u);
  const auto two_point = CallTwoPoint(ts.stub.get(), SmallTwoPoint());
  EXPECT_EQ(two_point.status.error_code(), grpc::StatusCode::OK)
      << two_point.status.error_message();

  // The stuck readers still get their whole answer once they read.
  const grpc::Status first = stuck[0]->Drain();
  EXPECT_EQ(first.error_code(), grpc::StatusCode::OK) << first.error_message();
  for (size_t i = 1; i < stuck.size(); ++i) stuck[i]->context.TryCancel();
  stuck.clear();
  EXPECT_TRUE(WaitFor(10, [&] { return service.streams_open() == 0; }));
  EXPECT_EQ(service.output_bytes_pending(), 0);
}

// A reader that takes nothing for the write timeout: the stream ends with DEADLINE_EXCEEDED
// "write deadline", its thread and its answer's bytes are freed.
TEST(SlowClients, WriteDeadlineEndsAStreamTheClientDoesNotRead) {
  ServiceLimits limits;
  limits.write_timeout_seconds = 1.0;
  TestServer ts(limits);
  GeodesicServiceImpl& service = ts.server->service();
  NonReader stuck(ts.server->port(), BigAnswerShoot());
  ASSERT_TRUE(WaitFor(30, [&] { return service.streams_open() == 1; }));
  const auto blocked = Clock::now();
  ASSERT_TRUE(WaitFor(30, [&] { return service.streams_open() == 0; }));
  const double held_s = std::chrono::duration<double>(Clock::now() - blocked).count();
  std::printf("stream closed %.2f s after it opened (write timeout 1 s)\n", held_s);
  EXPECT_GE(held_s, 0.9);
  EXPECT_EQ(service.write_deadlines_expired(), 1);
  EXPECT_EQ(service.output_bytes_pending(), 0);
  const grpc::Status status = stuck.Drain();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_NE(status.error_message().find("write deadline"), std::string::npos)
      << status.error_message();
}

// One client address gets at most max_solves_per_peer open streams; writing streams count.
TEST(SlowClients, PerPeerCapRefusesTheThirdStreamOfOneClient) {
  ServiceLimits limits;
  limits.max_concurrent_solves = 8;
  limits.max_solves_per_peer = 2;
  TestServer ts(limits);
  GeodesicServiceImpl& service = ts.server->service();
  NonReader a(ts.server->port(), BigAnswerShoot());
  NonReader b(ts.server->port(), BigAnswerShoot());
  ASSERT_TRUE(WaitFor(30, [&] { return service.streams_open() == 2; }));
  const auto third = CallShoot(ts.stub.get(), PaperShoot('b'));
  EXPECT_EQ(third.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(third.status.error_message().find("ipv4:127.0.0.1 already has 2 solve streams open"),
            std::string::npos)
      << third.status.error_message();
  // Cheap calls are not solves and are not capped.
  grpc::ClientContext context;
  v1::ListRobotsResponse robots;
  EXPECT_EQ(ts.stub->ListRobots(&context, v1::ListRobotsRequest(), &robots).error_code(),
            grpc::StatusCode::OK);
  a.context.TryCancel();
  ASSERT_TRUE(WaitFor(10, [&] { return service.streams_open() == 1; }));
  EXPECT_EQ(CallShoot(ts.stub.get(), PaperShoot('b')).status.error_code(), grpc::StatusCode::OK);
  b.context.TryCancel();
}

TEST(PeerLimits, AddressDropsThePortAndCountsPerAddress) {
  EXPECT_EQ(PeerAddress("ipv4:127.0.0.1:54321"), "ipv4:127.0.0.1");
  EXPECT_EQ(PeerAddress("ipv6:[::1]:5"), "ipv6:[::1]");
  EXPECT_EQ(PeerAddress("ipv6:%5B::1%5D:50051"), "ipv6:%5B::1%5D");
  EXPECT_EQ(PeerAddress("unix:/tmp/s"), "unix:/tmp/s");
  PeerLimits limits(1);
  PeerLimits::Slot a(&limits, "ipv4:10.0.0.1");
  PeerLimits::Slot b(&limits, "ipv4:10.0.0.1");
  PeerLimits::Slot c(&limits, "ipv4:10.0.0.2");
  EXPECT_TRUE(a.acquired());
  EXPECT_FALSE(b.acquired());
  EXPECT_TRUE(c.acquired());
  EXPECT_EQ(limits.InFlight("ipv4:10.0.0.1"), 1);
}

// The server-wide budget of answer bytes: streams that wait on their readers hold their share;
// one more gets RESOURCE_EXHAUSTED, and an answer larger than the per-stream cap is refused up
// front with INVALID_ARGUMENT on sampling.
TEST(SlowClients, OutputBudgetBoundsWhatWaitsOnReaders) {
  ServiceLimits limits;
  limits.max_concurrent_solves = 8;
  limits.max_solves_per_peer = 8;
  limits.max_stream_output_bytes = 16L << 20;
  limits.max_pending_output_bytes = 28L << 20;  // two 12.8 MB answers (q, qd, qdd per sample)
  TestServer ts(limits);
  GeodesicServiceImpl& service = ts.server->service();
  NonReader a(ts.server->port(), BigAnswerShoot());
  NonReader b(ts.server->port(), BigAnswerShoot());
  ASSERT_TRUE(WaitFor(30, [&] { return service.streams_open() == 2; }));
  EXPECT_GT(service.output_bytes_pending(), 24L << 20);
  const auto third = CallShoot(ts.stub.get(), BigAnswerShoot());
  EXPECT_EQ(third.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(third.status.error_message().find("answer buffers"), std::string::npos)
      << third.status.error_message();
  // Small answers still fit.
  EXPECT_EQ(CallShoot(ts.stub.get(), PaperShoot('b')).status.error_code(), grpc::StatusCode::OK);

  v1::ShootRequest huge = BigAnswerShoot();
  huge.mutable_robot()->clear_builtin_name();
  for (int i = 0; i < 8; ++i) {
    huge.mutable_robot()->mutable_planar()->add_link_lengths(0.2);
    huge.mutable_robot()->mutable_planar()->add_tip_masses(1.0);
  }
  huge.clear_q0();
  huge.clear_qd0();
  for (int i = 0; i < 8; ++i) {
    huge.add_q0(0.3);
    huge.add_qd0(0.1);
  }
  const auto refused = CallShoot(ts.stub.get(), huge);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  const auto violations = FieldViolations(refused.status);
  ASSERT_EQ(violations.size(), 1u) << refused.status.error_message();
  EXPECT_EQ(violations[0].first, "sampling");
  a.context.TryCancel();
  b.context.TryCancel();
  EXPECT_TRUE(WaitFor(10, [&] { return service.output_bytes_pending() == 0; }));
}

// Keepalive: a peer that opens a connection and then answers nothing (a dead host, a frozen
// client) is dropped within keepalive time + timeout. Before, gRPC's default waited 2 hours.
TEST(SlowClients, DeadPeerIsDroppedByKeepalive) {
  ServerOptions options;
  options.listen_address = "127.0.0.1:0";
  options.keepalive_time_ms = 1000;
  options.keepalive_timeout_ms = 1000;
  auto server = GeodesicServer::Start(options);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>((*server)->port()));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  // The HTTP/2 client preface and an empty SETTINGS frame; then silence: no SETTINGS ack, no
  // ping ack.
  const std::string preface = std::string("PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n") +
                              std::string("\x00\x00\x00\x04\x00\x00\x00\x00\x00", 9);
  ASSERT_EQ(write(fd, preface.data(), preface.size()), static_cast<ssize_t>(preface.size()));
  const auto start = Clock::now();
  bool closed = false;
  char buffer[4096];
  while (!closed &&
         Clock::now() - start < std::chrono::seconds(static_cast<long>(20 * kSlowdown))) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 100) > 0) closed = read(fd, buffer, sizeof(buffer)) <= 0;
  }
  const double s = std::chrono::duration<double>(Clock::now() - start).count();
  close(fd);
  std::printf("silent peer dropped after %.2f s (keepalive 1 s + timeout 1 s)\n", s);
  EXPECT_TRUE(closed);
  EXPECT_GE(s, 1.5);
}

}  // namespace
}  // namespace geodesic::server::testing
