#include "rpc_error.h"

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace geodesic::cli {

void PrintRpcError(const grpc::Status& status, const std::string& what, std::ostream& err) {
  err << "error: " << what << " failed: " << GrpcCodeName(status.error_code()) << " (code "
      << static_cast<int>(status.error_code()) << "): " << status.error_message() << '\n';
  if (status.error_details().empty()) return;
  google::rpc::Status details;
  if (!details.ParseFromString(status.error_details())) {
    err << "  (status details present but not a google.rpc.Status)\n";
    return;
  }
  for (const google::protobuf::Any& any : details.details()) {
    google::rpc::BadRequest bad_request;
    if (any.UnpackTo(&bad_request)) {
      for (const auto& v : bad_request.field_violations()) {
        err << "  field " << v.field() << ": " << v.description() << '\n';
      }
    } else {
      err << "  detail of type " << any.type_url() << '\n';
    }
  }
}

int ExitCodeFor(const grpc::Status& status, bool was_connected) {
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE) return kExitUnreachable;
  if (!was_connected && status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
    return kExitUnreachable;
  }
  return kExitServerError;
}

}  // namespace geodesic::cli
