#pragma once
// Support code shared by the service's server and its clients (not generated).

#include <grpcpp/support/status.h>

namespace geodesic::rpc {

/// The canonical name of a gRPC status code: "INVALID_ARGUMENT", ...; "UNKNOWN_CODE" for a value
/// outside the enum.
const char* GrpcCodeName(grpc::StatusCode code);

}  // namespace geodesic::rpc
