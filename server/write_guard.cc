#include "write_guard.h"

#include <algorithm>

#include <fmt/format.h>
#include <grpc/grpc.h>

namespace geodesic::server {

bool OutputBudget::TryReserve(std::int64_t bytes) {
  std::int64_t current = used_.load();
  while (current + bytes <= capacity_) {
    if (used_.compare_exchange_weak(current, current + bytes)) return true;
  }
  return false;
}

OutputReservation::OutputReservation(OutputBudget* budget, std::int64_t bytes) {
  if (budget->TryReserve(bytes)) {
    budget_ = budget;
    held_ = bytes;
  }
}

void OutputReservation::Release(std::int64_t bytes) {
  if (budget_ == nullptr) return;
  const std::int64_t n = std::clamp<std::int64_t>(bytes, 0, held_);
  held_ -= n;
  budget_->Release(n);
}

namespace {

// Per sample: t, speed_sq (9 bytes each), q, qd and qdd packed (8 per entry + 3 of tag and
// length each), ee (3 × 9 + 2), the sample's own tag and length (<= 4); generous rounding up.
// With chain points: at most dof + 2 of them, each a Point3 of 3 × 9 bytes with tag and length.
std::int64_t SampleBytes(int dof, bool chain_points) {
  const std::int64_t chain = chain_points ? 32 * (std::int64_t{dof} + 2) : 0;
  return 24 * std::int64_t{dof} + 80 + chain;
}

}  // namespace

std::int64_t EstimateBatchMessageBytes(std::int64_t items, std::int64_t samples_per_item, int dof,
                                       bool chain_points) {
  // Per item: the fixed fields and an error or outcome message (4 KiB), v0 and wrap, and a
  // search report of at most 16 geodesics (length, wrap, v0, residual, start).
  const std::int64_t per_item = 4096 + 24 * std::int64_t{dof} + 16 * (24 * std::int64_t{dof} + 96) +
                                samples_per_item * SampleBytes(dof, chain_points);
  return items * per_item + 64;
}

std::int64_t EstimateAnswerBytes(std::int64_t samples, int dof, bool chain_points) {
  const std::int64_t per_sample = SampleBytes(dof, chain_points);
  // The summary: fixed fields, messages, v0/q1_target/wrap, two 101-sample baselines (joint
  // interpolation and pseudo-inverse) and a time-optimal law's phase plane (5 curves of up to
  // 1001 doubles).
  const std::int64_t summary = 16 * 1024 + 2 * 101 * (8 * std::int64_t{dof} + 48) + 5 * 1001 * 9;
  return samples * per_sample + summary;
}

WriteWatchdog::WriteWatchdog(std::chrono::milliseconds timeout)
    : timeout_(timeout),
      message_(fmt::format("write deadline: the client did not read the stream for {:.3g} s; "
                           "stream closed by the server",
                           std::chrono::duration<double>(timeout).count())),
      thread_([this] { Loop(); }) {}

WriteWatchdog::~WriteWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

WriteWatchdog::Scope::Scope(WriteWatchdog* dog, grpc::ServerContext* context) : dog_(dog) {
  {
    std::lock_guard<std::mutex> lock(dog_->mutex_);
    id_ = dog_->next_id_++;
    dog_->entries_.emplace(id_, Entry{std::chrono::steady_clock::now() + dog_->timeout_, context});
  }
  dog_->wake_.notify_all();
}

WriteWatchdog::Scope::~Scope() {
  std::lock_guard<std::mutex> lock(dog_->mutex_);
  dog_->entries_.erase(id_);
}

bool WriteWatchdog::Scope::fired() const {
  std::lock_guard<std::mutex> lock(dog_->mutex_);
  const auto it = dog_->entries_.find(id_);
  return it != dog_->entries_.end() && it->second.fired;
}

void WriteWatchdog::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!quit_) {
    // Every entry has the same timeout, so the lowest unfired id has the earliest deadline.
    auto next = std::chrono::steady_clock::time_point::max();
    const auto now = std::chrono::steady_clock::now();
    for (auto& [id, entry] : entries_) {
      if (entry.fired) continue;
      if (entry.deadline <= now) {
        // The handler is blocked in Write (its Scope cannot end while we hold the mutex), so the
        // call is alive. The status travels ahead of the unread data (HEADERS + RST_STREAM).
        grpc_call_cancel_with_status(entry.context->c_call(), GRPC_STATUS_DEADLINE_EXCEEDED,
                                     message_.c_str(), nullptr);
        entry.fired = true;
        ++expired_;
        continue;
      }
      next = entry.deadline;
      break;
    }
    if (next == std::chrono::steady_clock::time_point::max()) {
      wake_.wait(lock);
    } else {
      wake_.wait_until(lock, next);
    }
  }
}

}  // namespace geodesic::server
