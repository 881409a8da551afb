#pragma once
// Lending idle solve slots to the independent tasks of a request (the starts of a multi-start
// search, the items of a batch), so that one large request uses the machine without starving
// others.
//
// The server caps the solves in flight at max_concurrent_solves: each request holds one slot for
// its lifetime (the service's SolveSlot; a request that finds none gets RESOURCE_EXHAUSTED). A
// request's ParallelFor runs its tasks on its own thread and on helper threads, one per slot it
// can borrow: a slot is lent only while requests hold fewer than the cap. Lent slots never turn a
// request away: a new request takes its slot as if none were lent, and from then on (requests +
// lent slots > cap) a helper gives its slot back at the end of its current task. So the number
// of threads solving exceeds the cap by at most one task per helper, for one task's time.
//
// Determinism does not depend on this: the core's tasks write only their own results and are
// combined in index order.

#include <atomic>
#include <functional>

#include "geodesic/executor.h"

namespace geodesic::server {

class SlotLender final : public Executor {
 public:
  /// `owned`: the service's count of slots held by requests (read only here); `cap`: the slots.
  /// Starts cap - 1 helper threads.
  SlotLender(const std::atomic<int>* owned, int cap);
  ~SlotLender() override;
  SlotLender(const SlotLender&) = delete;
  SlotLender& operator=(const SlotLender&) = delete;

  /// body(i) for i in [0, count) on the calling thread and on helpers for the slots it can
  /// borrow; returns when all have returned. The caller holds a slot of its own.
  void ParallelFor(int count, const std::function<void(int)>& body) const override;

  /// Slots lent right now.
  int lent() const { return lent_.load(); }
  /// The most slots lent at once since start (for tests and logs).
  int max_lent() const { return max_lent_.load(); }

 private:
  bool TryBorrow() const;
  // Gives the slot back when a request is waiting for it; true when given back.
  bool ReturnIfWanted() const;

  const std::atomic<int>* owned_;
  const int cap_;
  mutable std::atomic<int> lent_{0};
  mutable std::atomic<int> max_lent_{0};
  HelperPool pool_;  // cap - 1 helper threads
};

}  // namespace geodesic::server
