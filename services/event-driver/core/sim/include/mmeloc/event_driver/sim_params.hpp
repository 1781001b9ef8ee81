/// @file
/// Parameters of the simulated event camera (the `sim:` section of
/// config/event-driver/event_driver.yaml). The defaults here are the shipped file's values, so a
/// test can build a SimParams{} and change one field; the YAML reader itself has no defaults.
#pragma once

#include <cstdint>

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::event_driver::sim {

/// Change detector of every pixel.
struct PixelParams {
  double contrast_on = 0.25;     ///< [log intensity] nominal ON threshold C_on
  double contrast_off = 0.25;    ///< [log intensity] nominal OFF threshold C_off
  double mismatch_sigma = 0.04;  ///< [-] per-pixel threshold spread, relative (C (1 + s N(0,1)))
  double refractory_us = 100.0;  ///< [us] dead time after each event
};

/// Photoreceptor bandwidth. A first-order low-pass on log intensity whose cutoff grows with the
/// pixel's irradiance I (white-equivalent lux: the scene illuminance under which a white
/// Lambertian surface would look as bright):
///   f_c(I) = clamp(cutoff_hz (I / reference_lux)^intensity_exponent, min_cutoff_hz, max_cutoff_hz)
/// A pixel that turns dark therefore responds more slowly than one that turns bright, and the
/// whole sensor slows down in weak light: short dips (blade tips) lose contrast.
struct PhotoreceptorParams {
  bool enabled = true;              ///< false: infinite bandwidth (y = u)
  double cutoff_hz = 135.0;         ///< [Hz] at reference_lux
  double reference_lux = 100.0;     ///< [lx] white-equivalent irradiance of cutoff_hz
  double intensity_exponent = 0.5;  ///< [-] 1: cutoff proportional to the photocurrent
  double min_cutoff_hz = 5.0;       ///< [Hz]
  double max_cutoff_hz = 5000.0;    ///< [Hz] circuit limit in bright light
  double dark_lux = 0.5;            ///< [lx] dark current, white-equivalent: L = ln(I + dark)
};

/// Photon shot noise: each constant-input stretch of a pixel's input gets a Gaussian offset of
/// sigma = 1 / sqrt(electrons over one time constant) = 1 / sqrt(k I max(tau, 1 ms)) in log
/// intensity. One draw stands for the whole stretch; the 1 ms floor on the window (a
/// simplification) keeps a fast photoreceptor in bright light from making it noisier.
struct ShotNoiseParams {
  bool enabled = true;
  double electrons_per_lux_s = 5000.0;  ///< [e/(lx s)] k: photo-electrons per white-equiv. lux
};

/// Background activity: a Poisson process on every pixel, rate
///   r(E) = rate_hz (reference_lux / E)^illumination_exponent,  E = scene illuminance,
/// so weak light is noisier, as on real sensors.
struct BackgroundActivityParams {
  double rate_hz = 0.8;                ///< [Hz/pixel] at reference_lux, both polarities
  double reference_lux = 400.0;        ///< [lx]
  double illumination_exponent = 0.5;  ///< [-]
  double on_fraction = 0.5;            ///< [0..1] share of ON events
};

/// A few pixels firing on their own at high rates (Poisson, both polarities), positions and
/// rates drawn from the seed, rates log-uniform in [min_rate_hz, max_rate_hz].
struct HotPixelParams {
  int count = 20;
  double min_rate_hz = 100.0;   ///< [Hz]
  double max_rate_hz = 1000.0;  ///< [Hz]
};

/// What the camera sees of a drone from below. The scenario's body box includes the unfolded
/// propellers, so the opaque part is modelled inside it: a central fuselage, one arm from the
/// centre to each hub, a motor disc at each hub. Blades are flat, their chord varying linearly
/// from the motor to the tip.
struct DroneAppearanceParams {
  double fuselage_length_fraction = 0.55;  ///< [-] of the box length (x_D)
  double fuselage_width_fraction = 0.25;   ///< [-] of the box width (y_D)
  double arm_width_m = 0.012;              ///< [m]
  double hub_radius_fraction = 0.15;       ///< [-] motor disc radius / rotor radius
  double root_chord_fraction = 0.20;       ///< [-] blade chord at the motor / rotor radius
  double tip_chord_fraction = 0.08;        ///< [-] blade chord at the tip / rotor radius
};

/// How bright things are, as white-equivalent illuminance (radiance = reflectance x lighting).
/// Indoors the overhead background (ceiling, mesh, walls) is lit by the room's light E, and
/// the downward faces of objects in the room (drones, balls, birds), lit mostly by light
/// bounced off the floor and walls, by indoor_underside_lighting x E. Outdoors the sky is a
/// source of sky_luminance_factor x E and downward faces are lit by the ground (its
/// reflectance x E).
struct RadiometryParams {
  double indoor_underside_lighting = 0.5;  ///< [-] lighting of objects' undersides / E
  double sky_luminance_factor = 1.0;       ///< [-] sky radiance / white surface under E
};

struct SimParams {
  PixelParams pixel;
  PhotoreceptorParams photoreceptor;
  ShotNoiseParams shot_noise;
  BackgroundActivityParams background_activity;
  HotPixelParams hot_pixels;
  DroneAppearanceParams drone;
  RadiometryParams radiometry;
  /// [us] internal step: scene geometry is evaluated at multiples of it and interpolated in
  /// between (blade crossings stay exact); independent of the caller's slice length.
  std::int64_t time_step_us = 8000;
};

/// Reads a `sim:`-style section strictly (every key required, ranges checked).
SimParams parse_sim_params(const config::Reader& r);

}  // namespace mmeloc::event_driver::sim
