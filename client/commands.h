#pragma once
// The subcommands. Each Add*Command registers its flags on `parent` and sets *run to the action
// that executes it after parsing, returning the process exit code (see rpc_error.h).

#include <functional>
#include <string>

#include <grpcpp/support/status.h>
#include <CLI/CLI.hpp>

#include "cli_options.h"

namespace geodesic::cli {

using CommandAction = std::function<int()>;

void AddShootCommand(CLI::App* parent, CommandAction* run);
void AddSolveCommand(CLI::App* parent, CommandAction* run);
void AddBatchCommand(CLI::App* parent, CommandAction* run);
void AddMetricCommand(CLI::App* parent, CommandAction* run);
void AddRobotsCommand(CLI::App* parent, CommandAction* run);
void AddHealthCommand(CLI::App* parent, CommandAction* run);
void AddViewCommand(CLI::App* parent, CommandAction* run);

/// What one request ended with, for --repeat reporting.
struct RequestResult {
  int exit_code = 0;
  std::string peer;   ///< grpc::ClientContext::peer() of the call
  std::string brief;  ///< "OK CONVERGED length 1.732", "INVALID_ARGUMENT: ..."
};

/// Turns the end of a streaming call into *result when it failed: a non-OK status (printed
/// unless quiet) or a stream without its summary. Returns true when the call succeeded and the
/// caller goes on with the summary.
bool StreamSucceeded(const grpc::Status& status, bool have_summary, const char* method, bool quiet,
                     RequestResult* result);

/// Runs `once` options.repeat times. With repeat == 1 the request prints its normal output
/// (once(false)); otherwise each request runs quietly and one line per request plus a per-peer
/// tally go to stdout. Returns 0 when all succeeded, otherwise the exit code of the last failure.
int RunRepeated(const ConnectionOptions& options,
                const std::function<RequestResult(bool quiet)>& once);

/// Sampling flags shared by shoot and solve: --samples N or --step s.
struct SamplingFlags {
  int samples = 101;
  double step = 0.0;
  void Add(CLI::App* app);
  void Fill(const CLI::App& app, geodesic::v1::Sampling* sampling) const;
};

}  // namespace geodesic::cli
