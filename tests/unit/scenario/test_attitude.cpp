// GIVEN the acceleration, jerk and yaw of a multirotor WHEN its attitude is derived THEN thrust
// points along a - g, the ZYX yaw is the commanded yaw, and the body rate matches the finite
// difference of the orientation.
#include <gtest/gtest.h>

#include <cmath>

#include "mmeloc/scenario/attitude.hpp"
#include "mmeloc/scenario/world.hpp"
#include "scenario_test_util.hpp"

namespace mmeloc::scenario {
namespace {

TEST(ScenarioAttitude, GivenHoverWhenDerivedThenAttitudeIsPureYawAndBodyRateIsZero) {
  const Attitude a =
      multirotor_attitude(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.3, 0.0);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((a.R_WD - Rz).norm(), 1e-15);
  EXPECT_LT(a.omega_D.norm(), 1e-15);
  EXPECT_DOUBLE_EQ(a.specific_force_mps2, 9.80665);
}

TEST(ScenarioAttitude, GivenForwardAccelerationWhenDerivedThenNosePitchesDownByAtanAOverG) {
  // a = (1, 0, 0), yaw 0: thrust along (1, 0, g) / |.|, i.e. pitch theta = atan(1 / g) nose down;
  // x_D = (cos theta, 0, -sin theta).
  const Attitude a =
      multirotor_attitude(Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.0, 0.0);
  const double theta = std::atan(1.0 / 9.80665);
  EXPECT_LT((a.R_WD.col(0) - Eigen::Vector3d(std::cos(theta), 0.0, -std::sin(theta))).norm(),
            1e-15);
  EXPECT_LT((a.R_WD.col(1) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_NEAR(a.specific_force_mps2, std::hypot(1.0, 9.80665), 1e-15);
}

TEST(ScenarioAttitude, GivenArbitraryMotionWhenDerivedThenThrustAxisAndZyxYawAreConsistent) {
  const Eigen::Vector3d accels[] = {{0.7, -1.2, 0.4}, {-2.0, 0.3, -1.0}, {0.0, 3.0, 2.0}};
  const double yaws[] = {-2.5, 0.0, 1.1, 3.0};
  for (const auto& acc : accels) {
    for (double yaw : yaws) {
      const Attitude a = multirotor_attitude(acc, Eigen::Vector3d(0.3, 0.1, -0.2), yaw, 0.2);
      const Eigen::Vector3d f = acc - gravity_W();
      EXPECT_LT((a.R_WD.col(2) - f.normalized()).norm(), 1e-14);
      EXPECT_NEAR(std::atan2(a.R_WD(1, 0), a.R_WD(0, 0)), yaw, 1e-12);
      EXPECT_LT((a.R_WD.transpose() * a.R_WD - Eigen::Matrix3d::Identity()).norm(), 1e-14);
      EXPECT_NEAR(a.R_WD.determinant(), 1.0, 1e-14);
    }
  }
}

// omega_D ~ log(R(t - h)^T R(t + h)) / 2h along shipped trajectories.
void expect_body_rate_matches_orientation_difference(const std::string& scenario, bool heading,
                                                     double min_peak_rate = 0.01) {
  ScenarioConfig c = load_scenario(test::scenario_path(scenario));
  if (heading) c.trajectory.yaw.mode = YawMode::kHeading;
  const World w(c, 7);
  constexpr double h = 1e-5;
  double max_rate = 0.0;
  for (double t = 0.05; t < c.duration_s; t += 0.173) {
    const DroneState s = w.drone(t);
    const Eigen::Matrix3d Rm = w.drone(t - h).q_WD.toRotationMatrix();
    const Eigen::Matrix3d Rp = w.drone(t + h).q_WD.toRotationMatrix();
    const Eigen::Vector3d omega_fd = test::rotation_vector(Rm.transpose() * Rp) / (2.0 * h);
    EXPECT_LT((s.omega_D - omega_fd).norm(), 1e-5) << scenario << " t = " << t;
    max_rate = std::max(max_rate, s.omega_D.norm());
  }
  EXPECT_GT(max_rate, min_peak_rate) << scenario << ": the test must exercise a rotating body";
}

TEST(ScenarioAttitude, GivenShippedTrajectoriesWhenDifferencedThenBodyRateMatches) {
  expect_body_rate_matches_orientation_difference("indoor_default", false);
  expect_body_rate_matches_orientation_difference("indoor_default", true);
  expect_body_rate_matches_orientation_difference("square_spiral", true);
  expect_body_rate_matches_orientation_difference("descent_landing", false, 1e-3);
  expect_body_rate_matches_orientation_difference("velocity_rapid", false);
}

}  // namespace
}  // namespace mmeloc::scenario
