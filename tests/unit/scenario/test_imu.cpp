// GIVEN a flying drone WHEN its IMU is simulated THEN the noise-free readings are the specific
// force and body rate, the noisy ones carry the configured bias and noise, and the stream is
// reproducible from the seed.
#include <gtest/gtest.h>

#include <cmath>

#include "mmeloc/scenario/imu.hpp"
#include "mmeloc/scenario/world.hpp"
#include "scenario_test_util.hpp"

namespace mmeloc::scenario {
namespace {

TEST(ScenarioImu, GivenNoiseOffWhenSampledThenAccelIsRTransposeAMinusGAndGyroIsBodyRate) {
  ScenarioConfig c = load_scenario(test::scenario_path("velocity_rapid"));
  c.imu.noise_enabled = false;
  const World w(c, 3);
  ImuSimulator imu(w);
  constexpr double h = 1e-5;
  const Eigen::Vector3d g(0.0, 0.0, -9.80665);
  int n = 0;
  while (!imu.done()) {
    const ImuSample s = imu.next();
    if (s.index % 37 != 0) continue;
    ++n;
    // Expected from the trajectory's own analytic acceleration and the state's orientation.
    const Eigen::Matrix3d R = w.drone(s.t_s).q_WD.toRotationMatrix();
    const Eigen::Vector3d a = w.trajectory().path(s.t_s).a_W;
    EXPECT_LT((s.accel_D - R.transpose() * (a - g)).norm(), 1e-12) << s.t_s;
    EXPECT_LT((s.gyro_D - w.drone(s.t_s).omega_D).norm(), 1e-15) << s.t_s;
    // Thrust-only multirotor: the accelerometer reads (0, 0, |a - g|).
    EXPECT_LT(s.accel_D.head<2>().norm(), 1e-12);
    EXPECT_NEAR(s.accel_D.z(), (a - g).norm(), 1e-12);
    // And against a finite difference of the trajectory's velocity.
    const Eigen::Vector3d a_fd =
        (w.trajectory().path(s.t_s + h).v_W - w.trajectory().path(s.t_s - h).v_W) / (2.0 * h);
    EXPECT_LT((s.accel_D - R.transpose() * (a_fd - g)).norm(), 1e-6) << s.t_s;
    // Gyro against the finite difference of the orientation.
    const Eigen::Matrix3d Rm = w.drone(s.t_s - h).q_WD.toRotationMatrix();
    const Eigen::Matrix3d Rp = w.drone(s.t_s + h).q_WD.toRotationMatrix();
    EXPECT_LT((s.gyro_D - test::rotation_vector(Rm.transpose() * Rp) / (2.0 * h)).norm(), 1e-5);
    // The free function gives the same exact reading.
    const ImuSample ideal = ideal_imu_sample(w, s.t_s);
    EXPECT_EQ(ideal.accel_D, s.accel_D);
    EXPECT_EQ(ideal.gyro_D, s.gyro_D);
  }
  EXPECT_GT(n, 200);
}

TEST(ScenarioImu, GivenRateWhenSampledThenStampsAreKOverRateInNanoseconds) {
  const World w(load_scenario(test::scenario_path("indoor_default")), 1);
  ImuSimulator imu(w);
  EXPECT_EQ(imu.sample_count(), 25 * 400 + 1);
  for (int k = 0; k < 10; ++k) {
    const ImuSample s = imu.next();
    EXPECT_EQ(s.index, k);
    EXPECT_EQ(s.stamp_ns, k * 2'500'000);
    EXPECT_DOUBLE_EQ(s.t_s, k * 0.0025);
  }
}

TEST(ScenarioImu, GivenNoiseOnWhenSampledFor20SecondsThenBiasAndNoiseMatchTheConfiguration) {
  ScenarioConfig c = load_scenario(test::scenario_path("indoor_default"));
  c.duration_s = 20.0;
  c.imu.accel_bias_mps2 = {0.05, -0.03, 0.08};
  c.imu.gyro_bias_rad_per_s = {0.002, -0.001, 0.003};
  const World w(c, 17);
  ImuSimulator imu(w);
  const double sa = 2.0e-3 * std::sqrt(400.0), sg = 1.7e-4 * std::sqrt(400.0);
  EXPECT_DOUBLE_EQ(imu.config().accel_noise_std(), sa);
  Eigen::Vector3d sum_a = Eigen::Vector3d::Zero(), sum_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d sq_a = Eigen::Vector3d::Zero(), sq_g = Eigen::Vector3d::Zero();
  int n = 0;
  while (!imu.done()) {
    const ImuSample s = imu.next();
    const ImuSample truth = ideal_imu_sample(w, s.t_s);
    const Eigen::Vector3d ea = s.accel_D - truth.accel_D, eg = s.gyro_D - truth.gyro_D;
    sum_a += ea;
    sum_g += eg;
    sq_a += ea.cwiseProduct(ea);
    sq_g += eg.cwiseProduct(eg);
    ++n;
  }
  ASSERT_EQ(n, 8001);
  for (int i = 0; i < 3; ++i) {
    const double mean_a = sum_a[i] / n, mean_g = sum_g[i] / n;
    EXPECT_NEAR(mean_a, c.imu.accel_bias_mps2[i], 4.0 * sa / std::sqrt(n)) << i;
    EXPECT_NEAR(mean_g, c.imu.gyro_bias_rad_per_s[i], 4.0 * sg / std::sqrt(n)) << i;
    const double std_a = std::sqrt(sq_a[i] / n - mean_a * mean_a);
    const double std_g = std::sqrt(sq_g[i] / n - mean_g * mean_g);
    EXPECT_NEAR(std_a / sa, 1.0, 0.1) << i;
    EXPECT_NEAR(std_g / sg, 1.0, 0.1) << i;
  }
}

TEST(ScenarioImu, GivenSameSeedWhenSimulatedTwiceThenSamplesAreIdenticalAndDifferForAnotherSeed) {
  const ScenarioConfig c = load_scenario(test::scenario_path("indoor_default"));
  const World w1(c, 99), w2(c, 99), w3(c, 100);
  ImuSimulator a(w1), b(w2), other(w3);
  bool any_different = false;
  for (int k = 0; k < 2000; ++k) {
    const ImuSample sa = a.next(), sb = b.next(), so = other.next();
    EXPECT_EQ(sa.accel_D, sb.accel_D);
    EXPECT_EQ(sa.gyro_D, sb.gyro_D);
    any_different = any_different || sa.accel_D != so.accel_D;
  }
  EXPECT_TRUE(any_different);
}

TEST(ScenarioImu, GivenAnotherRandomConsumerWhenAddedThenTheImuStreamIsUnchanged) {
  // background_light adds a ball source to the indoor default: its launches draw from their own
  // stream, so the IMU noise (and the rotor phases) are the same for the same seed.
  const World plain(load_scenario(test::scenario_path("indoor_default")), 5);
  const World balls(load_scenario(test::scenario_path("background_light")), 5);
  ASSERT_FALSE(balls.ball_throws().empty());
  ImuSimulator a(plain), b(balls);
  for (int k = 0; k < 500; ++k) {
    const ImuSample sa = a.next(), sb = b.next();
    EXPECT_EQ(sa.accel_D, sb.accel_D);
    EXPECT_EQ(sa.gyro_D, sb.gyro_D);
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(plain.drone_model().rotors[i].phase_offset_rad,
              balls.drone_model().rotors[i].phase_offset_rad);
  }
}

}  // namespace
}  // namespace mmeloc::scenario
