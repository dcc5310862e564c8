// Heap-allocation counting for tests: global operator new is replaced in alloc_counter.cc
// (linked into tendril_core_tests), counting every allocation of the process.
#pragma once

namespace tendril::test_alloc {

// Allocations since the process started (all threads).
long long AllocationCount();

}  // namespace tendril::test_alloc
