// GIVEN a point projected into two calibrated cameras WHEN its pixels are triangulated THEN the
// stereo baseline recovers it; a one-pixel disparity error moves depth by the hand-computed
// Z^2 / (f b); parallel rays and points behind a camera give nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mmeloc/evaluate/stereo_triangulation.hpp"
#include "mmeloc/geometry/calibration.hpp"

using namespace mmeloc;

namespace {

geometry::CameraIntrinsics evk4() {
  geometry::CameraIntrinsics k;
  k.width = 1280;
  k.height = 720;
  k.fx = k.fy = 1471.9;
  k.cx = 640.0;
  k.cy = 360.0;
  return k;
}

evaluate::StereoRig rig(const Eigen::Isometry3d& T_E1E2) {
  return {geometry::PinholeCamera(evk4()), geometry::PinholeCamera(evk4()), T_E1E2};
}

Eigen::Isometry3d translation(const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = t;
  return T;
}

}  // namespace

TEST(StereoTriangulation, GivenExactPixelsThenExactPosition) {
  const evaluate::StereoRig r = rig(translation({-0.2, 0.0, 0.0}));
  const Eigen::Vector3d P{0.3, -0.4, 3.0};
  const auto px1 = r.camera_1.project(P);
  const auto px2 = r.camera_2.project(r.T_E1E2.inverse() * P);
  ASSERT_TRUE(px1 && px2);
  // Parallel cameras, the second 0.2 m along -x: the point sits f b / Z = 1471.9 * 0.2 / 3 =
  // 98.13 px further right in the second image.
  EXPECT_NEAR(px2->x() - px1->x(), 1471.9 * 0.2 / 3.0, 1e-9);
  const auto p = evaluate::triangulate_midpoint(r, *px1, *px2);
  ASSERT_TRUE(p.has_value());
  EXPECT_LT((*p - P).norm(), 1e-9);
}

TEST(StereoTriangulation, GivenRotatedSecondCameraThenExactPosition) {
  Eigen::Isometry3d T = translation({-0.2, 0.05, 0.01});
  T.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()))
                   .matrix();
  const evaluate::StereoRig r = rig(T);
  const Eigen::Vector3d P{-0.5, 0.2, 4.5};
  const auto p = evaluate::triangulate_midpoint(r, *r.camera_1.project(P),
                                                *r.camera_2.project(T.inverse() * P));
  ASSERT_TRUE(p.has_value());
  EXPECT_LT((*p - P).norm(), 1e-9);
}

TEST(StereoTriangulation, GivenOnePixelDisparityErrorThenDepthMovesByZSquaredOverFB) {
  const evaluate::StereoRig r = rig(translation({-0.2, 0.0, 0.0}));
  const Eigen::Vector3d P{0.0, 0.0, 4.0};
  Eigen::Vector2d px2 = *r.camera_2.project(r.T_E1E2.inverse() * P);
  px2.x() -= 1.0;  // disparity 73.6 -> 72.6 px: the point looks farther
  const auto p = evaluate::triangulate_midpoint(r, *r.camera_1.project(P), px2);
  ASSERT_TRUE(p.has_value());
  // Z' = f b / (d - 1) with d = f b / Z.
  const double fb = 1471.9 * 0.2;
  const double expected_z = fb / (fb / 4.0 - 1.0);
  EXPECT_NEAR(p->z(), expected_z, 1e-3);  // the midpoint sits 0.5 px off either ray
  EXPECT_NEAR(expected_z - 4.0, 4.0 * 4.0 / fb, 0.002);  // 5.4 cm, to first order
}

TEST(StereoTriangulation, GivenParallelRaysOrPointBehindThenNothing) {
  const evaluate::StereoRig r = rig(translation({-0.2, 0.0, 0.0}));
  // Same pixel in both parallel cameras: the rays never meet (a target at infinity).
  EXPECT_FALSE(evaluate::triangulate_midpoint(r, {700, 400}, {700, 400}).has_value());
  // The disparity reversed (the point further left in the second image): the rays meet behind
  // the cameras.
  EXPECT_FALSE(evaluate::triangulate_midpoint(r, {700, 360}, {640, 360}).has_value());
}
