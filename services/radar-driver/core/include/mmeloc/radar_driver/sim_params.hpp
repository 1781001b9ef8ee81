#pragma once
// Parameters of the raw-signal radar simulator (RadarSimulator): the radar equation and receiver
// noise, the drone's scattering model, multipath, static clutter and the ground-truth labelling
// rule. Read from the `sim:` section of config/radar-driver/radar_driver.yaml (strict: every key
// required); the defaults below are that file's values.

#include <array>
#include <vector>

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::radar_driver {

/// Receiver noise and the radar equation that scales every scatterer.
///
/// A scatterer of RCS sigma reached over a transmit leg R_tx and a receive leg R_rx (both the
/// unfolded path lengths, so a bounce off a wall lengthens the leg it is on) returns an IF tone of
/// amplitude
///   A = A_ref sqrt(sigma / sigma_ref) R_ref^2 / (R_tx R_rx) sqrt(G(theta_tx) G(theta_rx)),
/// with A_ref chosen so that the reference target (sigma_ref at R_ref on boresight) reaches
/// `reference_snr_db` as matched-filter SNR over one virtual antenna's N samples and L loops:
/// A_ref^2 = noise_power 10^(snr_ref / 10) / (N L). The Hann-windowed chain (range and Doppler)
/// reports about 3.5 dB less for a bin-centred target (the windows' processing loss), and the
/// non-coherent sum over the antennas leaves the ratio to the noise floor unchanged.
struct SimRadarEquationParams {
  double noise_power_counts2 = 16.0;  ///< [counts^2] complex noise power per IF sample (I, Q half)
  double reference_snr_db = 33.0;     ///< [dB] matched-filter SNR of the reference target
  double reference_rcs_m2 = 0.01;     ///< [m^2] sigma_ref
  double reference_range_m = 4.0;     ///< [m] R_ref
  /// One-way power pattern of the patch antennas, G(theta) = cos^q(theta off boresight).
  double element_pattern_exponent = 2.0;
  double pattern_floor_db = -25.0;  ///< [dB] one-way floor of G in the front half-space (sidelobes)
};

/// The drone's scattering centres and propellers.
struct SimDroneParams {
  /// Share of the drone's RCS carried by the blades (the rest by the body's centres).
  double blade_rcs_fraction = 0.15;
  /// [1] points along each blade as fractions of its radius (tip = 1).
  std::vector<double> blade_point_radii = {0.55, 0.9};
  /// Aspect lobe of a centre: weight floor + (1 - floor) max(0, n . u_back)^p, n its outward
  /// normal and u_back the unit vector from it to the radar.
  double aspect_exponent = 2.0;
  double aspect_floor = 0.3;  ///< [1]
  /// Slow random walk of each centre's weight (Ornstein-Uhlenbeck in dB, from the seed): the
  /// scattering-centre drift of the paper.
  double drift_sigma_db = 3.0;         ///< [dB] stationary standard deviation
  double drift_time_constant_s = 0.5;  ///< [s] correlation time
};

/// Specular images of moving objects through the scene's planes (ceiling mesh, ceiling, walls,
/// ground): the radar -> object -> plane -> radar paths and the double bounce
/// radar -> plane -> object -> plane -> radar.
struct SimMultipathParams {
  bool enabled = true;
  int centres = 2;              ///< strongest body centres of each drone imaged (0: none)
  bool double_bounce = true;    ///< also the path that bounces both ways
  double bounce_loss_db = 3.0;  ///< [dB] per bounce beyond the plane's reflectivity (roughness)
  /// [dB] a path whose amplitude is further below the object's direct return is dropped.
  double min_relative_db = -30.0;
};

/// Discrete reflectors on the static scene, placed once from the seed.
struct SimClutterParams {
  double fov_half_angle_deg = 60.0;  ///< [deg] cone around boresight reflectors are drawn in
  /// Rays drawn uniformly in direction cosines inside the cone; a reflector where each first hits
  /// an opaque surface (walls, ceiling, ground, boxes) within the chirp's range.
  int surface_reflectors = 60;
  int mesh_reflectors = 60;       ///< reflectors on the ceiling mesh (indoor with a mesh only)
  double reflector_rcs_m2 = 0.1;  ///< [m^2] median per reflector at radar reflectivity 1
  double rcs_spread_db = 6.0;     ///< [dB] standard deviation of the log-normal RCS spread
  /// The protective net is light and loosely hung: a share of its patches flutter in the room's
  /// air currents (and the drone's inflow) by a sin(2 pi f t + phi) along its normal, with
  /// amplitudes of millimetres to centimetres; moving at up to a few tenths of a m/s they are
  /// partly passed by clutter removal, one-sided in Doppler.
  double mesh_flutter_fraction = 0.5;
  std::array<double, 2> mesh_flutter_amplitude_m = {2e-3, 2e-2};  ///< [m] uniform in [min, max]
  std::array<double, 2> mesh_flutter_frequency_hz = {0.5, 4.0};   ///< [Hz] uniform in [min, max]
  /// A share of the other surfaces' reflectors vibrates a little (ducts, panels hum).
  double surface_vibrating_fraction = 0.05;
  std::array<double, 2> surface_vibration_amplitude_m = {1e-4, 1e-3};  ///< [m] uniform
  std::array<double, 2> surface_vibration_frequency_hz = {2.0, 20.0};  ///< [Hz] uniform
  /// Fixtures under the ceiling (lamps, cable trays, ducts, sprinkler pipes; indoor only):
  /// strong static metallic reflectors, placed in the cone `fixture_drop_m` below the ceiling.
  int ceiling_fixtures = 12;
  double fixture_rcs_m2 = 3.0;  ///< [m^2] median (same log-normal spread)
  double fixture_drop_m = 0.3;  ///< [m] below the ceiling
  /// The specular return of every plane the radar faces (ceiling, mesh): the radar's image at
  /// twice the plane's distance d, RCS pi d^2 rho (the image theory of a flat mirror).
  bool plane_speculars = true;
};

/// Micro-vibration of the sensor platform along the radar's boresight (floor, fans, the rotor
/// wash on the pad): delta(t) = sum_k a_k sin(2 pi f_k t + phi_k), tones and phases from the
/// seed. It modulates every static return's phase by -4 pi delta u_z / lambda, which clutter
/// removal does not cancel: a residual of strong static clutter at the +-1 Doppler bins. (A
/// real phase modulation puts equal power at +k and -k: each side falls in the other's Doppler
/// CFAR window, so the chain rarely reports it.) Synthesised to first order in
/// 4 pi delta / lambda (keep the amplitude well below 0.3 mm).
struct SimPlatformParams {
  double vibration_rms_m = 1.5e-5;  ///< [m] rms of delta (0: a perfectly still platform)
  std::array<double, 2> vibration_frequency_hz = {30.0, 120.0};  ///< [Hz] tones drawn in
  int vibration_tones = 3;
};

/// How a detection gets its ground-truth label (see label_points): resolution-scaled distance
/// to each scatterer in range, radial velocity (wrapped) and direction.
struct SimLabelParams {
  double range_scale_bins = 1.5;     ///< [range bins] distance scale in range
  double velocity_scale_bins = 1.0;  ///< [Doppler bins] distance scale in radial velocity
  double angle_scale_deg = 10.0;     ///< [deg] distance scale in direction
  double gate = 3.0;                 ///< [1] normalised distance beyond which nothing matches
};

/// What the simulator synthesises (tests switch parts off).
struct SimEnable {
  bool drone = true;         ///< the target drone's body centres
  bool propellers = true;    ///< its blades (micro-Doppler)
  bool multipath = true;     ///< images of drones through the scene's planes
  bool clutter = true;       ///< static scene reflectors
  bool distractors = true;   ///< balls, birds, lights
  bool other_drones = true;  ///< other drones (body and blades)
  bool noise = true;         ///< thermal noise
};

struct SimParams {
  SimRadarEquationParams radar;
  SimDroneParams drone;
  SimMultipathParams multipath;
  SimClutterParams clutter;
  SimPlatformParams platform;
  SimLabelParams labels;
  SimEnable enable;
  /// Moving scatterers synthesised per frame at most (the cost is linear in them); the weakest
  /// beyond are dropped (and counted).
  int max_dynamic_scatterers = 200;
};

/// Reads SimParams from a mapping (every key required; the keys of the `sim:` section of
/// config/radar-driver/radar_driver.yaml except the scenario and seed).
SimParams parse_sim_params(const config::Reader& r);

}  // namespace mmeloc::radar_driver
