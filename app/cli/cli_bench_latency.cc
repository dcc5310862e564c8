#include "app/cli/cli_bench_latency.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "app/worker/loop_stats.h"
#include "app/worker/worker_loop.h"
#include "core/base/exit_codes.h"
#include "core/base/json_writer.h"

namespace tendril::app {
namespace {

struct LatencyResult {
  WorkerTiming timing;
  double late_max_us = 0;  // the latest wake past its deadline
  long long late_over_1ms = 0, late_over_2ms = 0;
  double worst_at_s = 0;  // when the latest wake came, from the start [s]
};

// The worker's loop without its cycle: the same priority, memory lock, clock and statistics.
LatencyResult RunEmptyLoop(double seconds) {
  constexpr double kRateHz = 1000;
  constexpr int kPriority = 10;  // the planner worker's (docs/USER_GUIDE.md, Threads)
  LatencyResult r;
  const RealtimeSetup rt = PrepareRealtimeThread(kPriority, /*lock_memory=*/true);
  LoopStats stats(kRateHz);
  FixedRateClock clock(kRateHz);
  const auto start = LoopStats::Clock::now();
  const auto until = start + std::chrono::duration_cast<LoopStats::Clock::duration>(
                                 std::chrono::duration<double>(seconds));
  for (;;) {
    const auto wake = clock.SleepUntilNext();
    if (wake >= until) break;
    const auto lateness = clock.lateness();
    stats.Record(wake, lateness, 0.0);
    const double late_us = std::chrono::duration<double, std::micro>(lateness).count();
    if (late_us > r.late_max_us) {
      r.late_max_us = late_us;
      r.worst_at_s = std::chrono::duration<double>(wake - start).count();
    }
    r.late_over_1ms += late_us > 1000;
    r.late_over_2ms += late_us > 2000;
  }
  r.timing = stats.Summary();
  r.timing.realtime = rt.scheduled;
  r.timing.memory_locked = rt.memory_locked;
  return r;
}

}  // namespace

int WakeLatencyBench(double seconds, bool json) {
  if (!std::isfinite(seconds) || seconds < 0.1 || seconds > 3600) {
    std::cerr << "tendril bench: --wake-latency takes 0.1 to 3600 seconds, not " << seconds << "\n";
    return kExitUsage;
  }
  if (!json) std::fprintf(stderr, "tendril bench: an empty 1 kHz loop for %.1f s...\n", seconds);
  LatencyResult r;
  std::thread t([&] { r = RunEmptyLoop(seconds); });  // its own thread: the priority stays there
  t.join();
  const WorkerTiming& w = r.timing;
  if (json) {
    JsonWriter out(std::cout);
    out.BeginObject()
        .Field("seconds", seconds)
        .Field("loops", w.loops)
        .Field("realtime", w.realtime)
        .Field("memory_locked", w.memory_locked)
        .Field("period_error_p50_us", w.period_error_p50_us)
        .Field("period_error_p99_us", w.period_error_p99_us)
        .Field("period_error_max_us", w.period_error_max_us)
        .Field("overruns", w.overruns)
        .Field("late_max_us", r.late_max_us)
        .Field("late_max_at_s", r.worst_at_s)
        .Field("wakes_over_1ms_late", r.late_over_1ms)
        .Field("wakes_over_2ms_late", r.late_over_2ms)
        .EndObject();
    std::cout << "\n";
    return kExitOk;
  }
  std::printf("empty 1 kHz loop, %lld wakes, SCHED_FIFO %s, memory %s\n", w.loops,
              w.realtime ? "granted" : "not granted", w.memory_locked ? "locked" : "not locked");
  std::printf("period error p50 %.0f us, p99 %.0f us, max %.0f us; overruns %lld\n",
              w.period_error_p50_us, w.period_error_p99_us, w.period_error_max_us, w.overruns);
  std::printf(
      "latest wake %.0f us past its deadline (at %.1f s); %lld wakes over 1 ms late, %lld "
      "over 2 ms\n",
      r.late_max_us, r.worst_at_s, r.late_over_1ms, r.late_over_2ms);
  return kExitOk;
}

}  // namespace tendril::app
