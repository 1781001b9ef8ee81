#pragma once
// The drone's IMU, derived from the trajectory: what a flight controller's accelerometer and
// gyro would read, sampled at a fixed rate.
//
// Model. The IMU sits at the body origin, axes along D. The accelerometer measures specific
// force, the gyro body rate:
//   accel_D = R_WD^T (a_W - g_W) + b_a + n_a,   g_W = (0, 0, -9.80665) m/s^2
//   gyro_D  = omega_D + b_g + n_g
// with constant biases b and white noise n ~ N(0, sigma^2), sigma = density sqrt(rate) per axis
// (continuous-time density [unit/sqrt(Hz)] discretised at the sample rate). Sample k is taken
// at t_k = k / rate, stamped round(t_k * 1e9) ns. No bias random walk, scale-factor error,
// misalignment or lever arm is modelled.

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace mmeloc::scenario {

class World;

struct ImuConfig {
  double rate_hz = 400.0;               ///< [Hz] >= 200
  bool noise_enabled = true;            ///< false: exact specific force and body rate
  double accel_noise_density = 2.0e-3;  ///< [m/s^2/sqrt(Hz)]
  double gyro_noise_density = 1.7e-4;   ///< [rad/s/sqrt(Hz)]
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();      ///< [m/s^2] body axes
  Eigen::Vector3d gyro_bias_rad_per_s = Eigen::Vector3d::Zero();  ///< [rad/s] body axes

  double accel_noise_std() const;  ///< [m/s^2] per sample, density sqrt(rate)
  double gyro_noise_std() const;   ///< [rad/s] per sample
};

struct ImuSample {
  std::int64_t index = 0;                             ///< k
  std::int64_t stamp_ns = 0;                          ///< [ns] from the scenario start
  double t_s = 0.0;                                   ///< [s] stamp_ns / 1e9
  Eigen::Vector3d accel_D = Eigen::Vector3d::Zero();  ///< [m/s^2] specific force, body frame
  Eigen::Vector3d gyro_D = Eigen::Vector3d::Zero();   ///< [rad/s] body rate, body frame
};

/// Exact (noise- and bias-free) IMU reading at `t_s`.
ImuSample ideal_imu_sample(const World& world, double t_s);

/// Generates the IMU stream in order. Deterministic: the same world, config and seed give the
/// same samples (the noise stream is make_rng(seed, "imu")). The world must outlive the
/// simulator.
class ImuSimulator {
 public:
  /// The world's IMU configuration and seed.
  explicit ImuSimulator(const World& world);
  ImuSimulator(const World& world, ImuConfig config, std::uint64_t seed);

  /// The next sample (k = 0, 1, ...). Keeps going past the scenario's end if asked.
  ImuSample next();
  /// True once the next sample's time is past the scenario duration.
  bool done() const;
  /// Samples with t_k in [0, duration].
  std::int64_t sample_count() const;
  const ImuConfig& config() const { return config_; }

 private:
  const World* world_;
  ImuConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::int64_t k_ = 0;
};

}  // namespace mmeloc::scenario
