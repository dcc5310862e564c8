// Snapshots without heap allocation per publication (docs/ARCHITECTURE.md, Threads). The UI
// keeps receiving `std::shared_ptr<const Snapshot>`, but both the Snapshot and the shared
// pointer's control block live in a slot of this pool: the control block is placed in the
// slot's own storage by an allocator, and the deleter does nothing. When the last copy of a
// published pointer goes (on whichever thread), the control block's deallocation marks the slot
// free (release), and the worker takes it again (acquire) with everything its vectors and
// strings had reserved. The pool grows by one slot only when readers hold every snapshot.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <vector>

#include "app/worker/worker_types.h"

namespace tendril::app {

class SnapshotPool {
 public:
  // `initial` slots now, at most `max_slots` ever.
  SnapshotPool(int initial, int max_slots);
  // A slot still held by a reader is left allocated (its snapshot stays valid), not freed.
  ~SnapshotPool();
  SnapshotPool(const SnapshotPool&) = delete;
  SnapshotPool& operator=(const SnapshotPool&) = delete;

  // A snapshot no reader holds, to fill; null when readers hold all max_slots. The worker
  // thread only.
  Snapshot* Acquire();
  // Hands the filled `s` (from Acquire) out; no heap allocation.
  std::shared_ptr<const Snapshot> Share(Snapshot* s);
  // Gives back an acquired snapshot that was not shared.
  void Release(Snapshot* s);
  int size() const { return static_cast<int>(slots_.size()); }

 private:
  // Room for a shared_ptr control block with a stateless deleter and this allocator (two
  // counts, a vtable, the pointer and the allocator's slot pointer: 40 bytes in libstdc++).
  static constexpr std::size_t kControlBytes = 96;
  struct Slot {
    Snapshot snapshot;
    std::atomic<bool> free{true};
    alignas(std::max_align_t) unsigned char control[kControlBytes];
  };
  struct NoDelete {
    void operator()(const Snapshot*) const {}
  };
  template <class T>
  struct SlotAllocator {
    using value_type = T;
    Slot* slot;
    explicit SlotAllocator(Slot* s) : slot(s) {}
    template <class U>
    SlotAllocator(const SlotAllocator<U>& other) : slot(other.slot) {}  // NOLINT: rebind
    T* allocate(std::size_t n) {
      static_assert(alignof(T) <= alignof(std::max_align_t), "control block alignment");
      if (n * sizeof(T) > kControlBytes) throw std::bad_alloc();
      return reinterpret_cast<T*>(slot->control);
    }
    // The last thing the shared pointer does with the slot.
    void deallocate(T*, std::size_t) { slot->free.store(true, std::memory_order_release); }
    template <class U>
    bool operator==(const SlotAllocator<U>& o) const {
      return slot == o.slot;
    }
    template <class U>
    bool operator!=(const SlotAllocator<U>& o) const {
      return slot != o.slot;
    }
  };
  Slot* SlotOf(Snapshot* s);

  std::vector<std::unique_ptr<Slot>> slots_;
  int max_slots_;
  int next_ = 0;  // round robin, so that every slot is warm after a few publications
};

}  // namespace tendril::app
