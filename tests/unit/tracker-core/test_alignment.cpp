// GIVEN event boxes and radar points in E placed by hand WHEN aligned THEN points near a box's
// ray (and inside its angular extent) are aligned with it, the nearest cluster along the ray
// wins over multipath ghosts behind it, and boxes and points without partners are left alone.
#include <gtest/gtest.h>

#include <cmath>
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

// GIVEN an airframe's box at 3 m WHEN aligned THEN its depth gate is range_gate_m plus the box's
//       metric half-extent: 480 x 520 px (half-diagonal 353.8 px, tan 0.2404: 0.72 m at 3 m)
//       keeps a far-side point 0.9 m behind the nearest, a 60 x 60 px box (0.086 m) does not
TEST(Alignment, GivenALargeAndASmallBoxWhenAlignedThenTheDepthGateScalesWithTheBoxsMetricExtent) {
  AlignmentParams p;
  p.range_gate_m = 0.25;
  const ConsistencyAlignment a(p, pad_camera());
  EXPECT_NEAR(a.depth_gate(std::atan(353.8 / 1471.9), 3.0), 0.25 + 3.0 * 353.8 / 1471.9, 1e-9);
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  const Box large[] = {Box::from_centre(640, 360, 480, 520)};
  const RadarScanE far_side = scan_of({on_ray(640, 360, 3.0), on_ray(660, 370, 3.9)});
  a.align(large, far_side, out, owner);
  EXPECT_EQ(out[0].points, (std::vector<std::uint32_t>{0, 1}));
  const Box small[] = {Box::from_centre(640, 360, 60, 60)};
  const RadarScanE near_pair =
      scan_of({on_ray(640, 360, 3.0), on_ray(645, 362, 3.3), on_ray(642, 361, 3.9)});
  a.align(small, near_pair, out, owner);
  EXPECT_EQ(out[0].points, (std::vector<std::uint32_t>{0, 1}));  // 0.336 m gate: 3.9 m is not
}

// GIVEN a large drone's box at 3.2 m whose drone is missing from this scan, and the ceiling at
//       4.95 m on the box's ray (inside its cone, the only point there)
// WHEN aligned without a prior THEN the ceiling is taken for the drone (the nearest cluster);
// WHEN aligned with the prior of the drone seen 5 ms ago at 3.2 m (slack 5 m/s x 5 ms)
// THEN nothing is aligned: 4.95 m is 1.75 m from the prediction, the gate half of 0.25 + 0.77,
//      + 0.025
TEST(Alignment, GivenARangePriorWhenTheDroneIsMissingThenTheCeilingInItsConeIsNotTaken) {
  AlignmentParams p;
  p.range_gate_m = 0.25;
  const ConsistencyAlignment a(p, pad_camera());
  const Box boxes[] = {Box::from_centre(640, 360, 480, 520)};
  const RadarScanE ceiling_only = scan_of({Eigen::Vector3d(0.06, 0.0, 4.95)});
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, ceiling_only, out, owner);
  EXPECT_TRUE(out[0].supported());
  mmeloc::tracker::RangePrior prior;
  prior.valid = true;
  prior.distance_m = 3.2;
  prior.slack_m = 5.0 * 0.005;
  const mmeloc::tracker::RangePrior priors[] = {prior};
  a.align(boxes, ceiling_only, out, owner, priors);
  EXPECT_FALSE(out[0].supported());
  EXPECT_EQ(owner[0], -1);
  // With the drone back (two points about 3.2 m) the prior keeps them and not the ceiling.
  const RadarScanE both =
      scan_of({Eigen::Vector3d(0.06, 0.0, 4.95), on_ray(650, 350, 3.15), on_ray(700, 380, 3.3)});
  a.align(boxes, both, out, owner, priors);
  EXPECT_EQ(out[0].points, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(owner, (std::vector<int>{-1, 0, 0}));
}

// GIVEN a prior that admits nothing for one box WHEN a point lies in both boxes' gates THEN the
//       other box, whose prior it fits, gets it (a prior excludes a point before the boxes compete)
TEST(Alignment, GivenAPointInconsistentWithOneBoxsPriorWhenAlignedThenTheOtherBoxGetsIt) {
  AlignmentParams p;
  p.range_gate_m = 0.25;
  const ConsistencyAlignment a(p, pad_camera());
  const Box boxes[] = {Box::from_centre(600, 360, 200, 200), Box::from_centre(700, 360, 200, 200)};
  const RadarScanE scan = scan_of({on_ray(640, 360, 2.0)});  // relatively nearer box 0
  mmeloc::tracker::RangePrior far, here;
  far.valid = here.valid = true;
  far.distance_m = 4.0;
  here.distance_m = 2.0;
  const mmeloc::tracker::RangePrior priors[] = {far, here};
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, scan, out, owner, priors);
  EXPECT_FALSE(out[0].supported());
  EXPECT_TRUE(out[1].supported());
  EXPECT_EQ(owner[0], 1);
}

// GIVEN the same large drone 3.75 m away flying within a depth gate (1.15 m) of the ceiling mesh,
//       whose point lies 1.0 m behind it on the box's ray
// WHEN aligned without a prior THEN the mesh joins the drone's points; WHEN aligned with the
// prior of its centroid at 3.8 m THEN only the drone's: its points lie within half the depth gate
//      of their centroid, 0.5 x (0.25 + 3.8 x 0.2404) + 0.025 = 0.61 m, the mesh 0.95 m off
TEST(Alignment, GivenARangePriorWhenTheDroneFliesNearTheCeilingThenTheMeshBehindItIsNotJoined) {
  AlignmentParams p;
  p.range_gate_m = 0.25;
  const ConsistencyAlignment a(p, pad_camera());
  const Box boxes[] = {Box::from_centre(640, 360, 480, 520)};
  const RadarScanE scan = scan_of({on_ray(650, 350, 3.75), on_ray(640, 360, 4.75)});
  std::vector<BoxAlignment> out;
  std::vector<int> owner;
  a.align(boxes, scan, out, owner);
  EXPECT_EQ(out[0].points, (std::vector<std::uint32_t>{0, 1}));
  mmeloc::tracker::RangePrior prior;
  prior.valid = true;
  prior.distance_m = 3.8;
  prior.slack_m = 0.025;
  const mmeloc::tracker::RangePrior priors[] = {prior};
  a.align(boxes, scan, out, owner, priors);
  EXPECT_EQ(out[0].points, (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(owner, (std::vector<int>{0, -1}));
}
