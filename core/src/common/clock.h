#pragma once
// Wall-clock helpers (internal to core).

#include <chrono>

namespace geodesic::internal {

using Clock = std::chrono::steady_clock;

/// Seconds from a to b.
inline double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// Seconds since `start`.
inline double SecondsSince(Clock::time_point start) { return Seconds(start, Clock::now()); }

}  // namespace geodesic::internal
