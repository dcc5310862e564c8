#include "alloc_counter.h"

#include <cstdlib>
#include <new>

namespace {
thread_local long long g_allocations = 0;
}

namespace tendril::testing {
long long AllocationCount() { return g_allocations; }
}  // namespace tendril::testing

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
