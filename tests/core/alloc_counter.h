// Counts heap allocations made by this thread while a guard is alive (test-only hook; the
// replacement operator new lives in alloc_counter.cc and is linked into the core tests).
#pragma once

namespace tendril::testing {

long long AllocationCount();  // allocations made by this thread so far

}  // namespace tendril::testing
