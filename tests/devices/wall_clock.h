// Wall-clock budgets in the device tests (docs/DEVICES.md, Timing). They are properties of a
// normal build on the target machine: a ThreadSanitizer build runs the link and emulator threads
// several times slower, so there the same scenarios still run (for the race detector, and every
// functional check: HOLD reached, no motion after it, re-arm) but the budgets are only printed.
#pragma once

#if defined(__SANITIZE_THREAD__)
#define TENDRIL_TEST_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TENDRIL_TEST_TSAN 1
#endif
#endif

namespace tendril {
#if defined(TENDRIL_TEST_TSAN)
inline constexpr bool kWallClockBudgets = false;
#else
inline constexpr bool kWallClockBudgets = true;
#endif
}  // namespace tendril

// EXPECT_* of a wall-clock budget: asserted in normal builds, skipped under ThreadSanitizer.
#define EXPECT_BUDGET(assertion)        \
  do {                                  \
    if (::tendril::kWallClockBudgets) { \
      assertion;                        \
    }                                   \
  } while (0)
