// GIVEN event boxes and radar points in E placed by hand WHEN aligned THEN points near a box's
// ray (and inside its angular extent) are aligned with it, the nearest cluster along the ray
// wins over multipath ghosts behind it, and boxes and points without partners are left alone.
#include <gtest/gtest.h>

#include <mmeloc/geometry/calibration.hpp>
#include <vector>

#include "mmeloc/tracker/alignment.hpp"

using mmeloc::geometry::PinholeCamera;
using mmeloc::tracker::AlignmentParams;
using mmeloc::tracker::Box;
using mmeloc::tracker::BoxAlignment;
using mmeloc::tracker::ConsistencyAlignment;
using mmeloc::tracker::RadarPointE;
using mmeloc::tracker::RadarScanE;

namespace {
PinholeCamera pad_camera() {
  return PinholeCamera(
      mmeloc::geometry::load_calibration("config/calibration/pad_default.yaml").camera);
}

RadarScanE scan_of(const std::vector<Eigen::Vector3d>& points_E) {
  RadarScanE s;
  for (std::size_t i = 0; i < points_E.size(); ++i) {
    RadarPointE p;
    p.p_E = points_E[i];
    p.range_m = points_E[i].norm();
    p.v_R = points_E[i].normalized();
    p.index = static_cast<std::uint32_t>(i);
    s.points.push_back(p);
  }
  return s;
}

// The point at depth z on the ray through pixel (u, v) (fx = fy = 1471.9, c = (640, 360)).
Eigen::Vector3d on_ray(double u, double v, double z) {
  return {(u - 640.0) / 1471.9 * z, (v - 360.0) / 1471.9 * z, z};
}
}  // namespace

TEST(Alignment, GivenAPointOnTheBoxRayAndOneFarOffWhenAlignedThenOnlyTheFirstIsTheBoxs) {
  const ConsistencyAlignment a(AlignmentParams{}, pad_camera());
  const Box boxes[] = {Box::from_centre(800, 300, 120, 90)};
  // On the ray at 3 m, and 1.5 m to the side of it at the same depth.
  const RadarScanE scan =
      scan_of({on_ray(800, 300, 3.0), on_ray(800, 300, 3.0) + Eigen::Vector3d(1.5, 0, 0)});
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, scan, out, owner);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_TRUE(out[0].supported());
  EXPECT_EQ(out[0].points, (std::vector<std::uint32_t>{0}));
  EXPECT_NEAR(out[0].score, 1.0, 1e-6);  // exactly on the ray
  EXPECT_EQ(owner, (std::vector<int>{0, -1}));
}

TEST(Alignment, GivenAPointNearTheRayButOutsideTheBoxAngleWhenAlignedThenRejected) {
  // At 10 m the perpendicular gate is 0.2 + 0.05 x 10 = 0.7 m, so 0.6 m to the side passes it;
  // but that is 3.4 deg off the ray, while the 40 x 40 px box's half-diagonal spans 1.1 deg
  // (28.3 px / 1471.9 px), 2.1 deg with a 1 deg margin.
  AlignmentParams p;
  p.angle_margin_deg = 1.0;
  const ConsistencyAlignment a(p, pad_camera());
  const Box boxes[] = {Box::from_centre(640, 360, 40, 40)};
  const RadarScanE scan = scan_of({Eigen::Vector3d(0.6, 0.0, 10.0)});
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, scan, out, owner);
  EXPECT_FALSE(out[0].supported());
  EXPECT_EQ(owner[0], -1);
}

// GIVEN a large drone's box at 5.5 m (an M30T: 170 x 200 px, its rotor tips ~0.6 m off the
//       centre) and a radar point 0.6 m to the side of the box's ray, inside the box
// WHEN aligned  THEN aligned: the range-only gate (0.2 + 0.05 x 5.5 = 0.475 m) would refuse it,
//      the box's own cone (half-diagonal 131 px = 5.1 deg, + 5 deg margin: 0.98 m) admits it
TEST(Alignment, GivenALargeBoxAndAPointInsideItBeyondTheRangeGateWhenAlignedThenAligned) {
  const ConsistencyAlignment a(AlignmentParams{}, pad_camera());
  const Box boxes[] = {Box::from_centre(640, 360, 170, 200)};
  const RadarScanE scan = scan_of({Eigen::Vector3d(0.6, 0.0, 5.5)});
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, scan, out, owner);
  ASSERT_TRUE(out[0].supported());
  EXPECT_EQ(owner[0], 0);
}

TEST(Alignment, GivenABoxWithNoPointNearItsRayWhenAlignedThenUnsupported) {
  const ConsistencyAlignment a(AlignmentParams{}, pad_camera());
  const Box boxes[] = {Box::from_centre(200, 200, 60, 60), Box::from_centre(1000, 500, 60, 60)};
  const RadarScanE scan = scan_of({on_ray(1000, 500, 4.0)});
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, scan, out, owner);
  EXPECT_FALSE(out[0].supported());  // shadow / indicator light: no echo
  EXPECT_TRUE(out[1].supported());
  EXPECT_EQ(owner[0], 1);
}

TEST(Alignment, GivenAMultipathGhostBehindTheDroneWhenAlignedThenOnlyTheNearestClusterKept) {
  const ConsistencyAlignment a(AlignmentParams{}, pad_camera());
  const Box boxes[] = {Box::from_centre(700, 400, 150, 120)};
  // Drone points at 3.0 and 3.2 m, a ghost along the same ray at 4.5 m (longer path).
  const RadarScanE scan =
      scan_of({on_ray(700, 400, 4.5), on_ray(700, 400, 3.0), on_ray(705, 398, 3.2)});
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, scan, out, owner);
  ASSERT_TRUE(out[0].supported());
  EXPECT_EQ(out[0].points, (std::vector<std::uint32_t>{1, 2}));  // nearest first
  EXPECT_EQ(owner, (std::vector<int>{-1, 0, 0}));
}

TEST(Alignment, GivenAPointWithinTwoBoxesGatesWhenAlignedThenTheRelativelyNearerBoxGetsIt) {
  const ConsistencyAlignment a(AlignmentParams{}, pad_camera());
  const Box boxes[] = {Box::from_centre(600, 360, 200, 200), Box::from_centre(700, 360, 200, 200)};
  // At 2 m: 40 px right of box 0's centre (5.4 cm), 60 px left of box 1's (8.2 cm).
  const RadarScanE scan = scan_of({on_ray(640, 360, 2.0)});
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, scan, out, owner);
  EXPECT_TRUE(out[0].supported());
  EXPECT_FALSE(out[1].supported());
  EXPECT_EQ(owner[0], 0);
}

TEST(Alignment, GivenAPointBehindTheCameraWhenAlignedThenIgnored) {
  const ConsistencyAlignment a(AlignmentParams{}, pad_camera());
  const Box boxes[] = {Box::from_centre(640, 360, 100, 100)};
  const RadarScanE scan = scan_of({Eigen::Vector3d(0.0, 0.0, -2.0)});
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, scan, out, owner);
  EXPECT_FALSE(out[0].supported());
}
