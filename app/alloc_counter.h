// Heap-allocation counting compiled into the tendril binary: the global allocation functions
// are replaced by counting ones (app/alloc_counter.cc), so `tendril bench` measures rather than
// assumes that a planning cycle allocates nothing. The cost is one relaxed atomic increment.
#pragma once

namespace tendril::app {

// Allocations by operator new (every form) since the process started, all threads.
long long AllocationCount();

}  // namespace tendril::app
