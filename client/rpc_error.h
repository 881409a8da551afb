#pragma once
// Exit codes of the CLI and the printing of gRPC errors with their google.rpc details.

#include <ostream>
#include <string>

#include <grpcpp/grpcpp.h>

#include "support/grpc_code_name.h"

namespace geodesic::cli {

/// Process exit codes (documented in `geodesic --help`).
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 2,         ///< bad flag or flag value; nothing was sent
  kExitServerError = 3,   ///< the server answered with an error status (INVALID_ARGUMENT, ...)
  kExitUnreachable = 4,   ///< no connection to the server within the deadline
  kExitNotConverged = 5,  ///< the answer came back but the solver did not converge / complete
  kExitOutputError = 6,   ///< the answer could not be written (plot file, ...)
};

using rpc::GrpcCodeName;

/// Prints "error: INVALID_ARGUMENT: <message>" and, when the status carries google.rpc.Status
/// details, each google.rpc.BadRequest field violation ("  field q0[2]: is NaN") and the type
/// of any other detail.
void PrintRpcError(const grpc::Status& status, const std::string& what, std::ostream& err);

/// kExitUnreachable for UNAVAILABLE (and DEADLINE_EXCEEDED before a connection existed),
/// kExitServerError otherwise.
int ExitCodeFor(const grpc::Status& status, bool was_connected);

}  // namespace geodesic::cli
