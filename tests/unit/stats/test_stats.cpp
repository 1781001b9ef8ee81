// Percentiles and rates against values computed by hand from the recorded data.
#include "mmeloc/stats/stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

using mmeloc::stats::LatencyHistogram;
using mmeloc::stats::RateMeter;

TEST(LatencyHistogram, GivenSmallExactValuesThenPercentilesAreExactNearestRank) {
  LatencyHistogram h;
  for (std::uint64_t v = 1; v <= 100; ++v) h.record(v);  // below 128: one bucket per value
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.min(), 1u);
  EXPECT_EQ(h.max(), 100u);
  EXPECT_DOUBLE_EQ(h.mean(), 50.5);
  EXPECT_EQ(h.percentile(0.5), 50u);
  EXPECT_EQ(h.percentile(0.99), 99u);
  EXPECT_EQ(h.percentile(1.0), 100u);
  EXPECT_EQ(h.percentile(0.0), 1u);
}

TEST(LatencyHistogram, GivenWideRandomValuesThenPercentilesWithinRelativeBucketError) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(12.0, 1.5);  // ~ 160 us median, long tail
  std::vector<std::uint64_t> values;
  LatencyHistogram h;
  for (int i = 0; i < 20000; ++i) {
    const auto v = static_cast<std::uint64_t>(dist(rng));
    values.push_back(v);
    h.record(v);
  }
  std::sort(values.begin(), values.end());
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    const double exact = static_cast<double>(values[rank - 1]);
    const double got = static_cast<double>(h.percentile(q));
    EXPECT_GE(got, exact) << q;  // reports the bucket's upper bound
    EXPECT_LE(got, exact * (1.0 + 1.0 / LatencyHistogram::kSubBuckets) + 1.0) << q;
  }
}

TEST(LatencyHistogram, GivenTwoHistogramsWhenMergedThenEqualsOneWithAllValues) {
  LatencyHistogram a, b, all;
  for (std::uint64_t v = 0; v < 1000; v += 3) (v % 2 ? a : b).record(v * 1000), all.record(v * 1000);
  a.merge(b);
  EXPECT_EQ(a.count(), all.count());
  EXPECT_EQ(a.percentile(0.9), all.percentile(0.9));
  EXPECT_EQ(a.max(), all.max());
  EXPECT_EQ(a.min(), all.min());
}

TEST(RateMeter, GivenSteadyStreamThenRateIsCountOverWindow) {
  RateMeter m(1'000'000'000, 10);
  // 1 kHz for 3 s: 1 ms spacing.
  for (std::int64_t t = 0; t < 3'000'000'000; t += 1'000'000) m.add(t);
  EXPECT_NEAR(m.rate(2'999'999'999), 1000.0, 1.0);
  EXPECT_EQ(m.total(), 3000u);
}

TEST(RateMeter, GivenSilenceLongerThanWindowThenRateIsZero) {
  RateMeter m(1'000'000'000, 10);
  for (std::int64_t t = 0; t < 500'000'000; t += 1'000'000) m.add(t, 2);
  EXPECT_GT(m.rate(600'000'000), 0.0);
  EXPECT_DOUBLE_EQ(m.rate(5'000'000'000), 0.0);
}

TEST(ProcessUsage, GivenThisProcessThenResidentMemoryIsPositiveAndCpuGrowsWithWork) {
  const auto before = mmeloc::stats::read_process_usage();
  EXPECT_GT(before.rss_bytes, 0u);
  EXPECT_GE(before.peak_rss_bytes, before.rss_bytes);
  volatile double x = 0;
  const auto t0 = mmeloc::stats::monotonic_ns();
  while (mmeloc::stats::monotonic_ns() - t0 < 200'000'000) x = x + 1.0;  // 0.2 s of CPU work
  const auto after = mmeloc::stats::read_process_usage();
  EXPECT_GT(after.cpu_seconds, before.cpu_seconds);
}
