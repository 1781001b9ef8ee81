// GIVEN radar scans with a drone's cluster among scattered noise points and a one-scan multipath
// pair WHEN the radar-only baseline runs THEN clusters are the hand-linked ones and the track
// follows the drone, not the noise.
#include <gtest/gtest.h>

#include <random>

#include "mmeloc/evaluate/radar_cluster_tracker.hpp"

using namespace mmeloc::evaluate;

TEST(ClusterPoints, GivenChainAndIsolatedPointThenSingleLinkageClusters) {
  // 0 - 0.1 - 0.35 chain (gaps 0.1 and 0.25 < 0.3) is one cluster; (5,5,5) alone is dropped.
  const auto c = cluster_points({{0, 0, 0}, {0.1, 0, 0}, {0.35, 0, 0}, {5, 5, 5}}, 0.3, 2);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].points, 3);
  EXPECT_TRUE(c[0].centroid.isApprox(Eigen::Vector3d(0.15, 0, 0)));
}

TEST(RadarClusterTracker, GivenDroneAmongNoiseThenTrackFollowsTheDrone) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> room(-3.0, 3.0), scatter(-0.08, 0.08);
  RadarClusterTracker tracker(RadarClusterParams{});
  const Eigen::Vector3d p0{-0.3, 0.2, 3.5}, vel{0.4, -0.2, -0.1};
  double worst = 0;
  int tracked = 0;
  for (int k = 0; k < 400; ++k) {  // 2 s at 200 Hz
    const double t = k * 0.005;
    const Eigen::Vector3d drone = p0 + vel * t;
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 6; ++i) pts.push_back(drone + Eigen::Vector3d(scatter(rng), scatter(rng), scatter(rng)));
    for (int i = 0; i < 15; ++i) pts.push_back({room(rng), room(rng), 3.0 + room(rng)});
    if (k == 200) {  // a multipath pair 1.5 m behind the drone, one scan only
      pts.push_back(drone + Eigen::Vector3d(0, 0, 1.5));
      pts.push_back(drone + Eigen::Vector3d(0.05, 0, 1.5));
    }
    const auto p = tracker.feed(static_cast<std::int64_t>(t * 1e9), pts);
    if (p && k >= 50) {
      ++tracked;
      worst = std::max(worst, (*p - drone).norm());
    }
  }
  EXPECT_EQ(tracked, 350);
  EXPECT_LT(worst, 0.08) << "worst error " << worst << " m";
}
