#include "app/worker/snapshot_pool.h"

#include <algorithm>

namespace tendril::app {

SnapshotPool::SnapshotPool(int initial, int max_slots) : max_slots_(std::max(initial, max_slots)) {
  slots_.reserve(max_slots_);
  for (int i = 0; i < initial; ++i) slots_.push_back(std::make_unique<Slot>());
}

SnapshotPool::~SnapshotPool() {
  for (auto& slot : slots_) {
    if (!slot->free.load(std::memory_order_acquire)) slot.release();  // a reader still holds it
  }
}

Snapshot* SnapshotPool::Acquire() {
  const int n = size();
  for (int k = 0; k < n; ++k) {
    Slot& slot = *slots_[(next_ + k) % n];
    if (slot.free.load(std::memory_order_acquire)) {
      slot.free.store(false, std::memory_order_relaxed);  // only this thread takes slots
      next_ = (next_ + k + 1) % n;
      return &slot.snapshot;
    }
  }
  if (n >= max_slots_) return nullptr;
  slots_.push_back(std::make_unique<Slot>());  // readers hold every one: a new slot, kept
  slots_.back()->free.store(false, std::memory_order_relaxed);
  return &slots_.back()->snapshot;
}

SnapshotPool::Slot* SnapshotPool::SlotOf(Snapshot* s) {
  for (const auto& slot : slots_) {
    if (&slot->snapshot == s) return slot.get();
  }
  return nullptr;  // not from this pool: a caller's bug
}

std::shared_ptr<const Snapshot> SnapshotPool::Share(Snapshot* s) {
  Slot* slot = SlotOf(s);
  return std::shared_ptr<const Snapshot>(s, NoDelete{}, SlotAllocator<Snapshot>(slot));
}

void SnapshotPool::Release(Snapshot* s) { SlotOf(s)->free.store(true, std::memory_order_release); }

}  // namespace tendril::app
