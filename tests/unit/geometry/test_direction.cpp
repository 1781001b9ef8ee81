// Direction cosines (the paper's eq. 4) and the radar-to-camera transfer P_E = R_ER D v + t_ER.
#include "mmeloc/geometry/direction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace mmeloc::geometry;

TEST(DirectionCosines, GivenHandPickedCosinesThenUnitVectorMatchesEquationFour) {
  const Eigen::Vector3d a = direction_from_cosines(0.6, 0.0);
  EXPECT_NEAR(a.x(), 0.6, 1e-15);
  EXPECT_NEAR(a.y(), 0.0, 1e-15);
  EXPECT_NEAR(a.z(), 0.8, 1e-15);
  const Eigen::Vector3d b = direction_from_cosines(0.3, 0.4);
  EXPECT_NEAR(b.z(), std::sqrt(0.75), 1e-15);
  EXPECT_NEAR(b.norm(), 1.0, 1e-15);
}

TEST(DirectionCosines, GivenAnglesToArraysThenCosinesAreRecovered) {
  // A target 30 degrees off boresight in the x-z plane: th_x = 60 deg, th_y = 90 deg.
  const double th = 30.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d v(std::sin(th), 0.0, std::cos(th));
  const Eigen::Vector2d c = cosines_from_direction(v);
  EXPECT_NEAR(c.x(), std::cos(60.0 * std::numbers::pi / 180.0), 1e-15);
  EXPECT_NEAR(c.y(), 0.0, 1e-15);
  EXPECT_NEAR((direction_from_cosines(c.x(), c.y()) - v).norm(), 0.0, 1e-15);
}

TEST(DirectionCosines, GivenNoisyCosinesOutsideUnitCircleThenClampedToHorizon) {
  const Eigen::Vector3d v = direction_from_cosines(0.9, 0.6);  // 0.81 + 0.36 > 1
  EXPECT_NEAR(v.norm(), 1.0, 1e-15);
  EXPECT_NEAR(v.z(), 0.0, 1e-15);
  EXPECT_NEAR(v.x() / v.y(), 1.5, 1e-12);
}

TEST(RadarToCamera, GivenTranslationOnlyThenPointIsRangeTimesDirectionPlusTER) {
  const Eigen::Isometry3d T_ER = make_transform(Eigen::Quaterniond::Identity(), {0.06, 0.0, -0.01});
  const Eigen::Vector3d p = radar_point_in_camera(5.0, Eigen::Vector3d::UnitZ(), T_ER);
  EXPECT_NEAR((p - Eigen::Vector3d(0.06, 0.0, 4.99)).norm(), 0.0, 1e-15);
}

TEST(RadarToCamera, GivenRotatedRadarThenDirectionIsRotatedIntoCamera) {
  // Radar turned 90 degrees about z relative to the camera: its x axis is the camera's y axis.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Isometry3d T_ER = make_transform(q, {0.0, 0.0, 0.0});
  const Eigen::Vector3d p = radar_point_in_camera(2.0, Eigen::Vector3d::UnitX(), T_ER);
  EXPECT_NEAR((p - Eigen::Vector3d(0.0, 2.0, 0.0)).norm(), 0.0, 1e-15);
}

TEST(Rotation, GivenYawOfNinetyDegreesThenXMapsToY) {
  const Eigen::Matrix3d R = rotation_from_rpy(0.0, 0.0, std::numbers::pi / 2);
  EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  // Roll then pitch then yaw: R = Rz Ry Rx; a roll of 90 degrees maps y to z.
  const Eigen::Matrix3d Rr = rotation_from_rpy(std::numbers::pi / 2, 0.0, 0.0);
  EXPECT_NEAR((Rr * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
}
