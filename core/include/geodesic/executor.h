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

/// What a ParallelFor helper asks between tasks, for pools that lend their threads on terms
/// (the server's solve slots). Both are optional.
struct HelperTerms {
  /// Asked by a helper before each task; true makes it stop taking tasks at once (it has then
  /// settled its own account: `released` is not called for it).
  std::function<bool()> leave_now;
  /// Called with n when n helpers are done: each that ran out of tasks, and those withdrawn
  /// before they started.
  std::function<void(int n)> released;
};

/// A fixed set of helper threads shared by concurrent ParallelFor calls: each call works on its
/// own thread and queues up to `helpers` tasks that claim indices from a shared counter, so a
/// helper that starts late just finds no work. It may be called from several threads at once and
/// from inside a task (a caller never waits for a helper that has not started: it withdraws it).
class HelperPool {
 public:
  explicit HelperPool(int threads);
  ~HelperPool();
  HelperPool(const HelperPool&) = delete;
  HelperPool& operator=(const HelperPool&) = delete;

  /// body(i) for every i in [0, count) on the caller and on at most `helpers` pool threads;
  /// returns when every call has returned.
  void ParallelFor(int count, int helpers, const std::function<void(int)>& body,
                   const HelperTerms& terms = {}) const;
  int size() const { return static_cast<int>(threads_.size()); }

 private:
  void HelperLoop();

  mutable std::mutex mutex_;
  mutable std::condition_variable wake_;
  struct Task {
    const void* owner;  ///< the ParallelFor call that queued it
    std::function<void()> run;
  };
  mutable std::deque<Task> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

/// A fixed pool of worker threads; the calling thread works too, so `threads` is the total
/// parallelism (threads - 1 workers). ParallelFor may be called from several threads at once and
/// from inside a task.
/// For tests, benchmarks and library users; the server lends its own solve slots instead.
class ThreadPoolExecutor final : public Executor {
 public:
  explicit ThreadPoolExecutor(int threads) : pool_(threads - 1) {}

  void ParallelFor(int count, const std::function<void(int)>& body) const override {
    pool_.ParallelFor(count, count - 1, body);
  }
  int threads() const { return pool_.size() + 1; }

 private:
  HelperPool pool_;
};

}  // namespace geodesic
