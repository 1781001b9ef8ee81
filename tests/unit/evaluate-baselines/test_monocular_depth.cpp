// GIVEN a drone of known extent at a known position WHEN its box is formed by the pinhole model
// THEN the monocular baseline recovers the position; a one-pixel box error shifts depth by the
// hand-computed Z^2 / (f L) per pixel.
#include <gtest/gtest.h>

#include "mmeloc/evaluate/monocular_depth.hpp"
#include "mmeloc/geometry/calibration.hpp"

using namespace mmeloc;

TEST(MonocularDepth, GivenExactBoxThenExactPosition) {
  const auto cal = geometry::load_calibration("config/calibration/pad_default.yaml");
  const geometry::PinholeCamera camera(cal.camera);
  const evaluate::MonocularDepthParams params{.drone_extent_x_m = 0.4, .drone_extent_y_m = 0.3};
  const Eigen::Vector3d P{0.3, -0.2, 3.5};
  evaluate::BoxObservation box;
  box.centre_px = *camera.project(P);
  box.width_px = cal.camera.fx * 0.4 / 3.5;
  box.height_px = cal.camera.fy * 0.3 / 3.5;
  const auto p = evaluate::monocular_position(camera, params, box);
  ASSERT_TRUE(p.has_value());
  EXPECT_LT((*p - P).norm(), 1e-6);

  // dZ/dw = -f L / w^2 = -Z^2 / (f L): one pixel wider in x alone moves the mean depth by half that.
  box.width_px += 1.0;
  const auto q = evaluate::monocular_position(camera, params, box);
  const double expected_dz =
      0.5 * (cal.camera.fx * 0.4 / (cal.camera.fx * 0.4 / 3.5 + 1.0) - 3.5);
  EXPECT_NEAR(q->z() - P.z(), expected_dz, 1e-9);
  EXPECT_NEAR(expected_dz, -0.5 * 3.5 * 3.5 / (cal.camera.fx * 0.4), 2e-4);
}

TEST(MonocularDepth, GivenDegenerateBoxThenNothing) {
  const auto cal = geometry::load_calibration("config/calibration/pad_default.yaml");
  const geometry::PinholeCamera camera(cal.camera);
  EXPECT_FALSE(evaluate::monocular_position(camera, {}, {{640, 360}, 0.5, 30}).has_value());
}
