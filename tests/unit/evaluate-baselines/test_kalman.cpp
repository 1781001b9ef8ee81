// GIVEN the constant-velocity Kalman filter WHEN propagated and updated THEN state and covariance
// equal the hand-worked values, and an innovation beyond the gate leaves the state unchanged.
#include <gtest/gtest.h>

#include "mmeloc/evaluate/kalman.hpp"

using mmeloc::evaluate::ConstantVelocityKalman;

TEST(ConstantVelocityKalman, GivenStateWhenPredictedThenHandComputedMomentsFollow) {
  ConstantVelocityKalman kf(4.0);
  kf.initialise(0, {0, 0, 0}, Eigen::Matrix3d::Identity(), 1.0);
  // Velocity 0 at start: predict keeps the position; P_pp = 1 + dt^2 sigma_v^2 + q dt^3 / 3.
  kf.predict(100'000'000);  // dt = 0.1 s
  EXPECT_TRUE(kf.position().isZero());
  EXPECT_NEAR(kf.position_covariance()(0, 0), 1.0 + 0.01 + 4.0 * 0.001 / 3.0, 1e-12);
  EXPECT_NEAR(kf.position_covariance()(0, 1), 0.0, 1e-12);
}

TEST(ConstantVelocityKalman, GivenPositionUpdateThenScalarKalmanGainPerAxis) {
  ConstantVelocityKalman kf(4.0);
  kf.initialise(0, {0, 0, 0}, Eigen::Matrix3d::Identity() * 4.0, 1.0);
  // P = 4, R = 1: gain 0.8, posterior variance 0.8 per axis.
  ASSERT_TRUE(kf.update_position({1, 2, -1}, Eigen::Matrix3d::Identity(), 1e9));
  EXPECT_TRUE(kf.position().isApprox(Eigen::Vector3d(0.8, 1.6, -0.8), 1e-12));
  EXPECT_NEAR(kf.position_covariance()(1, 1), 0.8, 1e-12);
}

TEST(ConstantVelocityKalman, GivenInnovationBeyondTheGateThenRejected) {
  ConstantVelocityKalman kf(4.0);
  kf.initialise(0, {0, 0, 0}, Eigen::Matrix3d::Identity() * 0.01, 1.0);
  // Innovation 1 m with S = 0.01 + 0.01 per axis: d^2 = 1 / 0.02 = 50 > 16.27.
  EXPECT_FALSE(kf.update_position({1, 0, 0}, Eigen::Matrix3d::Identity() * 0.01,
                                  mmeloc::evaluate::kChi2Gate3));
  EXPECT_TRUE(kf.position().isZero());
}
