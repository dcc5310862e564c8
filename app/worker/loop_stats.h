// Timing statistics of a fixed-rate loop: achieved rate, period error and cycle time
// percentiles from fixed histograms (1 us bins), so recording never allocates.
#pragma once

#include <array>
#include <chrono>

#include "app/worker/worker_types.h"

namespace tendril::app {

class LoopStats {
 public:
  using Clock = std::chrono::steady_clock;

  explicit LoopStats(double rate_hz);
  void Reset();
  // One loop iteration woke at `wake` (late by `lateness` past its deadline) and planned for
  // `cycle_us`.
  void Record(Clock::time_point wake, Clock::duration lateness, double cycle_us);
  WorkerTiming Summary() const;

 private:
  static constexpr int kBins = 20000;  // 0 .. 20 ms in 1 us bins; the last bin is overflow
  using Histogram = std::array<int, kBins>;
  static double Percentile(const Histogram& h, long long n, double p);
  static void Add(Histogram* h, double us);

  double rate_hz_;
  double period_us_;
  Histogram period_error_{};
  Histogram cycle_{};
  long long n_ = 0;          // recorded iterations
  long long n_periods_ = 0;  // recorded periods (n_ - 1)
  double max_period_error_us_ = 0;
  long long max_period_error_loop_ = 0;  // iteration of the largest period error
  double last_cycle_us_ = 0;
  long long overruns_ = 0;
  Clock::time_point last_wake_{};
  Clock::time_point window_start_{};
  long long window_count_ = 0;
  double achieved_hz_ = 0;
};

}  // namespace tendril::app
