// GIVEN hand-built event sequences WHEN filtered by the SAE similarity-informed filter THEN each
// event's fate follows the paper's rules (§4.1.2): t_l on every event, t_r (and retention) only
// outside T_k or on a polarity change, and retention only with a neighbour younger than T_n.
#include <gtest/gtest.h>

#include "mmeloc/tracker/sae_filter.hpp"

using mmeloc::tracker::EventFilterResult;
using mmeloc::tracker::SaeFilter;
using mmeloc::tracker::SaeParams;

namespace {
constexpr int kOn = 1, kOff = 0;

SaeFilter make_filter() {
  SaeParams p;
  p.T_k_us = 1000;
  p.T_n_us = 2000;
  return SaeFilter(p, 32, 24);
}
}  // namespace

TEST(SaeFilter, GivenIsolatedEventWhenFilteredThenDroppedAsNoiseButRecorded) {
  SaeFilter f = make_filter();
  EXPECT_EQ(f.process(100, 10, 10, kOn), EventFilterResult::kNoise);
  // It updated both of its SAE's timestamps (it was no burst), the other polarity untouched.
  EXPECT_EQ(f.t_l(10, 10, kOn), 100);
  EXPECT_EQ(f.t_r(10, 10, kOn), 100);
  EXPECT_EQ(f.t_l(10, 10, kOff), SaeFilter::kNever);
}

TEST(SaeFilter, GivenNeighbourWithinTnWhenFilteredThenKept) {
  SaeFilter f = make_filter();
  EXPECT_EQ(f.process(0, 11, 10, kOn), EventFilterResult::kNoise);  // first of the pair
  EXPECT_EQ(f.process(500, 10, 10, kOn), EventFilterResult::kKept);
  // Diagonal neighbours count (8-neighbourhood).
  EXPECT_EQ(f.process(600, 9, 9, kOn), EventFilterResult::kKept);
}

TEST(SaeFilter, GivenNeighbourExactlyTnOldWhenFilteredThenDroppedAndOneMicrosecondYoungerKept) {
  SaeFilter f = make_filter();
  f.process(0, 5, 5, kOn);
  EXPECT_EQ(f.process(2000, 6, 5, kOn), EventFilterResult::kNoise);  // 2000 us is not < T_n
  SaeFilter g = make_filter();
  g.process(0, 5, 5, kOn);
  EXPECT_EQ(g.process(1999, 6, 5, kOn), EventFilterResult::kKept);
}

TEST(SaeFilter, GivenNeighbourTwoPixelsAwayWhenFilteredThenNoSupport) {
  SaeFilter f = make_filter();
  f.process(0, 12, 10, kOn);
  EXPECT_EQ(f.process(10, 10, 10, kOn), EventFilterResult::kNoise);
}

TEST(SaeFilter, GivenOwnPixelEarlierWhenFilteredThenItIsNoNeighbour) {
  SaeFilter f = make_filter();
  f.process(0, 10, 10, kOff);
  // Same pixel, other polarity 100 us later: updates t_r but has no neighbour.
  EXPECT_EQ(f.process(100, 10, 10, kOn), EventFilterResult::kNoise);
}

TEST(SaeFilter, GivenSamePolarityBurstWithinTkWhenFilteredThenOnlyTheFirstKept) {
  SaeFilter f = make_filter();
  f.process(50, 11, 10, kOn);  // neighbour activity that keeps supporting the pixel
  EXPECT_EQ(f.process(100, 10, 10, kOn), EventFilterResult::kKept);
  f.process(250, 11, 10, kOn);
  EXPECT_EQ(f.process(300, 10, 10, kOn), EventFilterResult::kBurst);  // 200 us after the last
  EXPECT_EQ(f.process(900, 10, 10, kOn), EventFilterResult::kBurst);  // 600 us after the last
  // t_l follows every event, t_r stayed at the burst's first event.
  EXPECT_EQ(f.t_l(10, 10, kOn), 900);
  EXPECT_EQ(f.t_r(10, 10, kOn), 100);
  // 1000 us after the previous event (900): outside T_k (not within [t - T_k, t)), kept again.
  f.process(1800, 11, 10, kOn);
  EXPECT_EQ(f.process(1900, 10, 10, kOn), EventFilterResult::kKept);
  EXPECT_EQ(f.t_r(10, 10, kOn), 1900);
}

TEST(SaeFilter, GivenOtherPolarityWithinTkWhenFilteredThenKept) {
  SaeFilter f = make_filter();
  f.process(0, 11, 10, kOn);
  EXPECT_EQ(f.process(100, 10, 10, kOn), EventFilterResult::kKept);
  // A blade's trailing edge: OFF right after ON at the same pixel updates t_r of the OFF SAE.
  EXPECT_EQ(f.process(200, 10, 10, kOff), EventFilterResult::kKept);
  EXPECT_EQ(f.process(300, 10, 10, kOn), EventFilterResult::kKept);
  EXPECT_EQ(f.t_r(10, 10, kOff), 200);
  EXPECT_EQ(f.t_r(10, 10, kOn), 300);
}

TEST(SaeFilter, GivenNeighbourOfOtherPolarityWhenFilteredThenItSupports) {
  SaeFilter f = make_filter();
  f.process(0, 10, 11, kOff);
  EXPECT_EQ(f.process(100, 10, 10, kOn), EventFilterResult::kKept);
}

TEST(SaeFilter, GivenCornerPixelsWhenFilteredThenNoOutOfBoundsNeighbours) {
  SaeFilter f = make_filter();
  EXPECT_EQ(f.process(0, 0, 0, kOn), EventFilterResult::kNoise);
  EXPECT_EQ(f.process(10, 1, 1, kOn), EventFilterResult::kKept);
  EXPECT_EQ(f.process(20, 31, 23, kOn), EventFilterResult::kNoise);
  EXPECT_EQ(f.process(30, 30, 22, kOff), EventFilterResult::kKept);
}

TEST(SaeFilter, GivenTimesAcrossTheInternalRebaseWhenFilteredThenRulesAndTimesHold) {
  SaeFilter f = make_filter();
  const std::int64_t t0 = 1'700'000'000'000'000;  // [us] a wall-clock-like pad time
  f.process(t0, 5, 5, kOn);
  EXPECT_EQ(f.process(t0 + 10, 6, 5, kOn), EventFilterResult::kKept);
  // Past the 2^30 us after which the stored 32-bit times are rebased.
  const std::int64_t t1 = t0 + (std::int64_t{1} << 30) + 5;
  EXPECT_EQ(f.process(t1, 7, 5, kOn), EventFilterResult::kNoise);  // old neighbours are old
  EXPECT_EQ(f.process(t1 + 20, 6, 5, kOn), EventFilterResult::kKept);
  EXPECT_EQ(f.t_l(7, 5, kOn), t1);
  EXPECT_EQ(f.t_l(6, 5, kOn), t1 + 20);
  // The first event is ~18 min old: its stored time is clamped to "never" or kept exactly.
  const std::int64_t first = f.t_l(5, 5, kOn);
  EXPECT_TRUE(first == t0 || first == SaeFilter::kNever);
}

TEST(SaeFilter, GivenResetWhenFilteredAgainThenNothingIsRemembered) {
  SaeFilter f = make_filter();
  f.process(0, 5, 5, kOn);
  f.reset();
  EXPECT_EQ(f.t_l(5, 5, kOn), SaeFilter::kNever);
  EXPECT_EQ(f.process(10, 6, 5, kOn), EventFilterResult::kNoise);
}
