// Cycle-time order statistics in constant memory (docs/CONVENTIONS.md, Command line, the `run`
// summary): a histogram with logarithmic bins, so that a run of any length keeps the same few
// tens of kilobytes and accounting a cycle never allocates.
#pragma once

#include <array>
#include <cstdint>

namespace tendril {

struct CycleTimeStats {
  double median_us = 0, p99_us = 0, max_us = 0;
};

class CycleTimeHistogram {
 public:
  // Bins grow by kRatio from kMinUs; times below kMinUs fall into the first bin, above the
  // range into the last. A percentile is reported as its bin's upper edge (never below the
  // true value by more than the bin: at most 0.5 % high), clamped to the exact maximum.
  static constexpr double kMinUs = 0.01;
  static constexpr double kRatio = 1.005;
  static constexpr int kBins = 4700;  // kMinUs * kRatio^4700 is about 1.5e8 us

  void Add(double us);
  void Clear() { *this = CycleTimeHistogram(); }
  long long count() const { return n_; }
  // Median, 99th percentile and the exact maximum (all 0 without samples).
  CycleTimeStats Summary() const;

 private:
  static int Bin(double us);
  double Percentile(double p) const;

  std::array<std::uint32_t, kBins> bins_{};
  long long n_ = 0;
  double max_us_ = 0;
};

}  // namespace tendril
