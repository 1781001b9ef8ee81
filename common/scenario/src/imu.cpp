#include "mmeloc/scenario/imu.hpp"

#include <cmath>

#include "mmeloc/scenario/attitude.hpp"
#include "mmeloc/scenario/random.hpp"
#include "mmeloc/scenario/time.hpp"
#include "mmeloc/scenario/world.hpp"

namespace mmeloc::scenario {

double ImuConfig::accel_noise_std() const { return accel_noise_density * std::sqrt(rate_hz); }
double ImuConfig::gyro_noise_std() const { return gyro_noise_density * std::sqrt(rate_hz); }

namespace {
// Specific force and body rate: accel_D = R_WD^T (a_W - g_W), gyro_D = omega_D.
void fill_ideal(const World& world, ImuSample& s) {
  const DroneState d = world.drone(s.t_s);
  s.accel_D = d.q_WD.conjugate() * (d.a_W - gravity_W());
  s.gyro_D = d.omega_D;
}
}  // namespace

ImuSample ideal_imu_sample(const World& world, double t_s) {
  ImuSample s;
  s.stamp_ns = to_nanoseconds(t_s);
  s.t_s = t_s;
  fill_ideal(world, s);
  return s;
}

ImuSimulator::ImuSimulator(const World& world)
    : ImuSimulator(world, world.config().imu, world.seed()) {}

ImuSimulator::ImuSimulator(const World& world, ImuConfig config, std::uint64_t seed)
    : world_(&world), config_(config), rng_(make_rng(seed, "imu")) {}

ImuSample ImuSimulator::next() {
  ImuSample s;
  s.index = k_++;
  s.stamp_ns = std::llround(static_cast<double>(s.index) *
                            static_cast<double>(kNanosecondsPerSecond) / config_.rate_hz);
  s.t_s = to_seconds(s.stamp_ns);
  fill_ideal(*world_, s);
  if (config_.noise_enabled) {
    const double sa = config_.accel_noise_std(), sg = config_.gyro_noise_std();
    for (int i = 0; i < 3; ++i) s.accel_D[i] += config_.accel_bias_mps2[i] + sa * normal_(rng_);
    for (int i = 0; i < 3; ++i) s.gyro_D[i] += config_.gyro_bias_rad_per_s[i] + sg * normal_(rng_);
  }
  return s;
}

std::int64_t ImuSimulator::sample_count() const {
  return static_cast<std::int64_t>(std::floor(world_->duration_s() * config_.rate_hz + 1e-9)) + 1;
}

bool ImuSimulator::done() const { return k_ >= sample_count(); }

}  // namespace mmeloc::scenario
