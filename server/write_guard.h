#pragma once
// What a stream may cost the server while it waits on its reader. A solve's slot is released as
// soon as its computation ends; what remains is the answer, waiting to be written. Two bounds
// keep slow or dead readers from holding the server's memory and threads:
//  - OutputBudget: the bytes of computed answers not yet handed to gRPC, server-wide. A solve
//    reserves its answer's size (an upper estimate) before it starts and gives it back batch by
//    batch as it is written; when the budget is spent, new solves get RESOURCE_EXHAUSTED.
//  - WriteWatchdog: a Write that the client does not take within the write timeout ends the call
//    with DEADLINE_EXCEEDED ("write deadline"): the blocked Write returns false, the handler
//    thread and the answer's memory are freed.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include <grpcpp/server_context.h>

namespace geodesic::server {

/// Server-wide budget of answer bytes waiting to be written. Thread-safe.
class OutputBudget {
 public:
  explicit OutputBudget(std::int64_t capacity) : capacity_(capacity) {}
  /// Takes `bytes` if they fit in what is left.
  bool TryReserve(std::int64_t bytes);
  void Release(std::int64_t bytes) { used_.fetch_sub(bytes); }
  std::int64_t used() const { return used_.load(); }
  std::int64_t capacity() const { return capacity_; }

 private:
  const std::int64_t capacity_;
  std::atomic<std::int64_t> used_{0};
};

/// One stream's share of the OutputBudget; gives back what it still holds on destruction.
class OutputReservation {
 public:
  OutputReservation() = default;
  OutputReservation(OutputBudget* budget, std::int64_t bytes);
  OutputReservation(const OutputReservation&) = delete;
  OutputReservation& operator=(const OutputReservation&) = delete;
  ~OutputReservation() { ReleaseAll(); }
  bool acquired() const { return budget_ != nullptr; }
  /// Gives back up to `bytes` (what has just been written).
  void Release(std::int64_t bytes);
  void ReleaseAll() { Release(held_); }

 private:
  OutputBudget* budget_ = nullptr;
  std::int64_t held_ = 0;
};

/// Upper estimate of the encoded size of `samples` trajectory samples of `dof` joints, with the
/// summary (a 101-sample baseline included); `chain_points`: each sample carries the arm's stick
/// figure (Sampling.include_chain_points).
std::int64_t EstimateAnswerBytes(std::int64_t samples, int dof, bool chain_points);

/// Upper estimate of one SolveTwoPointBatch message of `items` items, each with its search
/// report and `samples_per_item` samples of `dof` joints.
std::int64_t EstimateBatchMessageBytes(std::int64_t items, std::int64_t samples_per_item, int dof,
                                       bool chain_points);

/// Ends calls whose pending Write the client has not taken within `timeout`. One thread for the
/// whole server; Arm/Disarm around each Write. Thread-safe.
class WriteWatchdog {
 public:
  explicit WriteWatchdog(std::chrono::milliseconds timeout);
  ~WriteWatchdog();
  WriteWatchdog(const WriteWatchdog&) = delete;
  WriteWatchdog& operator=(const WriteWatchdog&) = delete;

  std::chrono::milliseconds timeout() const { return timeout_; }
  /// Streams that ran into the write deadline since start.
  long expired() const { return expired_.load(); }

  /// Watches one Write of `context`'s call. The destructor disarms; fired() says whether the
  /// deadline ended the call.
  class Scope {
   public:
    Scope(WriteWatchdog* dog, grpc::ServerContext* context);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    bool fired() const;

   private:
    WriteWatchdog* dog_;
    std::uint64_t id_;
  };

 private:
  struct Entry {
    std::chrono::steady_clock::time_point deadline;
    grpc::ServerContext* context;
    bool fired = false;
  };
  void Loop();

  const std::chrono::milliseconds timeout_;
  const std::string message_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::uint64_t, Entry> entries_;  // by id: ids increase, so the oldest come first
  std::uint64_t next_id_ = 0;
  bool quit_ = false;
  std::atomic<long> expired_{0};
  std::thread thread_;
};

}  // namespace geodesic::server
