// Heap-allocation counting for `tendril bench` and the tests, which measure rather than assume
// that a planning cycle allocates nothing. Linking the tendril_alloc_counter object library
// replaces the global allocation functions by counting ones; tendril_core itself does not.
// The cost is one relaxed atomic and one thread-local increment per allocation.
#pragma once

namespace tendril {

// Allocations by operator new (every form) since the process started, all threads.
long long AllocationCount();
// The same, made by the calling thread only (other threads of a test, such as emulators and
// workers, do not disturb it).
long long ThreadAllocationCount();

}  // namespace tendril
