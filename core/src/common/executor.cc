#include "geodesic/executor.h"

#include <algorithm>
#include <atomic>
#include <memory>

namespace geodesic {

HelperPool::HelperPool(int threads) {
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { HelperLoop(); });
}

HelperPool::~HelperPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void HelperPool::HelperLoop() {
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

void HelperPool::ParallelFor(int count, int helpers, const std::function<void(int)>& body,
                             const HelperTerms& terms) const {
  if (count <= 0) return;
  struct Shared {
    std::atomic<int> next{0};
    int helpers_running = 0;
    std::mutex mutex;
    std::condition_variable done;
  };
  auto shared = std::make_shared<Shared>();
  helpers = std::clamp(helpers, 0, std::min(count - 1, size()));
  shared->helpers_running = helpers;
  if (helpers > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int h = 0; h < helpers; ++h) {
      queue_.push_back({shared.get(), [shared, count, &body, &terms] {
                          bool left = false;
                          for (;;) {
                            if (terms.leave_now && terms.leave_now()) {
                              left = true;
                              break;
                            }
                            const int i = shared->next.fetch_add(1);
                            if (i >= count) break;
                            body(i);
                          }
                          if (!left && terms.released) terms.released(1);
                          std::lock_guard<std::mutex> inner(shared->mutex);
                          if (--shared->helpers_running == 0) shared->done.notify_all();
                        }});
    }
  }
  wake_.notify_all();
  for (int i = shared->next.fetch_add(1); i < count; i = shared->next.fetch_add(1)) body(i);
  // Helpers still queued would find no work: withdraw them (a queued helper must never be waited
  // for, or nested calls from every worker would wait on each other).
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto withdrawn = std::remove_if(
        queue_.begin(), queue_.end(), [&shared](const Task& t) { return t.owner == shared.get(); });
    const int removed = static_cast<int>(queue_.end() - withdrawn);
    queue_.erase(withdrawn, queue_.end());
    if (removed > 0 && terms.released) terms.released(removed);
    std::lock_guard<std::mutex> inner(shared->mutex);
    shared->helpers_running -= removed;
  }
  // body and terms are borrowed by the started helpers: wait until every one has left them.
  std::unique_lock<std::mutex> lock(shared->mutex);
  shared->done.wait(lock, [&shared] { return shared->helpers_running == 0; });
}

}  // namespace geodesic
