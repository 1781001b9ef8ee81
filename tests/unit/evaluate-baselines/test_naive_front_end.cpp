// GIVEN the detection-free front end of the "GAJO without CCT" ablation WHEN fed event slices and
// radar scans with hand-computed means THEN the event observation is the mean pixel of all events,
// the radar observation the centroid of the latest fresh scan's moving points, and nothing else.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mmeloc/evaluate/naive_front_end.hpp"
#include "mmeloc/test_support/radar_point.hpp"

using namespace mmeloc;
using evaluate::NaiveFrontEnd;
using evaluate::NaiveFrontEndParams;
using event_driver::Event;
using radar_driver::RadarPoint;

namespace {
constexpr std::int64_t kMs = 1'000'000;

Event ev(std::uint16_t x, std::uint16_t y) { return Event{0, x, y, 1}; }

RadarPoint pt(float x, float y, float z, float doppler) {
  return test_support::radar_point(x, y, z, doppler);
}

NaiveFrontEndParams params3() {
  NaiveFrontEndParams p;
  p.min_events = 3;
  return p;
}
}  // namespace

TEST(NaiveFrontEnd, GivenThreeEventsThenMeanPixelAndStampAndTrackId) {
  NaiveFrontEnd fe(params3());
  const std::vector<Event> events{ev(10, 20), ev(20, 40), ev(30, 60)};
  const auto m = fe.feed_events(events, 123 * kMs);
  ASSERT_TRUE(m.has_value());
  EXPECT_TRUE(m->has_event);
  EXPECT_DOUBLE_EQ(m->x_px.x(), 20.0);
  EXPECT_DOUBLE_EQ(m->x_px.y(), 40.0);
  EXPECT_FALSE(m->has_radar);  // no scan fed
  EXPECT_FALSE(m->has_U);
  EXPECT_EQ(m->stamp_ns, 123 * kMs);
  EXPECT_EQ(m->track_id, 1u);
}

TEST(NaiveFrontEnd, GivenOutlyingEventThenItIsAveragedInNotFiltered) {
  // No detection: an event far from the others still moves the mean. (0,0),(0,0),(0,0),(400,200)
  // -> (100, 50).
  NaiveFrontEnd fe(params3());
  const std::vector<Event> events{ev(0, 0), ev(0, 0), ev(0, 0), ev(400, 200)};
  const auto m = fe.feed_events(events, 1 * kMs);
  ASSERT_TRUE(m.has_value());
  EXPECT_DOUBLE_EQ(m->x_px.x(), 100.0);
  EXPECT_DOUBLE_EQ(m->x_px.y(), 50.0);
}

TEST(NaiveFrontEnd, GivenFewerThanMinEventsAndNoRadarThenNullopt) {
  NaiveFrontEnd fe(params3());
  const std::vector<Event> events{ev(10, 20), ev(20, 40)};
  EXPECT_FALSE(fe.feed_events(events, 1 * kMs).has_value());
  EXPECT_FALSE(fe.feed_events({}, 2 * kMs).has_value());
}

TEST(NaiveFrontEnd, GivenMovingAndStaticPointsThenCentroidOfMovingOnly) {
  // Moving (0,0,3) and (0,4,3) -> c_R = (0,2,3), |c_R| = sqrt(13); the static point at (50,50,50)
  // would pull the centroid far away if it were kept.
  NaiveFrontEnd fe(params3());
  const std::vector<RadarPoint> scan{pt(0, 0, 3, 0.5f), pt(0, 4, 3, -0.3f), pt(50, 50, 50, 0.0f)};
  fe.feed_radar(100 * kMs, scan);
  const std::vector<Event> few{ev(1, 1)};  // below min_events: radar alone
  const auto m = fe.feed_events(few, 110 * kMs);
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->has_event);
  ASSERT_TRUE(m->has_radar);
  EXPECT_NEAR(m->D_m, std::sqrt(13.0), 1e-12);
  EXPECT_NEAR(m->v_R.x(), 0.0, 1e-12);
  EXPECT_NEAR(m->v_R.y(), 2.0 / std::sqrt(13.0), 1e-12);
  EXPECT_NEAR(m->v_R.z(), 3.0 / std::sqrt(13.0), 1e-12);
  EXPECT_EQ(m->radar_stamp_ns, 100 * kMs);
  EXPECT_FALSE(m->has_U);
  EXPECT_EQ(m->stamp_ns, 110 * kMs);
  EXPECT_EQ(m->track_id, 1u);
}

TEST(NaiveFrontEnd, GivenDopplerJustAboveAndBelowThresholdThenOnlyAboveKept) {
  // static_doppler_mps 0.05: (0,0,2) at 0.06 m/s is moving, (0,0,8) at 0.04 m/s is clutter -> D 2.
  NaiveFrontEnd fe(params3());
  const std::vector<RadarPoint> scan{pt(0, 0, 2, 0.06f), pt(0, 0, 8, 0.04f)};
  fe.feed_radar(0, scan);
  const auto m = fe.feed_events({}, 10 * kMs);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(m->D_m, 2.0, 1e-6);
}

TEST(NaiveFrontEnd, GivenNonFiniteCoordinateThenPointSkipped) {
  // (NaN,0,3) and (0,inf,3) moving but not finite; only (0,0,4) counts -> D 4, v_R (0,0,1).
  NaiveFrontEnd fe(params3());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<RadarPoint> scan{pt(nan, 0, 3, 1.0f), pt(0, inf, 3, 1.0f), pt(0, 0, 4, 1.0f)};
  fe.feed_radar(0, scan);
  const auto m = fe.feed_events({}, 10 * kMs);
  ASSERT_TRUE(m.has_value());
  ASSERT_TRUE(m->has_radar);
  EXPECT_TRUE(std::isfinite(m->D_m));
  EXPECT_NEAR(m->D_m, 4.0, 1e-12);
  EXPECT_TRUE(m->v_R.isApprox(Eigen::Vector3d(0, 0, 1)));
}

TEST(NaiveFrontEnd, GivenScanOlderThanMaxAgeThenNotUsed) {
  NaiveFrontEnd fe(params3());  // radar_max_age_ns 100 ms
  const std::vector<RadarPoint> scan{pt(0, 0, 3, 1.0f)};
  fe.feed_radar(0, scan);
  const auto at_limit = fe.feed_events({}, 100 * kMs);  // exactly the max age: still used
  ASSERT_TRUE(at_limit.has_value());
  EXPECT_TRUE(at_limit->has_radar);
  EXPECT_FALSE(fe.feed_events({}, 100 * kMs + 1).has_value());  // 1 ns too old

  // With events, the slice still gives a measurement, but without radar.
  const std::vector<Event> events{ev(1, 2), ev(1, 2), ev(1, 2)};
  const auto m = fe.feed_events(events, 200 * kMs);
  ASSERT_TRUE(m.has_value());
  EXPECT_TRUE(m->has_event);
  EXPECT_FALSE(m->has_radar);
}

TEST(NaiveFrontEnd, GivenLaterScanWithOnlyStaticPointsThenRadarCleared) {
  NaiveFrontEnd fe(params3());
  const std::vector<RadarPoint> moving{pt(0, 0, 3, 1.0f)};
  const std::vector<RadarPoint> still{pt(1, 1, 5, 0.0f), pt(2, 1, 5, 0.01f)};
  fe.feed_radar(0, moving);
  ASSERT_TRUE(fe.feed_events({}, 10 * kMs).has_value());  // the first scan is fresh
  fe.feed_radar(20 * kMs, still);
  // The first scan would still be within 100 ms of 30 ms, but it has been replaced.
  EXPECT_FALSE(fe.feed_events({}, 30 * kMs).has_value());
  fe.feed_radar(40 * kMs, {});  // an empty scan likewise
  fe.feed_radar(50 * kMs, moving);
  fe.feed_radar(60 * kMs, {});
  EXPECT_FALSE(fe.feed_events({}, 70 * kMs).has_value());
}

TEST(NaiveFrontEnd, GivenNewerScanThenItReplacesTheOlder) {
  NaiveFrontEnd fe(params3());
  const std::vector<RadarPoint> first{pt(0, 0, 3, 1.0f)};
  const std::vector<RadarPoint> second{pt(0, 0, 6, 1.0f)};
  fe.feed_radar(0, first);
  fe.feed_radar(50 * kMs, second);
  const auto m = fe.feed_events({}, 60 * kMs);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(m->D_m, 6.0, 1e-12);
  EXPECT_EQ(m->radar_stamp_ns, 50 * kMs);
}

TEST(NaiveFrontEnd, GivenCentroidAtOriginThenNoRadar) {
  // (0,0,1) and (0,0,-1) average to the origin: no direction, so no radar observation.
  NaiveFrontEnd fe(params3());
  const std::vector<RadarPoint> scan{pt(0, 0, 1, 1.0f), pt(0, 0, -1, 1.0f)};
  fe.feed_radar(0, scan);
  EXPECT_FALSE(fe.feed_events({}, 10 * kMs).has_value());
}

TEST(NaiveFrontEnd, GivenBothModalitiesThenOneMeasurementCarriesBoth) {
  NaiveFrontEnd fe;  // default min_events 30
  std::vector<Event> events(30, ev(100, 200));
  const std::vector<RadarPoint> scan{pt(3, 0, 4, -2.0f)};
  fe.feed_radar(5 * kMs, scan);
  const auto m = fe.feed_events(events, 20 * kMs);
  ASSERT_TRUE(m.has_value());
  EXPECT_TRUE(m->has_event);
  EXPECT_TRUE(m->has_radar);
  EXPECT_DOUBLE_EQ(m->x_px.x(), 100.0);
  EXPECT_DOUBLE_EQ(m->x_px.y(), 200.0);
  EXPECT_NEAR(m->D_m, 5.0, 1e-12);
  EXPECT_TRUE(m->v_R.isApprox(Eigen::Vector3d(0.6, 0, 0.8)));
  events.pop_back();  // 29 < 30: event observation gone
  const auto r = fe.feed_events(events, 21 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->has_event);
  EXPECT_TRUE(r->has_radar);
}
