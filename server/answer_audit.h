#pragma once
// The proto promises that no double of an answer is NaN or infinite unless its comment says
// when. This walks a response message by reflection and names the first double that breaks the
// promise. Used by the tests and the fuzzer on every answer; cheap enough for them, not for the
// hot path of the server.

#include <optional>
#include <string>

#include <google/protobuf/message.h>

namespace geodesic::server {

/// "summary.length = inf" for the first non-finite double that the proto does not allow to be
/// non-finite; nullopt when there is none. Allowed: TwoPointSummary.endpoint_residual = NaN when
/// polished is false (or the polish stopped before its first shot),
/// TwoPointSummary.discretization_error = NaN, and ±Infinity (never NaN) as the limits of
/// unbounded joints (Joint.lower/upper/max_velocity, JointLimits.lower/upper).
std::optional<std::string> FindUndocumentedNonFinite(const google::protobuf::Message& message);

}  // namespace geodesic::server
