#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mmeloc/flight_link/frames.hpp"

namespace fl = mmeloc::flight_link;
using Eigen::Vector3d;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
void expect_near(const Vector3d& a, const Vector3d& b, double tol = 1e-12) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << a.transpose() << " vs " << b.transpose();
}
}  // namespace

TEST(FlightLinkFrames, PadFrameAxesInNed) {
  // W east-north-up (heading 90): x_W east, y_W north, z_W up.
  const Eigen::Matrix3d R = fl::rotation_N_W(90.0);
  expect_near(R * Vector3d::UnitX(), {0, 1, 0});
  expect_near(R * Vector3d::UnitY(), {1, 0, 0});
  expect_near(R * Vector3d::UnitZ(), {0, 0, -1});
  // Heading 0: x_W north, y_W west.
  const Eigen::Matrix3d R0 = fl::rotation_N_W(0.0);
  expect_near(R0 * Vector3d::UnitY(), {0, -1, 0});
  for (const double h : {0.0, 30.0, 90.0, -135.0}) {
    EXPECT_NEAR(fl::rotation_N_W(h).determinant(), 1.0, 1e-12);
  }
}

TEST(FlightLinkFrames, PadPositionFromVehiclePositionAndFix) {
  // GIVEN the vehicle 3 m up at (10 N, 5 E) and the fix 1 m east, 2 m north and 3 m above the
  // pad (W = ENU) THEN the pad is at (8 N, 4 E, 0 D).
  expect_near(fl::pad_in_N({10, 5, -3}, {1, 2, 3}, fl::rotation_N_W(90.0)), {8, 4, 0});
  // W's x axis north-east (heading 45): 1 m along x_W is (0.707 N, 0.707 E).
  expect_near(fl::pad_in_N({0, 0, 0}, {1, 0, 0}, fl::rotation_N_W(45.0)),
              {-std::sqrt(0.5), -std::sqrt(0.5), 0}, 1e-12);
}

TEST(FlightLinkFrames, AttitudeToBodyInPadFrame) {
  // GIVEN the vehicle level with its nose east (yaw 90 deg) and W = ENU THEN D's forward axis is
  // W's x (east), D's left is W's y (north), D's up is W's z.
  const Eigen::Quaterniond q_WD =
      fl::q_WD_from_q_NB(fl::q_NB_from_euler(0, 0, 90 * kDeg), fl::rotation_N_W(90.0));
  expect_near(q_WD * Vector3d::UnitX(), {1, 0, 0}, 1e-12);
  expect_near(q_WD * Vector3d::UnitY(), {0, 1, 0}, 1e-12);
  expect_near(q_WD * Vector3d::UnitZ(), {0, 0, 1}, 1e-12);
  // Rolled right by 30 deg (FRD roll positive = right wing down): D's left axis tilts up.
  const Eigen::Quaterniond q2 =
      fl::q_WD_from_q_NB(fl::q_NB_from_euler(30 * kDeg, 0, 0), fl::rotation_N_W(0.0));
  EXPECT_NEAR((q2 * Vector3d::UnitY()).z(), std::sin(30 * kDeg), 1e-12);
}

TEST(FlightLinkFrames, EulerRoundTrip) {
  const Vector3d e(0.3, -0.2, 2.5);
  expect_near(fl::euler_from_q_NB(fl::q_NB_from_euler(e.x(), e.y(), e.z())), e, 1e-12);
}

TEST(FlightLinkFrames, LocalPositionHistoryInterpolatesAndExtrapolatesWithinLimits) {
  fl::LocalPositionHistory h(100'000'000);  // 0.1 s
  EXPECT_FALSE(h.position_at(0));
  h.add({1'000'000'000, {0, 0, -1}, {1, 0, 0}});
  h.add({1'100'000'000, {0.1, 0, -1}, {1, 0, 0}});
  expect_near(*h.position_at(1'050'000'000), {0.05, 0, -1}, 1e-12);
  expect_near(*h.position_at(1'150'000'000), {0.15, 0, -1}, 1e-12);  // newest + v dt
  EXPECT_FALSE(h.position_at(1'300'000'000));                        // too far ahead
  // A gap wider than twice the limit is not bridged.
  h.add({1'500'000'000, {0.5, 0, -1}, {1, 0, 0}});
  EXPECT_FALSE(h.position_at(1'300'000'000));
  // A clock that steps back (FC reboot) restarts the history.
  h.add({10, {9, 9, 9}, {0, 0, 0}});
  expect_near(*h.position_at(10), {9, 9, 9});
}
