#include "app/worker/worker_loop.h"

#include <atomic>
#include <cstdio>
#include <thread>

#include "devices/realtime.h"

namespace tendril::app {

RealtimeSetup PrepareRealtimeThread(int priority, bool lock_memory) {
  RealtimeSetup setup;
  devices::TightenTimerSlack();
  if (priority > 0) setup.scheduled = devices::RaiseThreadPriority(priority);
  if (lock_memory) {
    setup.memory_locked = devices::LockProcessMemory(&setup.memory_detail);
    static std::atomic<bool> logged{false};  // once per process
    if (!setup.memory_locked && !logged.exchange(true)) {
      std::fprintf(stderr, "tendril: planner worker: %s\n", setup.memory_detail.c_str());
    }
  }
  return setup;
}

FixedRateClock::FixedRateClock(double rate_hz)
    : period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(1.0 / rate_hz))),
      next_(Clock::now()) {}

FixedRateClock::Clock::time_point FixedRateClock::SleepUntilNext() {
  next_ += period_;
  std::this_thread::sleep_until(next_);
  const Clock::time_point wake = Clock::now();
  lateness_ = wake - next_;
  if (lateness_ > 20 * period_) next_ = wake;
  return wake;
}

}  // namespace tendril::app
