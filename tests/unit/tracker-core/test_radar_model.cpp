// GIVEN radar points built by hand WHEN the radar tracking model reads them THEN P_E =
// R_ER (D v) + t_ER, bad points are counted and skipped, scans are served to slices by time, and
// the observation (median D, direction, centroid) and U_E (eq. 5) are the hand-computed ones.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <mmeloc/geometry/calibration.hpp>
#include <mmeloc/geometry/direction.hpp>
#include <vector>

#include "mmeloc/test_support/radar_point.hpp"
#include "mmeloc/tracker/radar_model.hpp"

using mmeloc::radar_driver::RadarPoint;
using mmeloc::tracker::Counters;
using mmeloc::tracker::PointDecision;
using mmeloc::tracker::RadarParams;
using mmeloc::tracker::RadarScanE;
using mmeloc::tracker::RadarTrackingModel;

namespace {
constexpr std::int64_t kMs = 1'000'000;

using mmeloc::test_support::radar_point;
RadarPoint point(float x, float y, float z, float doppler = 0.0f) {
  return radar_point(x, y, z, doppler);
}

Eigen::Isometry3d pad_T_ER() {
  return mmeloc::geometry::load_calibration("config/calibration/pad_default.yaml").T_ER;
}
}  // namespace

TEST(RadarModel, GivenThePadCalibrationWhenAPointOnBoresightIsReadThenPEIsDvPlusTER) {
  RadarTrackingModel m(RadarParams{}, pad_T_ER());
  Counters c;
  const RadarPoint pts[] = {point(0.0f, 0.0f, 3.0f)};
  const RadarScanE* s = m.add_scan(10 * kMs, pts, c);
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->points.size(), 1u);
  // t_ER = (0.06, 0, -0.01) m, R_ER = I.
  EXPECT_NEAR(s->points[0].p_E.x(), 0.06, 1e-6);
  EXPECT_NEAR(s->points[0].p_E.y(), 0.0, 1e-6);
  EXPECT_NEAR(s->points[0].p_E.z(), 2.99, 1e-6);
  EXPECT_NEAR(s->points[0].range_m, 3.0, 1e-6);
  EXPECT_NEAR(s->points[0].v_R.z(), 1.0, 1e-9);
  EXPECT_EQ(s->decisions.decisions[0], PointDecision::kClutter);  // until a box supports it
}

TEST(RadarModel, GivenARotatedExtrinsicWhenReadThenTheRotationAppliesToDv) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  RadarTrackingModel m(RadarParams{}, T);
  Counters c;
  const RadarPoint pts[] = {point(2.0f, 0.0f, 0.0f)};
  const RadarScanE* s = m.add_scan(1, pts, c);
  // R_z(90 deg) (2, 0, 0) = (0, 2, 0); plus t.
  EXPECT_NEAR(s->points[0].p_E.x(), 0.1, 1e-6);
  EXPECT_NEAR(s->points[0].p_E.y(), 2.2, 1e-6);
  EXPECT_NEAR(s->points[0].p_E.z(), 0.3, 1e-6);
}

TEST(RadarModel, GivenBadPointsWhenReadThenEachKindIsCountedAndSkipped) {
  RadarTrackingModel m(RadarParams{}, Eigen::Isometry3d::Identity());
  Counters c;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<RadarPoint> pts = {point(0.1f, 0.2f, 3.0f)};  // good
  RadarPoint p = point(0, 0, 3);
  p.x = nan;
  pts.push_back(p);
  p = point(0, 0, 3);
  p.range = inf;
  pts.push_back(p);
  p = point(0, 0, 3);
  p.doppler = nan;
  pts.push_back(p);
  pts.push_back(point(0, 0, 100.0f));        // beyond max_range_m = 30
  pts.push_back(point(0, 0, 0.1f));          // nearer than min_range_m = 0.3
  pts.push_back(point(0, 0, 3.0f, 500.0f));  // |Doppler| 500 m/s
  p = point(0, 0, 3);
  p.range = 4.0f;  // |xyz| = 3
  pts.push_back(p);
  p = point(0, 0, 3);
  p.snr_db = nan;  // SNR not reported: fine
  pts.push_back(p);
  const RadarScanE* s = m.add_scan(1, pts, c);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(c.radar_points_in, 9u);
  EXPECT_EQ(c.radar_points_non_finite, 3u);
  EXPECT_EQ(c.radar_points_out_of_range, 3u);
  EXPECT_EQ(c.radar_points_inconsistent, 1u);
  ASSERT_EQ(s->points.size(), 2u);
  EXPECT_EQ(s->points[0].index, 0u);
  EXPECT_EQ(s->points[1].index, 8u);
  EXPECT_EQ(s->decisions.decisions[1], PointDecision::kInvalid);
  EXPECT_EQ(s->decisions.decisions[8], PointDecision::kClutter);
}

TEST(RadarModel, GivenScansAt200HzWhenASliceAsksThenTheNearestWithinMaxAgeServes) {
  RadarParams rp;
  rp.max_age_ms = 25.0;
  RadarTrackingModel m(rp, Eigen::Isometry3d::Identity());
  Counters c;
  const RadarPoint pts[] = {point(0, 0, 3)};
  for (int k = 0; k < 4; ++k) m.add_scan((100 + 5 * k) * kMs, pts, c);  // 100, 105, 110, 115 ms
  EXPECT_EQ(m.scan_for(107 * kMs)->stamp_ns, 105 * kMs);
  EXPECT_EQ(m.scan_for(108 * kMs)->stamp_ns, 110 * kMs);  // a scan slightly after the slice
  EXPECT_EQ(m.scan_for(140 * kMs)->stamp_ns, 115 * kMs);  // 25 ms old: still usable
  EXPECT_EQ(m.scan_for(141 * kMs), nullptr);              // too old
  EXPECT_EQ(m.scan_for(74 * kMs), nullptr);               // long before every scan
}

TEST(RadarModel, GivenAScanNotAfterTheNewestWhenAddedThenCountedAndRejected) {
  RadarTrackingModel m(RadarParams{}, Eigen::Isometry3d::Identity());
  Counters c;
  const RadarPoint pts[] = {point(0, 0, 3)};
  ASSERT_NE(m.add_scan(10 * kMs, pts, c), nullptr);
  EXPECT_EQ(m.add_scan(10 * kMs, pts, c), nullptr);
  EXPECT_EQ(m.add_scan(9 * kMs, pts, c), nullptr);
  EXPECT_EQ(c.radar_scans_time_backwards, 2u);
  EXPECT_EQ(m.add_scan(11 * kMs, pts, c)->seq, 2u);
}

TEST(RadarModel, GivenAnObjectsPointsInTwoScansWhenObservedThenMedianRangeCentroidAndUE) {
  RadarTrackingModel m(RadarParams{}, Eigen::Isometry3d::Identity());
  Counters c;
  // Scan 1: three points at ranges 3.0, 3.2, 3.1 on boresight; scan 2: the same moved by
  // (0.1, 0, -0.05) m.
  const RadarPoint s1[] = {point(0, 0, 3.0f), point(0, 0, 3.2f), point(0, 0, 3.1f)};
  const RadarPoint s2[] = {point(0.1f, 0, 2.95f), point(0.1f, 0, 3.15f), point(0.1f, 0, 3.05f)};
  const RadarScanE* a = m.add_scan(1 * kMs, s1, c);
  const auto oa = RadarTrackingModel::observe(*a, std::vector<std::uint32_t>{0, 1, 2});
  const RadarScanE* b = m.add_scan(6 * kMs, s2, c);
  const auto ob = RadarTrackingModel::observe(*b, std::vector<std::uint32_t>{0, 1, 2});
  EXPECT_NEAR(oa.D_m, 3.1, 1e-6);
  EXPECT_EQ(oa.count, 3u);
  EXPECT_NEAR(oa.centroid_E.z(), 3.1, 1e-6);
  EXPECT_NEAR(oa.v_R.z(), 1.0, 1e-9);
  const Eigen::Vector3d U_E = ob.centroid_E - oa.centroid_E;  // eq. 5
  EXPECT_NEAR(U_E.x(), 0.1, 1e-6);
  EXPECT_NEAR(U_E.y(), 0.0, 1e-6);
  EXPECT_NEAR(U_E.z(), -0.05, 1e-6);
  EXPECT_EQ(ob.seq, oa.seq + 1);
}
