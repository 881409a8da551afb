#include "geodesic/executor.h"

#include <algorithm>
#include <atomic>
#include <memory>

namespace geodesic {

ThreadPoolExecutor::ThreadPoolExecutor(int threads) {
  for (int i = 1; i < std::max(1, threads); ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

ThreadPoolExecutor::~ThreadPoolExecutor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPoolExecutor::WorkerLoop() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;
      task = std::move(queue_.front().run);
      queue_.pop_front();
    }
    task();
  }
}

void ThreadPoolExecutor::ParallelFor(int count, const std::function<void(int)>& body) const {
  if (count <= 0) return;
  // Tasks are claimed from a shared counter, so a helper that starts late just finds no work.
  struct Shared {
    std::atomic<int> next{0};
    int helpers_running = 0;
    std::mutex mutex;
    std::condition_variable done;
  };
  auto shared = std::make_shared<Shared>();
  const auto drain = [shared, count, &body] {
    for (int i = shared->next.fetch_add(1); i < count; i = shared->next.fetch_add(1)) body(i);
  };
  const int helpers = std::min(count - 1, static_cast<int>(workers_.size()));
  shared->helpers_running = helpers;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int h = 0; h < helpers; ++h) {
      queue_.push_back({shared.get(), [shared, drain] {
                          drain();
                          std::lock_guard<std::mutex> inner(shared->mutex);
                          if (--shared->helpers_running == 0) shared->done.notify_all();
                        }});
    }
  }
  wake_.notify_all();
  drain();
  // Helpers still queued would find no work: withdraw them (a queued helper must never be waited
  // for, or nested calls from every worker would wait on each other).
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto withdrawn = std::remove_if(
        queue_.begin(), queue_.end(), [&shared](const Task& t) { return t.owner == shared.get(); });
    const int removed = static_cast<int>(queue_.end() - withdrawn);
    queue_.erase(withdrawn, queue_.end());
    std::lock_guard<std::mutex> inner(shared->mutex);
    shared->helpers_running -= removed;
  }
  // body is borrowed by the started helpers: wait until every one has left it.
  std::unique_lock<std::mutex> lock(shared->mutex);
  shared->done.wait(lock, [&shared] { return shared->helpers_running == 0; });
}

}  // namespace geodesic
