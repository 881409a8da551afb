#include "slot_lender.h"

#include <algorithm>

namespace geodesic::server {

SlotLender::SlotLender(const std::atomic<int>* owned, int cap)
    : owned_(owned), cap_(cap), pool_(cap - 1) {}

SlotLender::~SlotLender() = default;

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

void SlotLender::ParallelFor(int count, const std::function<void(int)>& body) const {
  if (count <= 0) return;
  int borrowed = 0;
  while (borrowed < std::min(count - 1, pool_.size()) && TryBorrow()) ++borrowed;
  // A helper that ran out of work, or was never started, gives its slot back; one that a waiting
  // request wants back returns it between tasks (ReturnIfWanted).
  const HelperTerms terms{.leave_now = [this] { return ReturnIfWanted(); },
                          .released = [this](int n) { lent_.fetch_sub(n); }};
  pool_.ParallelFor(count, borrowed, body, terms);
}

}  // namespace geodesic::server
