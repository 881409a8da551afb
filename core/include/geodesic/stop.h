#pragma once
// Cooperative cancellation and deadlines. The integrator checks a StopSignal once per step and
// the two-point solver once per Ipopt iteration (intermediate callback), so a request stops
// within one step or iteration of being cancelled.

#include <atomic>
#include <chrono>
#include <functional>

namespace geodesic {

enum class StopReason { kNone, kCancelled, kDeadline };

class StopSignal {
 public:
  using Clock = std::chrono::steady_clock;

  StopSignal() = default;
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  /// Thread-safe; may be called from any thread at any time.
  void RequestCancel() { cancelled_.store(true, std::memory_order_relaxed); }
  /// Set before the solve starts (not thread-safe against Check()).
  void set_deadline(Clock::time_point deadline) { deadline_ = deadline; }
  /// Extra poll, e.g. grpc::ServerContext::IsCancelled. Set before the solve starts.
  void set_cancel_poll(std::function<bool()> poll) { poll_ = std::move(poll); }

  /// kCancelled if cancel was requested or the poll says so, kDeadline if the deadline passed.
  StopReason Check() const {
    if (cancelled_.load(std::memory_order_relaxed)) return StopReason::kCancelled;
    if (poll_ && poll_()) return StopReason::kCancelled;
    if (deadline_ != Clock::time_point::max() && Clock::now() >= deadline_) {
      return StopReason::kDeadline;
    }
    return StopReason::kNone;
  }

 private:
  std::atomic<bool> cancelled_{false};
  Clock::time_point deadline_ = Clock::time_point::max();
  std::function<bool()> poll_;
};

}  // namespace geodesic
