// GIVEN IMU samples of known motion WHEN the integrator turns them into camera-frame acceleration
// and integrates THEN velocity change and displacement match the closed forms.
#include <gtest/gtest.h>

#include "mmeloc/geometry/direction.hpp"
#include "mmeloc/optimizer/imu.hpp"

using namespace mmeloc::optimizer;

namespace {
ImuSample sample(double s, const Eigen::Vector3d& f_D, std::optional<Eigen::Quaterniond> q) {
  ImuSample m;
  m.stamp_ns = static_cast<std::int64_t>(std::llround(s * 1e9));
  m.accel = f_D;
  m.q_WD = q;
  return m;
}
ImuParams params() { return ImuParams{0.05, 2.0, 0.05}; }
}  // namespace

TEST(OptimizerImuIntegrator, GivenHoverWithLevelAttitudeThenNoAcceleration) {
  ImuIntegrator imu(Eigen::Isometry3d::Identity(), params());
  for (int k = 0; k <= 100; ++k)
    imu.add(sample(1e-3 * k, {0.0, 0.0, 9.80665}, Eigen::Quaterniond::Identity()));
  const auto m = imu.integrate(0, 100'000'000);
  ASSERT_TRUE(m);
  EXPECT_LT(m->dv.norm(), 1e-12);
  EXPECT_LT(m->dp.norm(), 1e-12);
}

TEST(OptimizerImuIntegrator,
     GivenConstantAccelerationInRotatedFramesThenDisplacementIsHalfATSquared) {
  // Drone rolled by 0.3 rad, camera yawed by 0.5 rad in W: a_W = R_WD f_D + g_W, a_E = R_WE^T a_W.
  Eigen::Isometry3d T_WE = Eigen::Isometry3d::Identity();
  T_WE.linear() = mmeloc::geometry::rotation_from_rpy(0.0, 0.0, 0.5);
  const Eigen::Quaterniond q_WD(mmeloc::geometry::rotation_from_rpy(0.3, 0.0, 0.0));
  const Eigen::Vector3d a_W(1.0, -0.5, 0.25);
  const Eigen::Vector3d f_D = q_WD.inverse() * (a_W - Eigen::Vector3d(0, 0, -9.80665));
  ImuIntegrator imu(T_WE, params());
  for (int k = 0; k <= 500; ++k) imu.add(sample(1e-3 * k, f_D, q_WD));
  const Eigen::Vector3d a_E = T_WE.linear().transpose() * a_W;
  const auto m = imu.integrate(100'000'000, 350'500'000);  // between samples at both ends
  ASSERT_TRUE(m);
  const double T = 0.2505;
  EXPECT_LT((m->dv - a_E * T).norm(), 1e-12);
  EXPECT_LT((m->dp - 0.5 * a_E * T * T).norm(), 1e-12);
}

TEST(OptimizerImuIntegrator, GivenLinearlyRampingAccelerationThenIntegralsAreExact) {
  // a(t) = j t along x: dv = j (t1^2 - t0^2) / 2, dp from rest at t0 = j (t1^3/6 - t0^2 t1/2 +
  // t0^3/3).
  const double j = 3.0;
  ImuIntegrator imu(Eigen::Isometry3d::Identity(), params());
  for (int k = 0; k <= 400; ++k) {
    const double s = 2.5e-3 * k;
    imu.add(sample(s, {j * s, 0.0, 9.80665}, Eigen::Quaterniond::Identity()));
  }
  const double t0 = 0.1013, t1 = 0.7991;
  const auto m = imu.integrate(static_cast<std::int64_t>(std::llround(t0 * 1e9)),
                               static_cast<std::int64_t>(std::llround(t1 * 1e9)));
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->dv.x(), j * (t1 * t1 - t0 * t0) / 2.0, 1e-9);
  EXPECT_NEAR(m->dp.x(), j * (t1 * t1 * t1 / 6.0 - t0 * t0 * t1 / 2.0 + t0 * t0 * t0 / 3.0), 1e-9);
}

TEST(OptimizerImuIntegrator, GivenNoOrientationThenGyroPropagatesTheLastOne) {
  // Yaw rate 1 rad/s for 0.5 s from a level start: the orientation after is a 0.5 rad yaw.
  ImuIntegrator imu(Eigen::Isometry3d::Identity(), params());
  ImuSample first = sample(0.0, {0, 0, 9.80665}, Eigen::Quaterniond::Identity());
  first.gyro = {0.0, 0.0, 1.0};
  imu.add(first);
  for (int k = 1; k <= 500; ++k) {
    ImuSample s = sample(1e-3 * k, {0, 0, 9.80665}, std::nullopt);
    s.gyro = {0.0, 0.0, 1.0};
    imu.add(s);
  }
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(imu.orientation().angularDistance(expected), 1e-9);
}

TEST(OptimizerImuIntegrator, GivenGapBeyondTimeoutThenIntervalNotCovered) {
  ImuIntegrator imu(Eigen::Isometry3d::Identity(), params());
  for (int k = 0; k <= 10; ++k)
    imu.add(sample(1e-3 * k, {0, 0, 9.80665}, Eigen::Quaterniond::Identity()));
  EXPECT_TRUE(imu.covers(0, 50'000'000));
  EXPECT_FALSE(imu.covers(0, 70'000'000));
  EXPECT_FALSE(imu.integrate(-1, 5'000'000).has_value());
}

TEST(OptimizerImuIntegrator, GivenLongRunThenOldSamplesArePrunedAndIntegralsStayExact) {
  ImuIntegrator imu(Eigen::Isometry3d::Identity(), params());
  const Eigen::Vector3d a(0.5, 0.0, 0.0);
  for (int k = 0; k <= 10000; ++k)
    imu.add(sample(1e-3 * k, a + Eigen::Vector3d(0, 0, 9.80665), Eigen::Quaterniond::Identity()));
  EXPECT_FALSE(imu.covers(1'000'000'000, 2'000'000'000));
  const auto m = imu.integrate(9'000'000'000, 9'500'000'000);
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->dp.x(), 0.5 * 0.5 * 0.25, 1e-9);
}
