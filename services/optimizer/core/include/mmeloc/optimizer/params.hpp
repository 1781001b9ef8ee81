#pragma once
/// @file
/// GAJO parameters (config/optimizer/optimizer.yaml, `version: 1`). Every value is required; the
/// YAML documents each one. Sigmas are one standard deviation of the measurement noise they model.

#include <string>

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::optimizer {

/// Noise model of the factors (paper §4.2.2, eq. 11-13).
struct FactorParams {
  double sigma_event_px = 1.5;        ///< [px] sigma_ET, box-centre noise per image axis (eq. 12)
  double sigma_range_m = 0.05;        ///< [m] sigma_D, radar range noise (eq. 13)
  double sigma_direction_rad = 0.05;  ///< [rad] sigma_v, radar direction noise per tangent axis
  double sigma_translation_m = 0.05;  ///< [m] sigma_U, radar translation noise per axis (eq. 13)
  /// [m^2/s^3] q, power spectral density of the white acceleration that the constant-velocity
  /// prior (eq. 11) tolerates; its residual has sigma^2 = q dt2^2 (dt1 + dt2) / 3.
  double accel_psd = 4.0;
  /// [m/s] speed uncertainty of the second variable, before two estimates define a velocity.
  double initial_speed_sigma_mps = 3.0;
};

enum class LossKind { Huber, Cauchy };

/// Robust loss on every measurement factor (ET, range, direction, translation), on the whitened
/// residual r (units of sigma): Huber rho(s) = s for s <= c^2, 2 c sqrt(s) - c^2 beyond;
/// Cauchy rho(s) = c^2 log(1 + s / c^2); s = |r|^2. Same definitions as Ceres' HuberLoss(c) and
/// CauchyLoss(c).
struct RobustParams {
  LossKind kind = LossKind::Huber;
  double scale = 3.0;  ///< [sigma] c, in units of the factor's whitened residual
};

/// Short-term inter-SAE tracking (eq. 15): Gauss-Newton on the newest variable only.
struct ShortTermParams {
  int max_iterations = 6;           ///< [1] Gauss-Newton iterations at most
  double step_tolerance_m = 1e-10;  ///< [m] stop when the step is shorter
};

/// Local location optimisation (eq. 16) and its incremental solver (§5.1).
struct WindowParams {
  int size = 30;  ///< [variables] W, the most variables the window holds (older are marginalised)
  /// Motion-aware adaptive scheme (§4.2.4) on: optimise [i-j, i] only when the IMU prediction from
  /// i-j disagrees with the output by more than motion_threshold_m. Off: optimise the whole
  /// window after every measurement.
  bool adaptive = true;
  double motion_threshold_m = 0.03;       ///< [m] Delta of §4.2.4
  double relinearise_threshold_m = 1e-6;  ///< [m] re-linearise a variable that moved this far
  /// [1] re-linearise the variables of a robust factor whose weight changed by this fraction
  double relinearise_weight_tolerance = 1e-5;
  int max_relinearisations = 10;  ///< [1] re-linearise + re-factor rounds per solve
  /// [variables] longest factor span allowed (a translation factor to a radar variable further
  /// back is dropped); bounds the band of R.
  int max_factor_span = 8;
};

/// IMU use in the motion-aware scheme and in velocity estimates.
struct ImuParams {
  double timeout_s = 0.05;           ///< [s] IMU older than this cannot cover an interval
  double buffer_s = 2.0;             ///< [s] IMU history kept
  double velocity_baseline_s = 0.2;  ///< [s] baseline of the (IMU-corrected) secant velocity
};

/// Missing-modality handling.
struct ModalityParams {
  double event_timeout_s =
      0.05;                      ///< [s] no event box for this long: DegradedNoRadar -> ...NoEvents
  double radar_timeout_s = 0.1;  ///< [s] no new radar scan for this long: DegradedNoRadar
  double lost_timeout_s = 1.0;   ///< [s] no usable measurement for this long: Lost (window reset)
  double radar_max_age_s =
      0.02;  ///< [s] a radar scan older than this at the measurement is ignored
};

/// The node's output when measurements stop (PredictionTimer).
struct OutputParams {
  double predict_after_s = 0.02;  ///< [s] no measurement for this long: publish predictions
  double predict_rate_hz = 200;   ///< [Hz] rate of those predictions (flight controller > 150 Hz)
};

struct Params {
  FactorParams factors;
  RobustParams robust;
  ShortTermParams short_term;
  WindowParams window;
  ImuParams imu;
  ModalityParams modalities;
  OutputParams output;
};

/// Version of the optimizer YAML this code reads.
inline constexpr int kParamsVersion = 1;

/// Reads the keys of config/optimizer/optimizer.yaml (everything but `version`) strictly: a
/// missing, mistyped or out-of-range key is a config::ConfigError naming it.
Params parse_params(const config::Reader& r);

/// Loads and checks a whole file (`version: 1`, no unknown keys); throws config::ConfigError.
Params load_params(const std::string& file);

}  // namespace mmeloc::optimizer
