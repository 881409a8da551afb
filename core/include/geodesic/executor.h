#pragma once
// How a caller lends threads to a solve. The two-point search runs its starts as independent
// tasks through an Executor; the answer never depends on which threads run them or in which
// order (every task writes only its own slot, and the results are combined in index order).

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace geodesic {

/// Runs a batch of independent tasks.
class Executor {
 public:
  virtual ~Executor() = default;
  /// Calls body(i) exactly once for every i in [0, count) and returns when all calls have
  /// returned. Calls may run concurrently, on any threads (the caller's included) and in any
  /// order; body must be safe for concurrent calls with distinct i. count <= 0: returns at once.
  virtual void ParallelFor(int count, const std::function<void(int)>& body) const = 0;
};

/// Runs every task on the calling thread, in index order.
class SerialExecutor final : public Executor {
 public:
  void ParallelFor(int count, const std::function<void(int)>& body) const override {
    for (int i = 0; i < count; ++i) body(i);
  }
};

/// A fixed pool of worker threads; the calling thread works too, so `threads` is the total
/// parallelism (threads - 1 workers). ParallelFor may be called from several threads at once and
/// from inside a task (a caller never waits for a helper that has not started: it withdraws it).
/// For tests, benchmarks and library users; the server lends its own solve slots instead.
class ThreadPoolExecutor final : public Executor {
 public:
  explicit ThreadPoolExecutor(int threads);
  ~ThreadPoolExecutor() override;
  ThreadPoolExecutor(const ThreadPoolExecutor&) = delete;
  ThreadPoolExecutor& operator=(const ThreadPoolExecutor&) = delete;

  void ParallelFor(int count, const std::function<void(int)>& body) const override;
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void WorkerLoop();

  mutable std::mutex mutex_;
  mutable std::condition_variable wake_;
  struct Task {
    const void* owner;  ///< the ParallelFor call that queued it
    std::function<void()> run;
  };
  mutable std::deque<Task> queue_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace geodesic
