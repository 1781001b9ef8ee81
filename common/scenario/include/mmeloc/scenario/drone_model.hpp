#pragma once
// Multirotor geometry and sensor-facing properties: the built-in catalogue (the paper's three DJI
// drones, a generic hexacopter and the airframes of docs/airframes.md) and the blade-phase model the radar's micro-Doppler and the
// event camera's propeller flicker are drawn from.

#include <Eigen/Core>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace mmeloc::scenario {

/// Direction a rotor turns, seen from above (looking down -z_D).
enum class SpinDirection { kCounterClockwise, kClockwise };

/// How the catalogue places the rotors in the body frame D (x forward, y left, z up).
enum class RotorLayout {
  /// Four rotors at (+-(L/2 - r), +-(W/2 - r)): each disc touches two sides of the footprint.
  /// Order and spin as PX4's quad-x: front-right CCW, rear-left CCW, front-left CW, rear-right CW.
  kQuadX,
  /// Six rotors on a circle at azimuths 30 + 60k deg, radius as large as the footprint allows;
  /// spins alternate CCW, CW, ... around the circle.
  kHexX,
  /// Four rotors on the body axes at L/2 - r (front, rear) and W/2 - r (left, right); ArduPilot's
  /// quad '+': right and left CCW, front and rear CW.
  kQuadPlus,
  /// kQuadX's hubs with every spin reversed (ArduPilot's H frame: the arms' yaw torque helps).
  kQuadH,
  /// Eight rotors on a circle at azimuths 22.5 + 45k deg, radius as large as the footprint allows;
  /// spins alternate CCW, CW, ... around the circle.
  kOctoX,
  /// kQuadX's four arms with two rotors each (octo-quad): the upper disc as in kQuadX, the lower
  /// one coaxial_gap_m below it turning the other way.
  kCoaxialX8,
  /// Rotor positions given explicitly in the scenario file.
  kCustom,
};

struct Rotor {
  Eigen::Vector3d p_in_D = Eigen::Vector3d::Zero();  ///< [m] hub position, body frame
  double radius_m = 0.0;                             ///< [m] blade tip radius
  int blade_count = 2;
  double rev_per_s = 0.0;  ///< [rev/s] constant rotor speed (hover)
  SpinDirection spin = SpinDirection::kCounterClockwise;
  double phase_offset_rad = 0.0;  ///< [rad] blade-0 phase at t = 0

  /// [rad] unwrapped angle blade 0 has swept in its spin direction: 2 pi rev_per_s t + offset.
  double phase_rad(double t_s) const;
  /// [rad] blade-0 azimuth about +z_D (counter-clockwise positive), wrapped to [-pi, pi).
  double blade_azimuth_D_rad(double t_s) const;
  /// +1 for counter-clockwise (about +z_D), -1 for clockwise.
  double spin_sign() const { return spin == SpinDirection::kCounterClockwise ? 1.0 : -1.0; }
};

/// One drone type. The body is modelled as a box of `size_m` (with unfolded propellers) centred
/// on the origin of D; the rotor discs lie in the plane z_D = +height/2 (a coaxial layout's lower
/// discs below it).
struct DroneModel {
  std::string name;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< [m] length (x_D) x width (y_D) x height
  double mass_kg = 1.0;                              ///< [kg]
  RotorLayout layout = RotorLayout::kQuadX;
  double coaxial_gap_m = 0.0;  ///< [m] kCoaxialX8: lower discs this far below the upper ones
  std::vector<Rotor> rotors;
  double rcs_m2 = 0.01;      ///< [m^2] radar cross-section at 77 GHz, seen from below
  double reflectance = 0.3;  ///< [0..1] diffuse visual reflectance of the body
};

/// A drone as a scenario file describes it: a nominal model plus its per-seed variation.
struct DroneConfig {
  DroneModel model;               ///< catalogue entry with the file's overrides applied
  double rev_per_s_spread = 0.0;  ///< [0..0.2] relative rotor-speed spread, see realise_drone
  std::optional<std::vector<double>> phase_offsets_rad;  ///< [rad] one per rotor, else random
};

/// Names of the built-in drone models, in catalogue order.
std::vector<std::string> builtin_drone_names();

/// The built-in model `name`, or nullopt. Rotor phase offsets are 0 and every rotor turns at the
/// model's nominal speed; `realise_drone` applies the per-seed variation.
std::optional<DroneModel> builtin_drone(std::string_view name);

/// Rotor hubs for a catalogue layout (any but kCustom) in a body of `size_m` with discs of
/// `radius_m`; every rotor gets `blade_count` and `rev_per_s`; discs lie in the plane
/// z_D = +height/2, kCoaxialX8's lower ones `coaxial_gap_m` below. Throws std::invalid_argument
/// when the discs do not fit in the footprint (or a coaxial pair leaves the body's height).
std::vector<Rotor> layout_rotors(RotorLayout layout, const Eigen::Vector3d& size_m, double radius_m,
                                 int blade_count, double rev_per_s, double coaxial_gap_m = 0.0);

/// Per-seed variation of a nominal model: each rotor's speed is scaled by (1 + spread u), u
/// uniform in [-1, 1], and its phase offset is drawn uniformly in [0, 2 pi) unless
/// `phase_offsets_rad` gives them (one per rotor).
DroneModel realise_drone(const DroneModel& nominal, double rev_per_s_spread,
                         const std::optional<std::vector<double>>& phase_offsets_rad,
                         std::mt19937_64& rng);

}  // namespace mmeloc::scenario
