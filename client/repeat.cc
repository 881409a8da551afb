// --repeat and the flags shared by the streaming commands.
#include <chrono>
#include <iostream>
#include <thread>

#include "commands.h"
#include "proto_output.h"
#include "rpc_error.h"

namespace geodesic::cli {

bool StreamSucceeded(const grpc::Status& status, bool have_summary, const char* method, bool quiet,
                     RequestResult* result) {
  if (!status.ok()) {
    if (!quiet) PrintRpcError(status, method, std::cerr);
    result->exit_code = ExitCodeFor(status, true);
    result->brief = std::string(GrpcCodeName(status.error_code())) + ": " + status.error_message();
    return false;
  }
  if (!have_summary) {
    if (!quiet) std::cerr << "error: " << method << " stream ended without a summary\n";
    result->exit_code = kExitServerError;
    result->brief = "no summary";
    return false;
  }
  return true;
}

int RunRepeated(const ConnectionOptions& options,
                const std::function<RequestResult(bool quiet)>& once) {
  if (options.repeat <= 1) return once(false).exit_code;
  PeerTally tally;
  int exit_code = kExitOk;
  for (int i = 1; i <= options.repeat; ++i) {
    if (i > 1 && options.repeat_interval_s > 0.0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(options.repeat_interval_s));
    }
    const RequestResult r = once(true);
    tally.Record(r.peer, r.exit_code == kExitOk);
    std::cout << "[" << i << "/" << options.repeat << "] peer " << (r.peer.empty() ? "-" : r.peer)
              << " exit " << r.exit_code << ": " << r.brief << std::endl;
    if (r.exit_code != kExitOk) exit_code = r.exit_code;
  }
  tally.Print(std::cout);
  return exit_code;
}

void SamplingFlags::Add(CLI::App* app) {
  auto* count = app->add_option("--samples", samples,
                                "Number of equally spaced samples over the time span, both ends "
                                "included, >= 2")
                    ->check(CLI::Range(2, 100000000))
                    ->capture_default_str();
  auto* h = app->add_option("--step", step,
                            "Instead of --samples: one sample every STEP seconds from t = 0 "
                            "(the last sample is at the end time), > 0")
                ->check(CLI::PositiveNumber);
  count->excludes(h);
}

void SamplingFlags::Fill(const CLI::App& app, geodesic::v1::Sampling* sampling) const {
  if (app.count("--step") > 0) {
    sampling->set_step(step);
  } else {
    sampling->set_count(samples);
  }
}

}  // namespace geodesic::cli
