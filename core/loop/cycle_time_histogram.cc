#include "core/loop/cycle_time_histogram.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tendril {

int CycleTimeHistogram::Bin(double us) {
  if (!(us > kMinUs)) return 0;  // also NaN
  const double b = std::ceil(std::log(us / kMinUs) / std::log(kRatio));
  return b >= kBins - 1 ? kBins - 1 : static_cast<int>(b);
}

void CycleTimeHistogram::Add(double us) {
  std::uint32_t& c = bins_[Bin(us)];
  if (c < std::numeric_limits<std::uint32_t>::max()) ++c;
  ++n_;
  if (us > max_us_) max_us_ = us;
}

double CycleTimeHistogram::Percentile(double p) const {
  // The smallest bin whose cumulative count reaches rank ceil(p n) (the same rank as sorting).
  const long long rank = std::max(1LL, static_cast<long long>(std::ceil(p * n_)));
  long long seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= rank) return std::min(max_us_, kMinUs * std::pow(kRatio, b));
  }
  return max_us_;
}

CycleTimeStats CycleTimeHistogram::Summary() const {
  CycleTimeStats st;
  if (n_ == 0) return st;
  st.median_us = Percentile(0.5);
  st.p99_us = Percentile(0.99);
  st.max_us = max_us_;
  return st;
}

}  // namespace tendril
