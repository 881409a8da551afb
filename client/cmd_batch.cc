// `geodesic batch`: many two-point geodesics in one SolveTwoPointBatch call (pairs of a
// configuration list, all pairs of it, or each configuration to its k nearest).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.h"
#include "geodesic/v1/geodesic.grpc.pb.h"
#include "output_format.h"
#include "proto_output.h"
#include "rpc_error.h"
#include "vector_parse.h"

namespace geodesic::cli {
namespace {

namespace v1 = geodesic::v1;

struct BatchFlags {
  ConnectionOptions connection;
  ModelOptions model;
  std::string configs, pairs;
  int knn = 0;
  int nodes = 64;
  std::string search = "multi_start";
  long first_item = 0, item_count = 0;
  int chunks = 1;
  bool print_request = false;
};

// The data lines of a CSV file: blank lines and lines starting with '#' are skipped, and so is
// a first line that does not start with a number (a header).
bool ReadCsvLines(const std::string& path, const std::string& flag,
                  std::vector<std::pair<int, std::string>>* lines, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = flag + ": cannot read '" + path + "'";
    return false;
  }
  std::string line;
  int number = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    const char c = line[start];
    const bool numeric = (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'p';
    if (first && !numeric) {
      first = false;
      continue;
    }
    first = false;
    lines->push_back({number, line});
  }
  return true;
}

bool BuildRequest(const BatchFlags& f, v1::SolveTwoPointBatchRequest* request, std::string* error) {
  if (!BuildRobotAndMetric(f.model, request->mutable_robot(), request->mutable_metric(), error)) {
    return false;
  }
  std::vector<std::pair<int, std::string>> lines;
  if (!ReadCsvLines(f.configs, "--configs", &lines, error)) return false;
  for (const auto& [number, text] : lines) {
    const std::string where = "--configs line " + std::to_string(number);
    const auto q = ParseVector(text, where, f.model.degrees, error);
    if (!q) return false;
    v1::Configuration* c = request->add_configurations();
    for (double v : *q) c->add_q(v);
  }
  if (!f.pairs.empty()) {
    if (f.knn != 0) {
      *error = "--pairs and --knn cannot be combined";
      return false;
    }
    lines.clear();
    if (!ReadCsvLines(f.pairs, "--pairs", &lines, error)) return false;
    for (const auto& [number, text] : lines) {
      const std::string where = "--pairs line " + std::to_string(number);
      const auto ij = ParseVectorOfSize(text, where, false, 2, error);
      if (!ij) return false;
      if ((*ij)[0] != static_cast<int>((*ij)[0]) || (*ij)[1] != static_cast<int>((*ij)[1])) {
        *error = where + ": expected two integer indices i,j";
        return false;
      }
      v1::ConfigurationPair* p = request->add_pairs();
      p->set_i(static_cast<int>((*ij)[0]));
      p->set_j(static_cast<int>((*ij)[1]));
    }
  }
  request->set_knn(f.knn);
  request->set_nodes(f.nodes);
  request->set_first_item(f.first_item);
  request->set_item_count(f.item_count);
  v1::TwoPointSolverOptions* options = request->mutable_options();
  if (f.search == "local") options->set_search(v1::TWO_POINT_SEARCH_LOCAL);
  if (f.search == "multi_start") options->set_search(v1::TWO_POINT_SEARCH_MULTI_START);
  if (f.search == "exhaustive") options->set_search(v1::TWO_POINT_SEARCH_EXHAUSTIVE);
  return true;
}

const char* OutcomeName(v1::TwoPointOutcome o) {
  return v1::TwoPointOutcome_Name(o).c_str() + 18;  // strip "TWO_POINT_OUTCOME_"
}

std::string Csv(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void WriteItem(const v1::BatchItem& item, OutputFormat format, std::ostream& out) {
  std::string wrap;
  for (int k = 0; k < item.wrap_size(); ++k) wrap += (k ? " " : "") + std::to_string(item.wrap(k));
  if (format == OutputFormat::kCsv) {
    out << item.index() << ',' << item.i() << ',' << item.j() << ',';
    if (item.has_error()) {
      out << "ERROR,,,," << GrpcCodeName(static_cast<grpc::StatusCode>(item.error().code())) << ','
          << Csv(item.error().field()) << ',' << Csv(item.error().message()) << '\n';
    } else {
      out << OutcomeName(item.outcome()) << ',' << FormatNumber(item.length(), 17) << ','
          << FormatNumber(item.energy(), 17) << ',' << wrap << ",,,\n";
    }
    return;
  }
  out << "item " << item.index();
  if (!item.has_error()) out << " (" << item.i() << " -> " << item.j() << ")";
  out << ": ";
  if (item.has_error()) {
    out << "error " << GrpcCodeName(static_cast<grpc::StatusCode>(item.error().code())) << " "
        << item.error().field() << ": " << item.error().message() << '\n';
  } else {
    out << OutcomeName(item.outcome()) << " length " << FormatNumber(item.length(), 12)
        << (wrap.empty() ? "" : " wrap (" + wrap + ")") << '\n';
  }
}

// Items in the whole list of `request` (as the server counts them).
long TotalItems(const v1::SolveTwoPointBatchRequest& request) {
  const long n = request.configurations_size();
  if (request.pairs_size() > 0) return request.pairs_size();
  if (request.knn() > 0) return n * request.knn();
  return n * (n - 1) / 2;
}

// One chunk's call: its items are written under `out_mutex` as they arrive.
struct ChunkResult {
  grpc::Status status;
  bool have_summary = false;
  v1::BatchSummary summary;
  std::string peer;
  long bad_items = 0;
};

ChunkResult RunChunk(const BatchFlags& f, const v1::SolveTwoPointBatchRequest& request,
                     v1::GeodesicService::Stub& stub, std::mutex* out_mutex) {
  ChunkResult result;
  grpc::ClientContext context;
  PrepareContext(f.connection, &context);
  auto reader = stub.SolveTwoPointBatch(&context, request);
  const OutputFormat format = f.connection.format;
  std::ostream& out = std::cout;
  v1::SolveTwoPointBatchResponse response;
  while (reader->Read(&response)) {
    std::lock_guard<std::mutex> lock(*out_mutex);
    if (format == OutputFormat::kJson) out << ToJsonLine(response) << '\n';
    if (response.has_summary()) {
      result.have_summary = true;
      result.summary = response.summary();
      continue;
    }
    for (const v1::BatchItem& item : response.items().items()) {
      if (item.has_error() || item.outcome() != v1::TWO_POINT_OUTCOME_CONVERGED) {
        ++result.bad_items;
      }
      if (format != OutputFormat::kJson) WriteItem(item, format, out);
    }
  }
  result.status = reader->Finish();
  result.peer = context.peer();
  return result;
}

int RunBatch(const BatchFlags& f) {
  v1::SolveTwoPointBatchRequest request;
  std::string error;
  if (!BuildRequest(f, &request, &error)) {
    std::cerr << "error: " << error << "\nRun with --help for usage.\n";
    return kExitUsage;
  }
  // --chunks: the item range split into contiguous chunks, sent at once over the channel (with
  // several servers its round-robin policy spreads them); indices stay those of the whole list.
  const long first = f.first_item;
  const long total = TotalItems(request);
  const long end = f.item_count > 0 ? std::min(total, first + f.item_count) : total;
  std::vector<v1::SolveTwoPointBatchRequest> chunks;
  const long span = std::max(0L, end - first);
  const long count = std::max(1L, std::min<long>(f.chunks, span));
  for (long c = 0; c < count; ++c) {
    v1::SolveTwoPointBatchRequest chunk = request;
    const long from = first + span * c / count, to = first + span * (c + 1) / count;
    if (count > 1 && to == from) continue;
    chunk.set_first_item(from);
    chunk.set_item_count(count > 1 ? to - from : f.item_count);
    chunks.push_back(std::move(chunk));
  }
  if (f.print_request) {
    for (const auto& chunk : chunks) std::cout << ToJsonLine(chunk) << '\n';
    return kExitOk;
  }
  int exit_code = kExitOk;
  std::shared_ptr<grpc::Channel> channel = Connect(f.connection, &exit_code);
  if (!channel) return exit_code;
  std::unique_ptr<v1::GeodesicService::Stub> stub = v1::GeodesicService::NewStub(channel);
  const OutputFormat format = f.connection.format;
  std::ostream& out = std::cout;
  if (format == OutputFormat::kCsv) {
    out << "index,i,j,outcome,length,energy,wrap,error_code,error_field,error_message\n";
  }
  std::mutex out_mutex;
  std::vector<ChunkResult> results(chunks.size());
  // One worker per server entry, each sending its next chunk when the last one is done; a busy
  // server (RESOURCE_EXHAUSTED, answered before any item) is retried with backoff.
  const long server_entries =
      1 + std::count(f.connection.server.begin(), f.connection.server.end(), ',');
  const size_t workers = std::min(chunks.size(), static_cast<size_t>(server_entries));
  std::atomic<size_t> next{0};
  std::vector<std::thread> threads;
  for (size_t w = 0; w < workers; ++w) {
    threads.emplace_back([&] {
      for (size_t c = next++; c < chunks.size(); c = next++) {
        for (int attempt = 0;; ++attempt) {
          results[c] = RunChunk(f, chunks[c], *stub, &out_mutex);
          if (results[c].status.error_code() != grpc::StatusCode::RESOURCE_EXHAUSTED ||
              attempt >= 8) {
            break;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(20 << attempt));
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  long bad_items = 0;
  v1::BatchSummary summary;
  std::set<std::string> peers;
  for (const ChunkResult& r : results) {
    RequestResult failed;
    if (!StreamSucceeded(r.status, r.have_summary, "SolveTwoPointBatch", false, &failed)) {
      return failed.exit_code;
    }
    bad_items += r.bad_items;
    summary.set_items_total(summary.items_total() + r.summary.items_total());
    summary.set_items_converged(summary.items_converged() + r.summary.items_converged());
    summary.set_items_not_converged(summary.items_not_converged() +
                                    r.summary.items_not_converged());
    summary.set_items_failed(summary.items_failed() + r.summary.items_failed());
    summary.set_max_parallelism(std::max(summary.max_parallelism(), r.summary.max_parallelism()));
    summary.set_server_seconds(std::max(summary.server_seconds(), r.summary.server_seconds()));
    peers.insert(r.peer);
  }
  if (format == OutputFormat::kTable) {
    std::string servers;
    for (const std::string& p : peers) servers += (servers.empty() ? "" : " ") + p;
    WriteSummary({{"items", std::to_string(summary.items_total())},
                  {"converged", std::to_string(summary.items_converged())},
                  {"not converged", std::to_string(summary.items_not_converged())},
                  {"failed", std::to_string(summary.items_failed())},
                  {"chunks", std::to_string(chunks.size())},
                  {"parallelism", std::to_string(summary.max_parallelism()) + " (per chunk)"},
                  {"server time", FormatNumber(summary.server_seconds(), 4) + " s (slowest chunk)"},
                  {"servers", servers}},
                 out);
  }
  return bad_items > 0 ? kExitNotConverged : kExitOk;
}

}  // namespace

void AddBatchCommand(CLI::App* parent, CommandAction* run) {
  auto flags = std::make_shared<BatchFlags>();
  CLI::App* app = parent->add_subcommand(
      "batch",
      "Many two-point geodesics on one robot and metric in one SolveTwoPointBatch call: the "
      "pairs of --pairs, each configuration to its --knn nearest, or else every pair (a "
      "distance matrix). One line per item as it completes (csv: index,i,j,outcome,length,"
      "energy,wrap,error_code,error_field,error_message); exit code 5 when an item failed or "
      "did not converge. Example: geodesic batch --robot planar2r --metric kinetic --configs "
      "q.csv --format csv");
  AddConnectionOptions(app, &flags->connection, Formats::kBasic, false);
  AddModelOptions(app, &flags->model);
  app->add_option("--configs", flags->configs,
                  "CSV file, one configuration per line (rad, deg with --degrees); a header "
                  "line and lines starting with # are skipped")
      ->required();
  app->add_option("--pairs", flags->pairs,
                  "CSV file of items, one 0-based index pair i,j per line (from configuration i "
                  "to configuration j)");
  app->add_option("--knn", flags->knn,
                  "Each configuration to its K nearest (joint-space distance, periodic joints "
                  "wrapped) instead of every pair")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--nodes", flags->nodes, "Discretization N per item")->capture_default_str();
  app->add_option("--search", flags->search,
                  "Global search per item: local (fastest), multi_start, exhaustive")
      ->check(CLI::IsMember({"local", "multi_start", "exhaustive"}))
      ->capture_default_str();
  app->add_option("--first-item", flags->first_item,
                  "A chunk of the item list: its first item (0-based)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--item-count", flags->item_count, "A chunk of the item list: its size (0: all)")
      ->check(CLI::NonNegativeNumber);
  app->add_option(
         "--chunks", flags->chunks,
         "Split the items into this many contiguous chunks, sent one at a time per --server "
         "entry (the round-robin channel spreads them over the servers)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app->add_flag("--print-request", flags->print_request,
                "Print the request (one per chunk) as protobuf canonical JSON and exit without "
                "sending it");
  app->callback([flags, run]() { *run = [flags]() { return RunBatch(*flags); }; });
}

}  // namespace geodesic::cli
