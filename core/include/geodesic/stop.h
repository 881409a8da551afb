#pragma once
// Cooperative cancellation and deadlines. The integrator checks a StopSignal once per step and
// the two-point solver once per Newton or Ipopt iteration (Ipopt: its intermediate callback), so
// a request stops within one step or iteration of being cancelled.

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
  /// Extra poll, e.g. grpc::ServerContext::IsCancelled. Set before the solve starts. Check()
  /// calls it at most once per `interval`, the first time one interval after this call (such a
  /// poll costs up to ~100 µs here, against ~1 µs for an integrator step), and remembers a
  /// positive answer.
  void set_cancel_poll(std::function<bool()> poll,
                       Clock::duration interval = std::chrono::milliseconds(1)) {
    poll_ = std::move(poll);
    poll_interval_ = interval.count();
    // The first poll comes one interval in: the caller has just checked before starting.
    next_poll_.store((Clock::now() + interval).time_since_epoch().count(),
                     std::memory_order_relaxed);
  }

  /// kCancelled if cancel was requested or the poll says so, kDeadline if the deadline passed.
  StopReason Check() const {
    if (cancelled_.load(std::memory_order_relaxed)) return StopReason::kCancelled;
    const bool has_deadline = deadline_ != Clock::time_point::max();
    if (!poll_ && !has_deadline) return StopReason::kNone;
    const Clock::time_point now = Clock::now();
    if (poll_) {
      const Clock::rep t = now.time_since_epoch().count();
      if (t >= next_poll_.load(std::memory_order_relaxed)) {
        next_poll_.store(t + poll_interval_, std::memory_order_relaxed);
        if (poll_()) {
          cancelled_.store(true, std::memory_order_relaxed);
          return StopReason::kCancelled;
        }
      }
    }
    if (has_deadline && now >= deadline_) return StopReason::kDeadline;
    return StopReason::kNone;
  }

 private:
  mutable std::atomic<bool> cancelled_{false};
  Clock::time_point deadline_ = Clock::time_point::max();
  std::function<bool()> poll_;
  Clock::rep poll_interval_ = 0;
  mutable std::atomic<Clock::rep> next_poll_{0};
};

}  // namespace geodesic
