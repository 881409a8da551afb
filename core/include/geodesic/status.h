#pragma once
// Errors as values. core/ never throws or aborts on user input: every public entry point that
// can fail returns a Status or a StatusOr<T>. The server maps StatusCode to a gRPC status code
// and Status::field() to a google.rpc.BadRequest field violation.

#include <cassert>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace geodesic {

/// Error categories. Chosen to map one to one onto gRPC codes (see server/convert.cc).
enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     ///< Malformed input: wrong size, NaN/Inf, non-positive length, N < 2.
  kFailedPrecondition,  ///< Well-formed input that the math rejects: singular metric at q0.
  kOutOfRange,          ///< A value outside its valid range: q0 outside the joint limits.
  kResourceExhausted,   ///< A size cap was exceeded (too many nodes or samples).
  kCancelled,           ///< The caller's stop signal asked to stop.
  kDeadlineExceeded,    ///< The caller's deadline passed.
  kInternal,            ///< A bug in core. Never used for bad input.
};

/// Name of a code, e.g. "INVALID_ARGUMENT".
const char* StatusCodeName(StatusCode code);

/// An error value: a code, the offending field (a path such as "q0[2]" or "options.nodes";
/// empty when no single field is to blame) and a human-readable message.
class Status {
 public:
  Status() = default;  ///< OK.
  Status(StatusCode code, std::string field, std::string message)
      : code_(code), field_(std::move(field)), message_(std::move(message)) {}

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

  /// "INVALID_ARGUMENT: q0[2]: is NaN".
  std::string ToString() const;

  /// Returns a copy whose field is prefixed, e.g. "q0" -> "request.q0". Used when a nested
  /// validator reports a field relative to its own struct.
  Status WithFieldPrefix(const std::string& prefix) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string field_;
  std::string message_;
};

inline Status OkStatus() { return Status(); }
inline Status InvalidArgumentError(std::string field, std::string message) {
  return Status(StatusCode::kInvalidArgument, std::move(field), std::move(message));
}
inline Status FailedPreconditionError(std::string field, std::string message) {
  return Status(StatusCode::kFailedPrecondition, std::move(field), std::move(message));
}
inline Status OutOfRangeError(std::string field, std::string message) {
  return Status(StatusCode::kOutOfRange, std::move(field), std::move(message));
}
inline Status ResourceExhaustedError(std::string field, std::string message) {
  return Status(StatusCode::kResourceExhausted, std::move(field), std::move(message));
}
inline Status InternalError(std::string message) {
  return Status(StatusCode::kInternal, "", std::move(message));
}

/// A value or an error. Accessing value() of an error is a programming bug (asserted).
template <typename T>
class StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}          // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {}  // NOLINT: implicit by design

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }  ///< OK when a value is held.
  const T& value() const& { return Checked(), *value_; }
  T& value() & { return Checked(), *value_; }
  T&& value() && { return Checked(), std::move(*value_); }
  const T& operator*() const& { return Checked(), *value_; }
  T& operator*() & { return Checked(), *value_; }
  const T* operator->() const { return Checked(), &*value_; }
  T* operator->() { return Checked(), &*value_; }

 private:
  // Reading the value of an error is a bug in the caller: asserted in debug and sanitizer builds.
  void Checked() const { assert(value_.has_value() && "StatusOr: value() of an error"); }

  std::optional<T> value_;
  Status status_;
};

}  // namespace geodesic

/// Propagates a non-OK Status from an expression.
#define GEODESIC_RETURN_IF_ERROR(expr)                   \
  do {                                                   \
    ::geodesic::Status geodesic_status_ = (expr);        \
    if (!geodesic_status_.ok()) return geodesic_status_; \
  } while (false)
