#pragma once
// The TI mmWave SDK 3.x CLI configuration (".cfg": one command per line, '%' comments) as a typed
// chirp configuration with the figures the processing chain derives from it.
//
// Only frame mode (dfeDataOutputMode 1) with one profile in use is supported: that is what the
// out-of-box demo and the host-side chain run. Every command is checked for its argument count
// and types; unknown commands and inconsistent settings are errors that name the line.
//
// Standard library only (compiled standalone into the fuzz targets).

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mmeloc::radar_driver {

inline constexpr double kSpeedOfLight = 299792458.0;  ///< [m/s]

/// `profileCfg`: one chirp profile, in the CLI's units.
struct ProfileCfg {
  int profile_id = 0;
  double start_frequency_ghz = 0.0;  ///< [GHz]
  double idle_time_us = 0.0;         ///< [us] before each ramp
  double adc_start_time_us = 0.0;    ///< [us] from ramp start to the first ADC sample
  double ramp_end_time_us = 0.0;     ///< [us] ramp duration
  int tx_out_power_backoff = 0;      ///< [dB] code
  int tx_phase_shifter = 0;
  double freq_slope_mhz_per_us = 0.0;  ///< [MHz/us]
  double tx_start_time_us = 0.0;       ///< [us]
  int num_adc_samples = 0;
  double dig_out_sample_rate_ksps = 0.0;  ///< [ksps]
  int hpf_corner_freq1 = 0;               ///< code (0: 175 kHz ...)
  int hpf_corner_freq2 = 0;               ///< code
  int rx_gain = 0;                        ///< [dB] (with optional RF gain target bits)
  int line = 0;                           ///< 1-based line of the command
};

/// `chirpCfg`: chirps start_idx..end_idx use profile `profile_id` and transmit on `tx_mask`.
struct ChirpCfg {
  int start_idx = 0;
  int end_idx = 0;
  int profile_id = 0;
  double start_freq_var_mhz = 0.0;         ///< [MHz]
  double freq_slope_var_khz_per_us = 0.0;  ///< [kHz/us]
  double idle_time_var_us = 0.0;           ///< [us]
  double adc_start_time_var_us = 0.0;      ///< [us]
  unsigned tx_mask = 0;                    ///< bit k: TX(k+1)
  int line = 0;
};

/// `frameCfg`.
struct FrameCfg {
  int chirp_start_idx = 0;
  int chirp_end_idx = 0;
  int num_loops = 0;
  int num_frames = 0;             ///< 0: run until sensorStop
  double frame_period_ms = 0.0;   ///< [ms]
  int trigger_select = 1;         ///< 1: software, 2: hardware
  double trigger_delay_ms = 0.0;  ///< [ms]
  int line = 0;
};

/// `cfarCfg` for one direction (the demo's on-chip CFAR; kept for the node and tools).
struct CfarCfg {
  int proc_direction = 0;  ///< 0: range, 1: Doppler
  int average_mode = 0;    ///< 0: CA, 1: CAGO, 2: CASO
  int window_length = 0;   ///< [bins] training cells, one side
  int guard_length = 0;    ///< [bins]
  int noise_divisor_shift = 0;
  int cyclic_mode = 0;
  double threshold_db = 0.0;  ///< [dB]
  bool peak_grouping = false;
};

/// The demo's processing and output settings (commands that do not shape the chirps).
struct DemoSettings {
  bool gui_detected_objects = false;  ///< guiMonitor: TLV 1 (and 7 if set to 1)
  int gui_detected_objects_mode = 0;  ///< guiMonitor arg 2: 0 off, 1 points + side info, 2 points
  bool gui_range_profile = false;     ///< TLV 2
  bool gui_noise_profile = false;     ///< TLV 3
  bool gui_azimuth_heatmap = false;   ///< TLV 4
  bool gui_range_doppler_heatmap = false;  ///< TLV 5
  bool gui_stats = false;                  ///< TLV 6 (and 9)
  std::vector<CfarCfg> cfar;               ///< one per direction given
  bool multi_obj_beamforming = false;
  double multi_obj_beamforming_threshold = 0.0;
  bool clutter_removal = false;
  bool calib_dc_range_sig = false;
  bool extended_max_velocity = false;
  bool low_power = false;
  double range_bias_m = 0.0;                ///< [m] compRangeBiasAndRxChanPhase
  std::vector<double> rx_phase_comp_re_im;  ///< (re, im) per virtual antenna, TX-slot major
  /// [deg] aoaFovCfg: min, max azimuth, min, max elevation
  std::array<double, 4> aoa_fov_deg = {-90.0, 90.0, -90.0, 90.0};
  bool bpm = false;
};

/// A parsed .cfg: the commands as given plus the figures of the chirp sequence in SI units.
///
/// The host chain only needs the SI members below; a simulator may fill those directly. Their
/// defaults are the shipped 200 Hz IWR1843 profile (config/radar/iwr1843_200hz.cfg).
struct ChirpConfig {
  // --- The chirp sequence in SI units (from profileCfg / chirpCfg / frameCfg / channelCfg) ---
  double start_frequency_hz = 77e9;  ///< [Hz] f_c of the paper's equation (1)
  double slope_hz_per_s = 70e12;     ///< [Hz/s] K of equation (1)
  double idle_time_s = 7e-6;         ///< [s] between ramps
  double adc_start_time_s = 5e-6;    ///< [s] ramp start to first sample
  double ramp_end_time_s = 57e-6;    ///< [s] ramp duration
  int num_adc_samples = 256;
  double sample_rate_hz = 5e6;            ///< [Hz] ADC output rate
  bool complex_adc = true;                ///< adcCfg complex1x/2x (true) or real (false)
  std::vector<int> tx_order = {0, 2, 1};  ///< TX index (0 = TX1) of each chirp of a loop
  int num_loops = 16;                     ///< chirps per TX per frame
  double frame_period_s = 5e-3;           ///< [s]
  unsigned rx_mask = 0xF;                 ///< channelCfg receivers (bit k: RX(k+1))
  unsigned tx_mask = 0x7;                 ///< channelCfg transmitters
  double range_bias_m = 0.0;              ///< [m] subtracted from every range (calibration)

  // --- The commands as given (empty / default when the config was built by hand) ---
  std::vector<ProfileCfg> profiles;
  std::vector<ChirpCfg> chirps;
  std::optional<FrameCfg> frame;
  DemoSettings demo;
  std::vector<std::string> warnings;  ///< non-fatal findings, each naming its line

  // --- Derived figures ---
  int num_rx() const;                    ///< receivers enabled
  std::vector<int> rx_channels() const;  ///< receiver indices enabled (0 = RX1), ascending
  int chirps_per_loop() const { return static_cast<int>(tx_order.size()); }
  int chirps_per_frame() const { return chirps_per_loop() * num_loops; }
  int num_virtual_antennas() const { return chirps_per_loop() * num_rx(); }
  double adc_sampling_time_s() const { return num_adc_samples / sample_rate_hz; }  ///< [s]
  /// [Hz] B = K * T_adc, the bandwidth swept while sampling.
  double bandwidth_hz() const { return slope_hz_per_s * adc_sampling_time_s(); }
  /// [m] c / (2 B).
  double range_resolution_m() const { return kSpeedOfLight / (2.0 * bandwidth_hz()); }
  /// [m] c f_s / (2 K) for complex sampling (beat frequencies up to f_s), half that for real.
  double max_range_m() const;
  /// [Hz] centre of the band swept while sampling: the carrier of the phase measurements.
  double centre_frequency_hz() const;
  double wavelength_m() const { return kSpeedOfLight / centre_frequency_hz(); }  ///< [m]
  double chirp_period_s() const { return idle_time_s + ramp_end_time_s; }        ///< [s]
  /// [s] time between two chirps of the same TX (TDM-MIMO Doppler sampling interval).
  double loop_period_s() const { return chirps_per_loop() * chirp_period_s(); }
  /// [m/s] +- lambda / (4 T_loop): the unambiguous radial velocity.
  double max_velocity_mps() const { return wavelength_m() / (4.0 * loop_period_s()); }
  /// [m/s] lambda / (2 N_loops T_loop).
  double doppler_resolution_mps() const;
  double active_frame_time_s() const { return num_loops * loop_period_s(); }  ///< [s]
  double frame_rate_hz() const { return 1.0 / frame_period_s; }               ///< [Hz]
  /// [Hz] highest beat frequency the sampling passes (f_s complex, f_s / 2 real).
  double max_if_frequency_hz() const { return complex_adc ? sample_rate_hz : sample_rate_hz / 2; }
};

/// One problem in a .cfg, located by its 1-based line (0: the file as a whole).
struct CfgError {
  int line = 0;
  std::string message;
  /// "line N: message" ("cfg: message" for line 0).
  std::string to_string() const;
};

/// Result of parsing a .cfg text: `config` is set only when there is no error.
struct ChirpConfigParse {
  std::optional<ChirpConfig> config;
  std::vector<CfgError> errors;
  bool ok() const { return config.has_value(); }
};

/// Parses .cfg text (LF or CRLF line ends). Collects every error rather than stopping at the first.
ChirpConfigParse parse_chirp_config(std::string_view text);

/// Thrown by load_chirp_config; what() is "<file>:<line>: <message>" for the first error,
/// followed by the count of further errors.
class ChirpConfigError : public std::runtime_error {
 public:
  ChirpConfigError(const std::string& file, std::vector<CfgError> errors);
  const std::vector<CfgError>& errors() const { return errors_; }

 private:
  std::vector<CfgError> errors_;
};

/// Reads and parses a .cfg file; throws ChirpConfigError (also when it cannot be read).
ChirpConfig load_chirp_config(const std::string& file);

/// A command line of a .cfg to send to the sensor: comments and blank lines removed, whitespace
/// normalised to single spaces.
struct CfgCommandLine {
  int line = 0;  ///< 1-based line in the file
  std::string text;
};
std::vector<CfgCommandLine> cfg_command_lines(std::string_view text);

}  // namespace mmeloc::radar_driver
