// Counts heap allocations made by the calling thread (test-only hook: the replacement global
// operator new lives in alloc_counter.cc, linked into the core tests). Per thread, so that
// other threads of a test (emulators, workers) do not disturb the count.
#pragma once

namespace tendril::testing {

long long AllocationCount();  // allocations made by this thread so far

}  // namespace tendril::testing

namespace tendril::test_alloc {
using tendril::testing::AllocationCount;
}  // namespace tendril::test_alloc
