#include "slot_lender.h"

#include <algorithm>
#include <memory>

namespace geodesic::server {

SlotLender::SlotLender(const std::atomic<int>* owned, int cap) : owned_(owned), cap_(cap) {
  for (int i = 1; i < cap; ++i) helpers_.emplace_back([this] { HelperLoop(); });
}

SlotLender::~SlotLender() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

bool SlotLender::TryBorrow() const {
  int lent = lent_.load();
  while (owned_->load() + lent < cap_) {
    if (lent_.compare_exchange_weak(lent, lent + 1)) {
      int seen = max_lent_.load();
      while (lent + 1 > seen && !max_lent_.compare_exchange_weak(seen, lent + 1)) {
      }
      return true;
    }
  }
  return false;
}

bool SlotLender::ReturnIfWanted() const {
  int lent = lent_.load();
  while (owned_->load() + lent > cap_ && lent > 0) {
    if (lent_.compare_exchange_weak(lent, lent - 1)) return true;
  }
  return false;
}

void SlotLender::HelperLoop() {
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

void SlotLender::ParallelFor(int count, const std::function<void(int)>& body) const {
  if (count <= 0) return;
  struct Shared {
    std::atomic<int> next{0};
    int helpers = 0;  // borrowed and not yet finished
    std::mutex mutex;
    std::condition_variable done;
  };
  auto shared = std::make_shared<Shared>();
  int borrowed = 0;
  while (borrowed < std::min(count - 1, static_cast<int>(helpers_.size())) && TryBorrow()) {
    ++borrowed;
  }
  shared->helpers = borrowed;
  if (borrowed > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int h = 0; h < borrowed; ++h) {
      queue_.push_back({shared.get(), [this, shared, count, &body] {
                          bool returned = false;
                          for (;;) {
                            // A waiting request gets this slot back between tasks.
                            if (ReturnIfWanted()) {
                              returned = true;
                              break;
                            }
                            const int i = shared->next.fetch_add(1);
                            if (i >= count) break;
                            body(i);
                          }
                          if (!returned) lent_.fetch_sub(1);
                          std::lock_guard<std::mutex> inner(shared->mutex);
                          if (--shared->helpers == 0) shared->done.notify_all();
                        }});
    }
  }
  wake_.notify_all();
  for (int i = shared->next.fetch_add(1); i < count; i = shared->next.fetch_add(1)) body(i);
  // Helpers that have not started would find no work: withdraw them and give their slots back.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto withdrawn = std::remove_if(
        queue_.begin(), queue_.end(), [&shared](const Task& t) { return t.owner == shared.get(); });
    const int removed = static_cast<int>(queue_.end() - withdrawn);
    queue_.erase(withdrawn, queue_.end());
    lent_.fetch_sub(removed);
    std::lock_guard<std::mutex> inner(shared->mutex);
    shared->helpers -= removed;
  }
  std::unique_lock<std::mutex> lock(shared->mutex);
  shared->done.wait(lock, [&shared] { return shared->helpers == 0; });
}

}  // namespace geodesic::server
