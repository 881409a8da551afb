#include "geodesic/status.h"

namespace geodesic {

const char* StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "OK";
    case StatusCode::kInvalidArgument:
      return "INVALID_ARGUMENT";
    case StatusCode::kFailedPrecondition:
      return "FAILED_PRECONDITION";
    case StatusCode::kOutOfRange:
      return "OUT_OF_RANGE";
    case StatusCode::kResourceExhausted:
      return "RESOURCE_EXHAUSTED";
    case StatusCode::kCancelled:
      return "CANCELLED";
    case StatusCode::kDeadlineExceeded:
      return "DEADLINE_EXCEEDED";
    case StatusCode::kInternal:
      return "INTERNAL";
  }
  return "UNKNOWN";
}

std::string Status::ToString() const {
  if (ok()) return "OK";
  std::string out = StatusCodeName(code_);
  out += ": ";
  if (!field_.empty()) {
    out += field_;
    out += ": ";
  }
  out += message_;
  return out;
}

Status Status::WithFieldPrefix(const std::string& prefix) const {
  if (ok() || prefix.empty()) return *this;
  std::string field = prefix;
  if (!field_.empty()) {
    // "q0[2]" under "request" becomes "request.q0[2]"; an index-only field "[2]" attaches
    // directly: "vias[2]".
    if (field_.front() != '[') field += '.';
    field += field_;
  }
  return Status(code_, std::move(field), message_);
}

}  // namespace geodesic
