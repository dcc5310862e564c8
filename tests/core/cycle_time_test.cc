// Cycle-time statistics in constant memory against the sorted samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/alloc/alloc_counter.h"
#include "core/loop/cycle_time_histogram.h"
#include "core/loop/run_metrics.h"

namespace tendril {
namespace {

TEST(CycleTimeHistogram, PercentilesMatchTheSortedSamplesWithinOneBin) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> cycle(std::log(20.0), 0.6);  // about 20 us, long tail
  std::vector<double> samples;
  CycleTimeHistogram h;
  for (int i = 0; i < 200000; ++i) {
    const double us = cycle(rng);
    samples.push_back(us);
    h.Add(us);
  }
  const CycleTimeStats exact = SummarizeCycleTimes(&samples);
  const CycleTimeStats got = h.Summary();
  EXPECT_EQ(h.count(), 200000);
  EXPECT_EQ(got.max_us, exact.max_us);
  // The bin's upper edge: never below, at most one bin (0.5 %) above.
  EXPECT_GE(got.p99_us, exact.p99_us);
  EXPECT_LE(got.p99_us, exact.p99_us * CycleTimeHistogram::kRatio);
  EXPECT_GE(got.median_us, exact.median_us * (1 - 1e-12));
  EXPECT_LE(got.median_us, exact.median_us * CycleTimeHistogram::kRatio);
}

TEST(CycleTimeHistogram, EmptyOddAndOutOfRangeSamples) {
  CycleTimeHistogram h;
  EXPECT_EQ(h.Summary().median_us, 0.0);
  EXPECT_EQ(h.Summary().max_us, 0.0);
  h.Add(-1.0);
  h.Add(std::numeric_limits<double>::quiet_NaN());
  h.Add(0.0);
  h.Add(1e12);  // beyond the last bin: counted there, the maximum stays exact
  const CycleTimeStats st = h.Summary();
  EXPECT_EQ(h.count(), 4);
  EXPECT_EQ(st.max_us, 1e12);
  EXPECT_LE(st.median_us, CycleTimeHistogram::kMinUs);
  EXPECT_TRUE(std::isfinite(st.p99_us));
}

TEST(CycleTimeHistogram, AccountingNeverAllocatesHoweverLongTheRun) {
  CycleTimeHistogram h;
  const long long before = AllocationCount();
  for (int i = 0; i < 3'000'000; ++i) h.Add(10.0 + (i % 1000) * 0.01);  // 50 min at 1 kHz
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_NEAR(h.Summary().median_us, 15.0, 15.0 * 0.006);
}

}  // namespace
}  // namespace tendril
