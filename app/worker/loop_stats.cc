#include "app/worker/loop_stats.h"

#include <algorithm>
#include <cmath>

namespace tendril::app {

LoopStats::LoopStats(double rate_hz) : rate_hz_(rate_hz), period_us_(1e6 / rate_hz) {}

void LoopStats::Reset() { *this = LoopStats(rate_hz_); }

void LoopStats::Add(Histogram* h, double us) {
  const int bin = std::clamp(static_cast<int>(us), 0, kBins - 1);
  ++(*h)[bin];
}

double LoopStats::Percentile(const Histogram& h, long long n, double p) {
  if (n <= 0) return 0;
  const long long rank = static_cast<long long>(std::ceil(p * n));
  long long seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += h[i];
    if (seen >= rank) return i + 1.0;  // upper edge of the bin
  }
  return kBins;
}

void LoopStats::Record(Clock::time_point wake, Clock::duration lateness, double cycle_us) {
  if (n_ > 0) {
    const double period = std::chrono::duration<double, std::micro>(wake - last_wake_).count();
    const double err = std::abs(period - period_us_);
    Add(&period_error_, err);
    if (err > max_period_error_us_) {
      max_period_error_us_ = err;
      max_period_error_loop_ = n_;
    }
    ++n_periods_;
  } else {
    window_start_ = wake;
  }
  if (std::chrono::duration<double, std::micro>(lateness).count() > period_us_) ++overruns_;
  Add(&cycle_, cycle_us);
  last_cycle_us_ = cycle_us;
  last_wake_ = wake;
  ++n_;

  // Achieved rate over windows of about one second.
  ++window_count_;
  const double window_s = std::chrono::duration<double>(wake - window_start_).count();
  if (window_s >= 1.0) {
    achieved_hz_ = (window_count_ - 1) / window_s;
    window_start_ = wake;
    window_count_ = 1;
  } else if (achieved_hz_ == 0 && window_s >= 0.1) {
    achieved_hz_ = (window_count_ - 1) / window_s;  // a first estimate before the first second
  }
}

WorkerTiming LoopStats::Summary() const {
  WorkerTiming t;
  t.rate_hz = rate_hz_;
  t.achieved_hz = achieved_hz_;
  t.cycle_us = last_cycle_us_;
  t.cycle_p99_us = Percentile(cycle_, n_, 0.99);
  t.period_error_p50_us = Percentile(period_error_, n_periods_, 0.50);
  t.period_error_p99_us = Percentile(period_error_, n_periods_, 0.99);
  t.period_error_max_us = max_period_error_us_;
  t.period_error_max_loop = max_period_error_loop_;
  t.overruns = overruns_;
  t.loops = n_;
  return t;
}

}  // namespace tendril::app
