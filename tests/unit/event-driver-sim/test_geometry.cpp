// GIVEN a rotor disc in front of the camera WHEN projected THEN its image is the ellipse
// perspective predicts: a circle of radius f r / Z head-on, minor/major = cos(a) when tilted by a;
// and the simulated camera's propeller events fill exactly that ellipse.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <set>
#include <vector>

#include "mmeloc/event_driver/sim_geometry.hpp"
#include "sim_test_util.hpp"

namespace mmeloc::event_driver::sim {
namespace {

Eigen::Matrix3d intrinsics(double f, double cx, double cy) {
  Eigen::Matrix3d K;
  K << f, 0, cx, 0, f, cy, 0, 0, 1;
  return K;
}

TEST(SimGeometry, GivenDiscHeadOnWhenProjectedThenCircleOfRadiusFrOverZ) {
  const double f = 1471.9, r = 0.076, Z = 3.2;
  const ImageEllipse e =
      project_disc(intrinsics(f, 640, 360), {0.0, 0.0, Z}, Eigen::Vector3d::UnitZ(), r);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.semi_major_px, f * r / Z, 1e-9);
  EXPECT_NEAR(e.semi_minor_px, f * r / Z, 1e-9);
  EXPECT_NEAR(e.center.x(), 640.0, 1e-9);
  EXPECT_NEAR(e.center.y(), 360.0, 1e-9);
}

TEST(SimGeometry, GivenDiscTiltedWhenProjectedThenMinorOverMajorIsCosTilt) {
  // Tilted by a about the image x axis, on the optical axis: by hand, the rim points
  // (r cos t, r sin t cos a, Z + r sin t sin a) project to x = f r cos t / Z' and
  // y = f r sin t cos a / Z'; for r << Z, semi-axes f r / Z (along x) and f r cos a / Z.
  const double f = 1471.9, r = 0.076, Z = 3.2;
  for (const double deg : {20.0, 40.0, 60.0}) {
    const double a = deg * std::numbers::pi / 180.0;
    const Eigen::Vector3d n(0.0, -std::sin(a), std::cos(a));
    const ImageEllipse e = project_disc(intrinsics(f, 640, 360), {0.0, 0.0, Z}, n, r);
    ASSERT_TRUE(e.valid);
    EXPECT_NEAR(e.semi_minor_px / e.semi_major_px, std::cos(a), 0.01 * std::cos(a)) << deg;
    EXPECT_NEAR(e.semi_major_px, f * r / Z, 0.01 * f * r / Z) << deg;
    EXPECT_NEAR(std::abs(e.angle_rad), 0.0, 1e-6) << "major axis along image x";
    // Exactly on the rim: project rim points and check the conic equation.
    for (int k = 0; k < 12; ++k) {
      const double t = 2.0 * std::numbers::pi * k / 12.0;
      const Eigen::Vector3d X(r * std::cos(t), r * std::sin(t) * std::cos(a),
                              Z + r * std::sin(t) * std::sin(a));
      const Eigen::Vector2d x(f * X.x() / X.z() + 640.0, f * X.y() / X.z() + 360.0);
      const Eigen::Vector2d d = x - e.center;
      const double u =
          (d.x() * std::cos(e.angle_rad) + d.y() * std::sin(e.angle_rad)) / e.semi_major_px;
      const double v =
          (-d.x() * std::sin(e.angle_rad) + d.y() * std::cos(e.angle_rad)) / e.semi_minor_px;
      EXPECT_NEAR(u * u + v * v, 1.0, 1e-9) << deg << " deg, rim point " << k;
    }
  }
}

TEST(SimGeometry, GivenAnyAngleWhenFastAtan2ThenWithin2MicroradiansOfStd) {
  double worst = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double t = -std::numbers::pi + 2.0 * std::numbers::pi * (i + 0.5) / 100000.0;
    const double r = 0.01 + (i % 97);
    const float y = static_cast<float>(r * std::sin(t)), x = static_cast<float>(r * std::cos(t));
    worst = std::max(
        worst, std::abs(std::remainder(fast_atan2(y, x) - std::atan2(static_cast<double>(y), x),
                                       2.0 * std::numbers::pi)));
  }
  EXPECT_LT(worst, 2e-6);
}

// Propeller events of a bare rotor in daylight over `ms` milliseconds, as a set of pixels.
std::vector<cv::Point2f> rotor_pixels(const test::HoverRotor& h, int ms) {
  EventCameraSimulator cam(test::hover_snapshots(h), test::daylight_scene(), test::calibration(),
                           test::bare_rotor_params(), 1);
  const test::Recording r = test::record(cam, 0, ms * 1000);
  std::set<std::pair<int, int>> px;
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    if (r.labels[i].source == EventSource::kPropeller) px.emplace(r.events[i].x, r.events[i].y);
  }
  std::vector<cv::Point2f> out;
  for (const auto& [x, y] : px) out.emplace_back(static_cast<float>(x), static_cast<float>(y));
  return out;
}

// Ellipse through the outline of a pixel set: its convex hull, fitted.
cv::RotatedRect outline_ellipse(const std::vector<cv::Point2f>& pts) {
  std::vector<cv::Point2f> hull;
  cv::convexHull(pts, hull);
  return cv::fitEllipse(hull);
}

TEST(SimGeometry, GivenRotorHeadOnWhenSimulatedThenPropellerEventsFillACircleOfRadiusFrOverZ) {
  test::HoverRotor h;  // rotor on the optical axis, 3 m above the camera, level
  const auto pts = rotor_pixels(h, 30);
  ASSERT_GT(pts.size(), 2000u);
  const cv::RotatedRect e = outline_ellipse(pts);
  const double Z = h.p_W.z() + 0.5 * h.size_m.z() - test::calibration().T_WE.translation().z();
  const double expected = test::calibration().camera.fx * h.radius_m / Z;
  const double a = 0.5 * std::max(e.size.width, e.size.height);
  const double b = 0.5 * std::min(e.size.width, e.size.height);
  // The outline passes through the outermost pixel centres, up to half a pixel inside the rim.
  EXPECT_NEAR(a, expected, 0.03 * expected);
  EXPECT_NEAR(b, expected, 0.03 * expected);
  EXPECT_NEAR(b / a, 1.0, 0.02);
  EXPECT_NEAR(e.center.x, test::calibration().camera.cx, 1.0);
  EXPECT_NEAR(e.center.y, test::calibration().camera.cy, 1.0);
}

TEST(SimGeometry, GivenRotorTiltedByAWhenSimulatedThenPropellerEventsFillAnEllipseOfRatioCosA) {
  for (const double deg : {30.0, 50.0}) {
    const double a = deg * std::numbers::pi / 180.0;
    test::HoverRotor h;
    h.q_WD = Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()));
    const auto pts = rotor_pixels(h, 30);
    ASSERT_GT(pts.size(), 1000u) << deg;
    const cv::RotatedRect e = outline_ellipse(pts);
    const double major = std::max(e.size.width, e.size.height);
    const double minor = std::min(e.size.width, e.size.height);
    EXPECT_NEAR(minor / major, std::cos(a), 0.04) << deg << " deg";
    // And the exact conic of the same disc agrees.
    const auto& cal = test::calibration();
    const Eigen::Isometry3d T_EW = cal.T_WE.inverse();
    const Eigen::Vector3d hub_E =
        T_EW * (h.p_W + h.q_WD * Eigen::Vector3d(0, 0, 0.5 * h.size_m.z()));
    const ImageEllipse conic =
        project_disc(intrinsics(cal.camera.fx, cal.camera.cx, cal.camera.cy), hub_E,
                     T_EW.linear() * (h.q_WD * Eigen::Vector3d::UnitZ()), h.radius_m);
    EXPECT_NEAR(0.5 * major, conic.semi_major_px, 0.03 * conic.semi_major_px) << deg;
    EXPECT_NEAR(0.5 * minor, conic.semi_minor_px, 0.04 * conic.semi_minor_px) << deg;
  }
}

}  // namespace
}  // namespace mmeloc::event_driver::sim
