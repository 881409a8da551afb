// SolveTwoPointBatch: items equal the same solves sent as single SolveTwoPoint calls, a bad item
// fails alone naming its field, the per-request caps refuse an oversize batch, and cancelling a
// batch stops its work.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "server_test_util.h"

namespace geodesic::server::testing {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::vector<std::vector<double>> RandomConfigurations(int count, int dof, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
  std::vector<std::vector<double>> out(static_cast<size_t>(count));
  for (auto& q : out) {
    for (int i = 0; i < dof; ++i) q.push_back(u(rng));
  }
  return out;
}

v1::SolveTwoPointBatchRequest Kinetic2RBatch(const std::vector<std::vector<double>>& configs) {
  v1::SolveTwoPointBatchRequest r;
  r.mutable_robot()->set_builtin_name("planar2r");
  r.mutable_metric()->set_kind(v1::METRIC_KIND_KINETIC);
  for (const auto& q : configs) {
    v1::Configuration* c = r.add_configurations();
    for (double x : q) c->add_q(x);
  }
  return r;
}

StreamResult<v1::SolveTwoPointBatchResponse> CallBatch(v1::GeodesicService::Stub* stub,
                                                       const v1::SolveTwoPointBatchRequest& request,
                                                       double deadline_s = 120) {
  return ReadStream<v1::SolveTwoPointBatchResponse>(deadline_s, [&](grpc::ClientContext* context) {
    return stub->SolveTwoPointBatch(context, request);
  });
}

// Items by index; checks that none comes twice, that progress only grows and that a summary is
// the last message.
std::map<long, v1::BatchItem> Items(const StreamResult<v1::SolveTwoPointBatchResponse>& result,
                                    v1::BatchSummary* summary = nullptr) {
  std::map<long, v1::BatchItem> items;
  long done = 0;
  for (size_t m = 0; m < result.messages.size(); ++m) {
    const v1::SolveTwoPointBatchResponse& message = result.messages[m];
    if (message.has_summary()) {
      EXPECT_EQ(m + 1, result.messages.size()) << "the summary must be the last message";
      if (summary != nullptr) *summary = message.summary();
      continue;
    }
    EXPECT_TRUE(message.has_items());
    EXPECT_GE(message.items().items_done(), done);
    done = message.items().items_done();
    for (const v1::BatchItem& item : message.items().items()) {
      EXPECT_TRUE(items.emplace(item.index(), item).second) << "item " << item.index() << " twice";
    }
    EXPECT_EQ(done, static_cast<long>(items.size()));
  }
  return items;
}

// The same problem as a batch item, as one SolveTwoPoint call.
v1::TwoPointSummary SingleSolve(v1::GeodesicService::Stub* stub, const std::vector<double>& q0,
                                const std::vector<double>& q1) {
  v1::SolveTwoPointRequest r;
  r.mutable_robot()->set_builtin_name("planar2r");
  r.mutable_metric()->set_kind(v1::METRIC_KIND_KINETIC);
  for (double x : q0) r.add_q0(x);
  for (double x : q1) r.add_q1(x);
  r.mutable_sampling()->set_count(2);
  const auto result = CallTwoPoint(stub, r);
  EXPECT_TRUE(result.status.ok()) << result.status.error_message();
  if (result.messages.empty() || !result.messages.back().has_summary()) {
    ADD_FAILURE() << "no summary";
    return {};
  }
  return result.messages.back().summary();
}

TEST(BatchRpc, DistanceMatrixEqualsSingleCalls) {
  TestServer ts;
  const auto configs = RandomConfigurations(6, 2, 5);
  const int n = static_cast<int>(configs.size());
  v1::SolveTwoPointBatchRequest request = Kinetic2RBatch(configs);
  request.set_batch_size(4);
  const auto result = CallBatch(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  v1::BatchSummary summary;
  const std::map<long, v1::BatchItem> items = Items(result, &summary);
  const long total = n * (n - 1) / 2;
  ASSERT_EQ(static_cast<long>(items.size()), total);
  EXPECT_EQ(summary.items_total(), total);
  EXPECT_EQ(summary.items_converged(), total);
  EXPECT_EQ(summary.items_failed(), 0);
  EXPECT_GE(summary.max_parallelism(), 1);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const long index = static_cast<long>(i) * n - i * (i + 1) / 2 + j - i - 1;
      SCOPED_TRACE("item " + std::to_string(index));
      ASSERT_EQ(items.count(index), 1u);
      const v1::BatchItem& item = items.at(index);
      EXPECT_EQ(item.i(), i);
      EXPECT_EQ(item.j(), j);
      EXPECT_FALSE(item.has_error());
      EXPECT_EQ(item.outcome(), v1::TWO_POINT_OUTCOME_CONVERGED);
      EXPECT_TRUE(item.polish_succeeded());
      EXPECT_EQ(item.samples_size(), 0) << "lengths only unless a sampling is asked for";
      EXPECT_EQ(item.search().mode(), v1::TWO_POINT_SEARCH_MULTI_START);
      ASSERT_GE(item.search().geodesics_size(), 1);
      EXPECT_EQ(item.search().geodesics(0).length(), item.length());
      // Bit for bit the single call's answer.
      const v1::TwoPointSummary single = SingleSolve(ts.stub.get(), configs[static_cast<size_t>(i)],
                                                     configs[static_cast<size_t>(j)]);
      EXPECT_EQ(item.length(), single.length());
      EXPECT_EQ(item.energy(), single.energy());
      ASSERT_EQ(item.v0_size(), single.v0_size());
      for (int k = 0; k < item.v0_size(); ++k) EXPECT_EQ(item.v0(k), single.v0(k));
      ASSERT_EQ(item.wrap_size(), single.wrap_size());
      for (int k = 0; k < item.wrap_size(); ++k) EXPECT_EQ(item.wrap(k), single.wrap(k));
      EXPECT_EQ(item.search().starts(), single.search().starts());
    }
  }
}

// The distance-matrix check at a test-suite size: 20 configurations, 190 items, each
// equal to its single call bit for bit, and the matrix symmetric (the reversed pairs, sent as
// explicit pairs, give the same lengths to 1e-10).
TEST(BatchRpc, TwentyConfigurationMatrixEqualsSinglesAndIsSymmetric) {
  TestServer ts;
  const auto configs = RandomConfigurations(20, 2, 2026);
  const int n = static_cast<int>(configs.size());
  const auto forward = CallBatch(ts.stub.get(), Kinetic2RBatch(configs));
  ASSERT_TRUE(forward.status.ok()) << forward.status.error_message();
  const auto items = Items(forward);
  ASSERT_EQ(static_cast<int>(items.size()), n * (n - 1) / 2);
  v1::SolveTwoPointBatchRequest reversed = Kinetic2RBatch(configs);
  for (const auto& [index, item] : items) {
    v1::ConfigurationPair* p = reversed.add_pairs();
    p->set_i(item.j());
    p->set_j(item.i());
  }
  const auto backward = CallBatch(ts.stub.get(), reversed);
  ASSERT_TRUE(backward.status.ok()) << backward.status.error_message();
  const auto back = Items(backward);
  ASSERT_EQ(back.size(), items.size());
  long k = 0;
  double worst = 0.0;
  for (const auto& [index, item] : items) {
    SCOPED_TRACE("item " + std::to_string(index));
    ASSERT_EQ(item.outcome(), v1::TWO_POINT_OUTCOME_CONVERGED);
    const v1::BatchItem& r = back.at(k++);
    ASSERT_EQ(r.outcome(), v1::TWO_POINT_OUTCOME_CONVERGED);
    worst = std::max(worst, std::abs(r.length() - item.length()) / item.length());
    EXPECT_NEAR(r.length(), item.length(), 1e-10 * item.length());
    const v1::TwoPointSummary single =
        SingleSolve(ts.stub.get(), configs[static_cast<size_t>(item.i())],
                    configs[static_cast<size_t>(item.j())]);
    EXPECT_EQ(item.length(), single.length());
  }
  std::printf("20-configuration matrix: worst relative asymmetry %.2g\n", worst);
}

TEST(BatchRpc, ExplicitPairsAreSymmetricAndMayBeSampled) {
  TestServer ts;
  const auto configs = RandomConfigurations(4, 2, 11);
  v1::SolveTwoPointBatchRequest request = Kinetic2RBatch(configs);
  for (const auto& [i, j] : std::vector<std::pair<int, int>>{{0, 1}, {1, 0}, {2, 3}, {3, 2}}) {
    v1::ConfigurationPair* p = request.add_pairs();
    p->set_i(i);
    p->set_j(j);
  }
  request.mutable_sampling()->set_count(11);
  const auto result = CallBatch(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const auto items = Items(result);
  ASSERT_EQ(items.size(), 4u);
  for (long k : {0L, 2L}) {
    EXPECT_NEAR(items.at(k).length(), items.at(k + 1).length(), 1e-10 * items.at(k).length());
  }
  for (const auto& [index, item] : items) {
    EXPECT_EQ(item.samples_size(), 11) << "item " << index;
    if (item.samples_size() == 0) continue;
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(item.samples(0).q(k),
                configs[static_cast<size_t>(item.i())][static_cast<size_t>(k)]);
    }
  }
}

TEST(BatchRpc, BadItemFailsAloneNamingItsField) {
  TestServer ts;
  auto configs = RandomConfigurations(4, 2, 3);
  configs[2][1] = std::numeric_limits<double>::quiet_NaN();
  configs[3].push_back(0.5);  // 3 entries on a 2-dof arm
  v1::SolveTwoPointBatchRequest request = Kinetic2RBatch(configs);
  for (const auto& [i, j] :
       std::vector<std::pair<int, int>>{{0, 1}, {0, 2}, {3, 1}, {0, 7}, {1, 0}}) {
    v1::ConfigurationPair* p = request.add_pairs();
    p->set_i(i);
    p->set_j(j);
  }
  const auto result = CallBatch(ts.stub.get(), request);
  ASSERT_TRUE(result.status.ok()) << "a bad item must not fail the batch: "
                                  << result.status.error_message();
  v1::BatchSummary summary;
  const auto items = Items(result, &summary);
  ASSERT_EQ(items.size(), 5u);
  EXPECT_EQ(summary.items_converged(), 2);
  EXPECT_EQ(summary.items_failed(), 3);
  for (long k : {0L, 4L}) {
    EXPECT_FALSE(items.at(k).has_error()) << items.at(k).error().message();
    EXPECT_EQ(items.at(k).outcome(), v1::TWO_POINT_OUTCOME_CONVERGED);
    EXPECT_TRUE(std::isfinite(items.at(k).length()));
  }
  const auto expect_error = [&](long k, const std::string& field) {
    SCOPED_TRACE("item " + std::to_string(k));
    const v1::BatchItem& item = items.at(k);
    ASSERT_TRUE(item.has_error());
    EXPECT_EQ(item.error().code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
    EXPECT_EQ(item.error().field(), field) << item.error().message();
    EXPECT_FALSE(item.error().message().empty());
    EXPECT_EQ(item.outcome(), v1::TWO_POINT_OUTCOME_UNSPECIFIED);
  };
  expect_error(1, "configurations[2].q[1]");
  expect_error(2, "configurations[3].q");
  expect_error(3, "pairs[3].j");

  // Nearest neighbours: the bad configurations' items fail on their fields, the rest are solved
  // among the good ones.
  request.clear_pairs();
  request.set_knn(1);
  const auto knn = CallBatch(ts.stub.get(), request);
  ASSERT_TRUE(knn.status.ok()) << knn.status.error_message();
  const auto near = Items(knn);
  ASSERT_EQ(near.size(), 4u);
  for (long k : {0L, 1L}) {
    EXPECT_FALSE(near.at(k).has_error()) << near.at(k).error().message();
    EXPECT_EQ(near.at(k).j(), 1 - k) << "the only other good configuration";
  }
  ASSERT_TRUE(near.at(2).has_error());
  EXPECT_EQ(near.at(2).error().field(), "configurations[2].q[1]");
  ASSERT_TRUE(near.at(3).has_error());
  EXPECT_EQ(near.at(3).error().field(), "configurations[3].q");
}

TEST(BatchRpc, OversizeBatchIsRefused) {
  ServiceLimits limits;
  limits.max_batch_items = 10;
  limits.max_batch_configurations = 8;
  TestServer ts(limits);
  const auto expect_refused = [&](const v1::SolveTwoPointBatchRequest& request,
                                  const std::string& field) {
    SCOPED_TRACE(field);
    const auto start = Clock::now();
    const auto result = CallBatch(ts.stub.get(), request);
    EXPECT_EQ(result.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << result.status.error_message();
    EXPECT_TRUE(result.messages.empty());
    EXPECT_LT(SecondsSince(start), 1.0 * kSlowdown) << "refused before any work";
    const auto violations = FieldViolations(result.status);
    ASSERT_EQ(violations.size(), 1u);
    EXPECT_EQ(violations[0].first, field);
  };
  // 6 configurations: 15 pairs > 10.
  expect_refused(Kinetic2RBatch(RandomConfigurations(6, 2, 1)), "item_count");
  // 9 configurations > 8 (even in chunks).
  v1::SolveTwoPointBatchRequest many = Kinetic2RBatch(RandomConfigurations(9, 2, 1));
  many.set_item_count(2);
  expect_refused(many, "configurations");
  // 11 explicit pairs > 10.
  v1::SolveTwoPointBatchRequest pairs = Kinetic2RBatch(RandomConfigurations(3, 2, 1));
  for (int k = 0; k < 11; ++k) {
    v1::ConfigurationPair* p = pairs.add_pairs();
    p->set_i(0);
    p->set_j(1);
  }
  expect_refused(pairs, "pairs");
  // A chunk within the cap of the same oversize list is served, indices those of the whole list.
  v1::SolveTwoPointBatchRequest chunk = Kinetic2RBatch(RandomConfigurations(6, 2, 1));
  chunk.set_first_item(12);
  chunk.set_item_count(10);  // clipped to the 3 items left
  const auto result = CallBatch(ts.stub.get(), chunk);
  ASSERT_TRUE(result.status.ok()) << result.status.error_message();
  const auto items = Items(result);
  ASSERT_EQ(items.size(), 3u);
  EXPECT_EQ(items.begin()->first, 12);
  EXPECT_EQ(items.at(14).i(), 4);
  EXPECT_EQ(items.at(14).j(), 5);
}

TEST(BatchRpc, CancelStopsTheBatch) {
  TestServer ts;
  // 1770 exhaustive searches: over a minute of work.
  v1::SolveTwoPointBatchRequest request = Kinetic2RBatch(RandomConfigurations(60, 2, 9));
  request.mutable_options()->set_search(v1::TWO_POINT_SEARCH_EXHAUSTIVE);
  request.set_batch_size(1);
  const long total = 60 * 59 / 2;
  GeodesicServiceImpl& service = ts.server->service();
  const long started_before = service.batch_items_started();

  grpc::ClientContext context;
  SetDeadline(&context, 120);
  auto reader = ts.stub->SolveTwoPointBatch(&context, request);
  v1::SolveTwoPointBatchResponse response;
  ASSERT_TRUE(reader->Read(&response)) << "no first item";
  ASSERT_TRUE(response.has_items());
  const auto start = Clock::now();
  context.TryCancel();
  while (reader->Read(&response)) {
  }
  const grpc::Status status = reader->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << status.error_message();
  // The server stops within about one item per worker (an exhaustive 2R search is ~50 ms).
  ASSERT_TRUE(WaitForInFlight(*ts.server, 0, 5.0)) << "the batch still holds its slot";
  EXPECT_LT(SecondsSince(start), 5.0 * kSlowdown);
  const long started = service.batch_items_started() - started_before;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(service.batch_items_started() - started_before, started)
      << "items still start after the cancel";
  EXPECT_LT(started, total / 4) << "the batch ran on after the cancel";
  std::printf("cancelled batch: %ld of %ld items started\n", started, total);
  // The server is free for the next request.
  const auto next = CallTwoPoint(ts.stub.get(), SmallTwoPoint(), 30);
  EXPECT_TRUE(next.status.ok()) << next.status.error_message();
}

}  // namespace
}  // namespace geodesic::server::testing
