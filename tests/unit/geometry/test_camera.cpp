// Pinhole projection (the paper's eq. 6), distortion and back-projection against hand-computed
// values.
#include "mmeloc/geometry/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using mmeloc::geometry::CameraIntrinsics;
using mmeloc::geometry::PinholeCamera;

namespace {
CameraIntrinsics ideal() {
  CameraIntrinsics k;
  k.width = 1280;
  k.height = 720;
  k.fx = 1000.0;
  k.fy = 1200.0;
  k.cx = 640.0;
  k.cy = 360.0;
  return k;
}
}  // namespace

TEST(PinholeCamera, GivenPointInFrontWhenProjectedThenMatchesHandComputedPixel) {
  const PinholeCamera cam(ideal());
  // x = 1000 * 0.5/2 + 640 = 890; y = 1200 * (-0.25/2) + 360 = 210.
  const auto px = cam.project({0.5, -0.25, 2.0});
  ASSERT_TRUE(px.has_value());
  EXPECT_DOUBLE_EQ(px->x(), 890.0);
  EXPECT_DOUBLE_EQ(px->y(), 210.0);
}

TEST(PinholeCamera, GivenPointBehindCameraThenNoProjection) {
  const PinholeCamera cam(ideal());
  EXPECT_FALSE(cam.project({0.1, 0.1, -1.0}).has_value());
  EXPECT_FALSE(cam.project({0.1, 0.1, 0.0}).has_value());
}

TEST(PinholeCamera, GivenRadialDistortionThenNormalisedPointScalesByOnePlusK1R2) {
  CameraIntrinsics k = ideal();
  k.distortion = {0.1, 0.0, 0.0, 0.0, 0.0};
  const PinholeCamera cam(k);
  // xn = (0.2, 0.1): r^2 = 0.05, factor 1 + 0.1 * 0.05 = 1.005.
  const auto xd = cam.distort({0.2, 0.1});
  EXPECT_NEAR(xd.x(), 0.201, 1e-15);
  EXPECT_NEAR(xd.y(), 0.1005, 1e-15);
  const auto px = cam.project({0.4, 0.2, 2.0});
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 1000.0 * 0.201 + 640.0, 1e-9);
  EXPECT_NEAR(px->y(), 1200.0 * 0.1005 + 360.0, 1e-9);
}

TEST(PinholeCamera, GivenTangentialDistortionThenMatchesBrownConrady) {
  CameraIntrinsics k = ideal();
  k.distortion = {0.0, 0.0, 0.01, -0.02, 0.0};
  const PinholeCamera cam(k);
  // x' = x + 2 p1 x y + p2 (r2 + 2x^2); y' = y + p1 (r2 + 2y^2) + 2 p2 x y, with x=0.3, y=-0.1.
  const double x = 0.3, y = -0.1, r2 = 0.1;
  const auto xd = cam.distort({x, y});
  EXPECT_NEAR(xd.x(), x + 2 * 0.01 * x * y + (-0.02) * (r2 + 2 * x * x), 1e-15);
  EXPECT_NEAR(xd.y(), y + 0.01 * (r2 + 2 * y * y) + 2 * (-0.02) * x * y, 1e-15);
}

TEST(PinholeCamera, GivenDistortedLensWhenBackProjectedThenRayReprojectsToSamePixel) {
  CameraIntrinsics k = ideal();
  k.distortion = {-0.12, 0.03, 0.001, -0.0005, 0.0};
  const PinholeCamera cam(k);
  for (const Eigen::Vector2d& px : {Eigen::Vector2d(10, 10), Eigen::Vector2d(640, 360),
                                   Eigen::Vector2d(1270, 700), Eigen::Vector2d(300, 650)}) {
    const Eigen::Vector3d ray = cam.back_project(px);
    EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
    const auto again = cam.project(3.7 * ray);
    ASSERT_TRUE(again);
    EXPECT_NEAR((*again - px).norm(), 0.0, 1e-6) << px.transpose();
  }
}

TEST(PinholeCamera, GivenPrincipalPointWhenBackProjectedThenRayIsOpticalAxis) {
  const PinholeCamera cam(ideal());
  const Eigen::Vector3d ray = cam.back_project({640.0, 360.0});
  EXPECT_NEAR((ray - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  // A pixel fx to the right of the centre is 45 degrees off axis.
  const Eigen::Vector3d r45 = cam.back_project({1640.0, 360.0});
  EXPECT_NEAR(r45.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(r45.z(), std::sqrt(0.5), 1e-12);
}

TEST(PinholeCamera, GivenPointWhenJacobianTakenThenMatchesFiniteDifference) {
  const PinholeCamera cam(ideal());
  const Eigen::Vector3d X(0.3, -0.7, 3.2);
  const auto J = cam.project_jacobian(X);
  const double h = 1e-6;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[c] = h;
    const Eigen::Vector2d fd = (*cam.project(X + d) - *cam.project(X - d)) / (2 * h);
    EXPECT_NEAR((fd - J.col(c)).norm(), 0.0, 1e-5) << "column " << c;
  }
}

TEST(PinholeCamera, GivenFieldOfViewThenFocalLengthFollowsTangent) {
  EXPECT_NEAR(mmeloc::geometry::focal_from_fov(std::numbers::pi / 2, 1000), 500.0, 1e-9);
  // EVK4 HD, 47 degrees across 1280 px: 640 / tan(23.5 deg) = 1471.90 px.
  EXPECT_NEAR(mmeloc::geometry::focal_from_fov(47.0 * std::numbers::pi / 180.0, 1280), 1471.90,
              0.01);
}
