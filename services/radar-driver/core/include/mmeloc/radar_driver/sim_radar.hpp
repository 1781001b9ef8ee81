#pragma once
// The raw-signal radar simulator: the IF samples of every chirp on every virtual antenna of one
// frame, synthesised from the scenario world as the sum of its scatterers (the paper's equations
// (1)-(2)), in the RadarCube the host FMCW chain (FmcwProcessor) takes from a DCA1000 capture.
//
// Signal model (the chain's documented phase convention, TI complex baseband IF = S_TX conj S_RX).
// A path of length L(t) (transmitter -> scatterer(s) -> receiver, measured from the array origin)
// has delay tau = L / c. Chirp c (loop m, TX slot s) starts at t_c = frame start + (m N_tx + s)
// T_chirp, its ramp after the idle time; sample n is taken t_n = t_adc + n / f_s into the ramp, at
// instantaneous frequency f_0 + K t_n. Its IF sample on virtual element (TX t, RX r) is
//
//   x[c, v, n] = sum_paths A exp(j (2 pi (f_0 + K t_adc) tau_c - pi K tau_c^2 + phi_0))
//                           exp(j 2 pi (K tau_c + f_mid tau'_c) n / f_s)
//                           exp(-j 2 pi f_mid (p_t . u_tx + p_r . u_rx) / c)  + noise,
//
// tau_c and its rate tau'_c evaluated at the chirp's first sample from the scatterer's motion at
// that instant (so a moving scatterer's range advances from TX slot to TX slot and loop to loop,
// and the blades' micro-Doppler shifts each chirp's beat frequency), u_tx / u_rx the departure
// and arrival directions (equal for a direct return), p_t, p_r the element positions, f_mid the
// frequency at the middle of the sampling window (where the range FFT's phase is read). The
// per-sample factor is produced by complex rotation (a per-sample phasor), never by sin / cos per
// sample; reflectors that do not move are summed once at construction.
//
// Deterministic: the same world, calibration, configuration, seed and sequence of synthesize()
// calls give bit-identical cubes.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/radar_cube.hpp"
#include "mmeloc/radar_driver/sim_params.hpp"
#include "mmeloc/radar_driver/sim_truth.hpp"

namespace mmeloc::scenario {
class World;
}

namespace mmeloc::radar_driver {

/// An extra point scatterer given directly in the radar frame (calibration targets, tests).
struct SimPointTarget {
  Eigen::Vector3d p_R = Eigen::Vector3d::UnitZ();  ///< [m] position at the frame's start
  Eigen::Vector3d v_R = Eigen::Vector3d::Zero();   ///< [m/s] constant velocity
  double rcs_m2 = 0.01;                            ///< [m^2]
  int id = -1;                                     ///< object_id of its truth (kind kDistractor)
};

/// Counters of the last synthesised frame.
struct SimFrameStats {
  int dynamic_scatterers = 0;  ///< moving scatterers synthesised
  int dropped_scatterers = 0;  ///< moving scatterers beyond max_dynamic_scatterers (weakest)
  int static_scatterers = 0;   ///< reflectors in the precomputed static part
};

class RadarSimulator {
 public:
  /// Places the static reflectors (from the seed) and sums them into the static part of the
  /// cube. `world` must outlive the simulator. Throws std::invalid_argument when the chirp
  /// configuration and the antenna geometry do not fit (a TX or RX the geometry lacks).
  RadarSimulator(const scenario::World& world, const geometry::Calibration& calibration,
                 const ChirpConfig& chirp, const SimParams& params, std::uint64_t seed);
  ~RadarSimulator();
  RadarSimulator(const RadarSimulator&) = delete;
  RadarSimulator& operator=(const RadarSimulator&) = delete;
  RadarSimulator(RadarSimulator&&) noexcept;
  RadarSimulator& operator=(RadarSimulator&&) noexcept;

  /// The cube shape synthesize() writes: FmcwProcessor::input_shape() for the same chirp.
  RadarCubeShape shape() const;

  /// Synthesises the frame whose first chirp starts at `frame_start_ns` (scenario time [ns]).
  /// `cube` is resized to shape(), its stamp set to frame_start_ns; `truth` is replaced by every
  /// scatterer of the frame (moving ones first, then the static reflectors).
  void synthesize(std::int64_t frame_start_ns, RadarCube& cube, std::vector<ScattererTruth>& truth);

  /// Extra point scatterers added to every following frame (replacing earlier ones).
  void set_point_targets(std::vector<SimPointTarget> targets);

  /// [counts] IF amplitude of a scatterer of RCS `rcs_m2` over legs `r_tx_m`, `r_rx_m` on
  /// boresight (the radar equation of SimRadarEquationParams).
  double amplitude_counts(double rcs_m2, double r_tx_m, double r_rx_m) const;
  /// [dB] matched-filter SNR (N L A^2 / noise power) of a tone of `amplitude` [counts].
  double expected_snr_db(double amplitude) const;

  /// Radar frame R in the world W: p_W = T_WR p_R (= T_WE T_ER).
  const Eigen::Isometry3d& T_WR() const;
  /// The static reflectors (radar-frame truth, identical in every frame).
  const std::vector<ScattererTruth>& static_scatterers() const;
  const SimFrameStats& last_stats() const;
  const SimParams& params() const;
  const ChirpConfig& chirp() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mmeloc::radar_driver
