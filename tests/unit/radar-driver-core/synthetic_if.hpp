#pragma once
// Raw IF samples of point targets written straight from the paper's equations (1)-(2), for the
// chain tests: S_TX(t) = exp(j (2 pi f_c t + pi K t^2)) over each chirp, S_RX = alpha S_TX(t - tau)
// with tau the round trip TX -> target -> RX, and the IF sample S_TX(t) conj(S_RX(t)) (the complex
// baseband the IWR1843 delivers). Antenna positions and the target's motion are taken literally
// (no far-field or stop-and-hop approximation): independent of the chain's own model.

#include <Eigen/Core>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/radar_cube.hpp"

namespace synthetic {

struct Target {
  Eigen::Vector3d p0_R;          ///< [m] position at the frame's start, radar frame R
  Eigen::Vector3d v_R{0, 0, 0};  ///< [m/s] velocity
  double amplitude = 1.0;        ///< alpha [ADC counts]
};

/// Radial velocity `v_mps` (positive away) along the line of sight of p0.
inline Target target(double range_m, const Eigen::Vector3d& direction_R, double v_mps,
                     double amplitude = 1.0) {
  const Eigen::Vector3d u = direction_R.normalized();
  return {range_m * u, v_mps * u, amplitude};
}

/// The frame's cube [loop][TX slot x RX][sample]; complex Gaussian noise of power noise_power per
/// sample (variance / 2 on I and on Q).
inline mmeloc::radar_driver::RadarCube if_cube(const mmeloc::radar_driver::ChirpConfig& c,
                                               const mmeloc::geometry::RadarAntennaGeometry& a,
                                               const std::vector<Target>& targets,
                                               double noise_power = 0.0, std::uint64_t seed = 1) {
  using namespace mmeloc::radar_driver;
  const double half_lambda_m = kSpeedOfLight / a.design_frequency_hz / 2.0;
  const std::vector<int> rx = c.rx_channels();
  const int n_slots = c.chirps_per_loop();
  const int n_rx = static_cast<int>(rx.size());
  RadarCube cube({c.num_loops, n_slots * n_rx, c.num_adc_samples});
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, std::sqrt(noise_power / 2.0));
  const double two_pi = 2.0 * std::numbers::pi;
  // Phase of S_TX at time t into its chirp (equation (1)).
  auto tx_phase = [&](double t) {
    return two_pi * c.start_frequency_hz * t + std::numbers::pi * c.slope_hz_per_s * t * t;
  };
  for (int m = 0; m < c.num_loops; ++m) {
    for (int s = 0; s < n_slots; ++s) {
      const int tx = c.tx_order[static_cast<std::size_t>(s)];
      const Eigen::Vector3d p_tx(a.tx[tx].x_half_lambda * half_lambda_m,
                                 a.tx[tx].y_half_lambda * half_lambda_m, 0.0);
      // The ramp of this chirp starts after its idle time.
      const double ramp_start = (m * n_slots + s) * c.chirp_period_s() + c.idle_time_s;
      for (int r = 0; r < n_rx; ++r) {
        const auto& e = a.rx[static_cast<std::size_t>(rx[static_cast<std::size_t>(r)])];
        const Eigen::Vector3d p_rx(e.x_half_lambda * half_lambda_m, e.y_half_lambda * half_lambda_m,
                                   0.0);
        for (int n = 0; n < c.num_adc_samples; ++n) {
          const double t = c.adc_start_time_s + n / c.sample_rate_hz;  // into the ramp
          std::complex<double> x = 0.0;
          for (const Target& g : targets) {
            const Eigen::Vector3d p = g.p0_R + g.v_R * (ramp_start + t);
            const double tau = ((p - p_tx).norm() + (p - p_rx).norm()) / kSpeedOfLight;
            const std::complex<double> s_tx = std::polar(1.0, tx_phase(t));
            const std::complex<double> s_rx = g.amplitude * std::polar(1.0, tx_phase(t - tau));
            x += s_tx * std::conj(s_rx);
          }
          if (noise_power > 0) x += std::complex<double>(gauss(rng), gauss(rng));
          cube.at(m, s * n_rx + r, n) = std::complex<float>(x);
        }
      }
    }
  }
  return cube;
}

/// The IWR1843BOOST layout of the default pad calibration (lambda/2 units at 78.5 GHz).
inline mmeloc::geometry::RadarAntennaGeometry iwr1843_layout() {
  mmeloc::geometry::RadarAntennaGeometry g;
  g.design_frequency_hz = 78.5e9;
  g.tx = {{0.0, 0.0}, {2.0, 1.0}, {4.0, 0.0}};
  g.rx = {{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}, {3.0, 0.0}};
  return g;
}

}  // namespace synthetic
