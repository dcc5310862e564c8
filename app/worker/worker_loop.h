// The worker's fixed-rate loop timing (docs/ARCHITECTURE.md, Threads): deadlines on the steady
// clock, sleep_until, and the thread's real-time setup through devices/realtime.h.
#pragma once

#include <chrono>
#include <string>

namespace tendril::app {

// What the real-time setup of the calling thread obtained.
struct RealtimeSetup {
  bool scheduled = false;      // SCHED_FIFO granted (asked for with a priority > 0)
  bool memory_locked = false;  // mlockall(MCL_CURRENT | MCL_FUTURE) in effect
  std::string memory_detail;   // why not, when not
};

// 1 us timer slack; SCHED_FIFO at `priority` when > 0 and permitted; the process's memory
// locked when `lock_memory` and permitted (devices::LockProcessMemory, process-wide, once).
RealtimeSetup PrepareRealtimeThread(int priority, bool lock_memory);

class FixedRateClock {
 public:
  using Clock = std::chrono::steady_clock;
  explicit FixedRateClock(double rate_hz);
  // Sleeps until the next deadline and returns the wake time; lateness() is how late past that
  // deadline. After a stall of more than 20 periods the schedule resumes from now instead of
  // running the missed periods back to back.
  Clock::time_point SleepUntilNext();
  Clock::duration lateness() const { return lateness_; }
  Clock::duration period() const { return period_; }

 private:
  Clock::duration period_;
  Clock::time_point next_;
  Clock::duration lateness_{};
};

}  // namespace tendril::app
