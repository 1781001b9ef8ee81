// GIVEN hand-made trajectories and error sets WHEN aligned and summarised THEN the statistics equal
// the values worked out by hand, alignment follows the stamps (not the order), and estimates the
// truth cannot bracket are counted, not scored.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mmeloc/evaluation/json.hpp"
#include "mmeloc/evaluation/metrics.hpp"

using namespace mmeloc::evaluation;

namespace {
constexpr std::int64_t kMs = 1'000'000;
TimedPosition at(std::int64_t ms, double x, double y, double z) { return {ms * kMs, {x, y, z}}; }
}  // namespace

TEST(Percentile, GivenFourValuesThenLinearInterpolationBetweenRanks) {
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0.5), 2.5);  // rank 1.5
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0.9), 3.7);  // rank 2.7
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0.0);
}

TEST(ErrorStats, GivenThreeErrorsThenHandComputedSummary) {
  // norms 5, 1, 2
  const ErrorStats s = error_stats({{3, 4, 0}, {0, 0, 1}, {0, 0, -2}});
  EXPECT_EQ(s.count, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.p90, 4.4);  // sorted 1, 2, 5; rank 1.8
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(s.mean_abs_axis.x(), 1.0);
  EXPECT_DOUBLE_EQ(s.mean_abs_axis.y(), 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.mean_abs_axis.z(), 1.0);
  EXPECT_DOUBLE_EQ(s.rmse_axis.x(), std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(s.rmse_axis.y(), std::sqrt(16.0 / 3.0));
  EXPECT_DOUBLE_EQ(s.rmse_axis.z(), std::sqrt(5.0 / 3.0));
  const auto j = to_json(s);
  EXPECT_DOUBLE_EQ(j.at("mean_error_m").get<double>(), 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(j.at("p90_error_m").get<double>(), 4.4);
  EXPECT_DOUBLE_EQ(j.at("max_error_m").get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j.at("median_error_m").get<double>(), 2.0);
  EXPECT_EQ(j.at("count").get<int>(), 3);
}

TEST(Align, GivenEstimatesBetweenTruthSamplesThenTruthIsInterpolatedAtTheirStamps) {
  const Trajectory truth{at(0, 0, 0, 0), at(10, 1, 0, 0), at(20, 1, 2, 0)};
  const Trajectory est{at(5, 0.5, 0.1, 0), at(15, 1, 1, 0.3), at(20, 1, 2, 0), at(25, 9, 9, 9),
                       at(-1, 9, 9, 9)};
  const Alignment a = align(est, truth);
  ASSERT_EQ(a.pairs.size(), 3u);
  EXPECT_EQ(a.unaligned, 2u);  // 25 ms after the last sample, -1 ms before the first
  EXPECT_TRUE(a.pairs[0].truth.isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(a.pairs[1].truth.isApprox(Eigen::Vector3d(1, 1, 0)));
  const ErrorStats s = trajectory_error(a);
  EXPECT_NEAR(s.mean, (0.1 + 0.3 + 0.0) / 3.0, 1e-12);
  EXPECT_NEAR(s.max, 0.3, 1e-12);
}

TEST(Align, GivenGapLongerThanTheLimitThenEstimatesInItAreUnaligned) {
  const Trajectory truth{at(0, 0, 0, 0), at(100, 1, 0, 0)};
  EXPECT_EQ(align({at(50, 0.5, 0, 0)}, truth, {.max_gap_s = 0.05}).unaligned, 1u);
  EXPECT_EQ(align({at(50, 0.5, 0, 0)}, truth, {.max_gap_s = 0.2}).pairs.size(), 1u);
}

TEST(Align, GivenTruthNotIncreasingThenInvalidArgument) {
  EXPECT_THROW(align({}, {at(10, 0, 0, 0), at(10, 1, 0, 0)}), std::invalid_argument);
}

// A drone at constant velocity v: an estimate that lags the truth by 10 ms, stamped at its own
// time, is off by exactly |v| x 10 ms wherever it falls between the 5 ms truth samples; given in
// reverse order the result is the same (alignment is by stamp, not by order).
TEST(Align, GivenShiftedAndResampledCopyThenErrorIsSpeedTimesShift) {
  const Eigen::Vector3d v{0.3, -0.4, 1.2};  // |v| = 1.3 m/s
  auto line = [&](double t_s) -> Eigen::Vector3d { return Eigen::Vector3d(1, 2, 3) + v * t_s; };
  Trajectory truth, est;
  for (int k = 0; k <= 400; ++k) truth.push_back({k * 5 * kMs, line(k * 0.005)});
  for (int k = 0; k < 300; ++k) {
    const std::int64_t stamp = 20 * kMs + k * 3 * kMs + 1234;  // 3 ms outputs, not on the grid
    est.push_back({stamp, line(static_cast<double>(stamp) * 1e-9 - 0.010)});
  }
  const ErrorStats s = trajectory_error(align(est, truth));
  EXPECT_EQ(s.count, 300u);
  EXPECT_NEAR(s.mean, 1.3 * 0.010, 1e-9);
  EXPECT_NEAR(s.max, 1.3 * 0.010, 1e-9);
  std::reverse(est.begin(), est.end());
  EXPECT_NEAR(trajectory_error(align(est, truth)).mean, 1.3 * 0.010, 1e-9);
}
