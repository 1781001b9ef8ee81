#pragma once
// Moving things in the sensors' view that are not the target drone: thrown balls, birds, a
// blinking indicator light, a moving shadow edge, other drones. Each has a stable integer id
// (the sensor simulators' labels name it) and a kind.
//
// Ids: the target drone is 0; the i-th entry of the scenario's `distractors:` list (0-based) has
// id 1000 (i + 1), and throw k of a ball entry has id 1000 (i + 1) + k (k < 1000). Ids depend on
// the file only, never on the seed.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>
#include <vector>

#include "mmeloc/scenario/drone_model.hpp"
#include "mmeloc/scenario/trajectory.hpp"

namespace mmeloc::scenario {

inline constexpr int kTargetDroneId = 0;
inline constexpr int kDistractorIdStride = 1000;
inline constexpr int kMaxThrowsPerSource = kDistractorIdStride - 1;

enum class DistractorKind { kTennisBall, kFootball, kBird, kBlinkingLight, kShadow, kDrone };
/// "tennis_ball", "football", "bird", "blinking_light", "shadow", "drone" (the YAML names).
std::string_view to_string(DistractorKind kind);

/// Balls thrown through the view on ballistic paths. Each throw goes from a launch point to a
/// catch point in a given flight time, so its launch velocity is
///   v0 = (p_catch - p_launch - g_W T^2 / 2) / T
/// and its position p(t) = p0 + v0 tau + g_W tau^2 / 2, tau = t - t_launch, in [0, T]. Launch
/// times are listed or drawn as a Poisson process of `rate_hz` on [first, last] (from the seed);
/// each throw's launch and catch points are jittered uniformly by +-position_spread per axis and
/// its flight time by +-flight_time_spread (from the seed).
struct BallSourceConfig {
  DistractorKind kind = DistractorKind::kTennisBall;  ///< kTennisBall or kFootball
  double diameter_m = 0.067;                          ///< [m]
  double reflectance = 0.6;                           ///< [0..1]
  double rcs_m2 = 3.5e-4;                             ///< [m^2]
  std::vector<double> launch_times_s;  ///< [s] explicit launches; empty = draw from rate_hz
  double rate_hz = 0.0;                ///< [1/s] mean launch rate (Poisson)
  double first_launch_s = 0.0;         ///< [s] window of drawn launches
  double last_launch_s = 0.0;          ///< [s]
  Eigen::Vector3d from_m = Eigen::Vector3d::Zero();  ///< [m] launch point in W
  Eigen::Vector3d to_m = Eigen::Vector3d::Zero();    ///< [m] catch point in W
  double flight_time_s = 1.5;                        ///< [s]
  double position_spread_m = 0.0;                    ///< [m] per axis, uniform +-
  double flight_time_spread_s = 0.0;                 ///< [s] uniform +-
};

/// A bird crossing the scene in a straight line at constant velocity, bobbing vertically once per
/// wing beat: p(t) = p0 + v tau + (0, 0, A sin(2 pi f tau)), tau = t - t_start, active on
/// [t_start, t_end]; wing phase 2 pi f tau.
struct BirdConfig {
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();       ///< [m] position at start_time_s
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  ///< [m/s]
  double start_time_s = 0.0;                               ///< [s]
  double end_time_s = 0.0;                                 ///< [s]
  double wingspan_m = 0.3;                                 ///< [m]
  double body_length_m = 0.15;                             ///< [m]
  double wing_beat_hz = 8.0;                               ///< [Hz]
  double bob_amplitude_m = 0.03;                           ///< [m]
  double reflectance = 0.3;                                ///< [0..1]
  double rcs_m2 = 0.01;                                    ///< [m^2]
};

/// An indicator light fixed in the scene: on while frac(f t + phase) < duty.
struct BlinkingLightConfig {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< [m]
  double frequency_hz = 2.0;                             ///< [Hz]
  double duty_cycle = 0.5;                               ///< [0..1] fraction of a period on
  double phase_cycles = 0.0;                             ///< [cycles] in [0, 1)
  double diameter_m = 0.02;                              ///< [m]
  double intensity = 1.0;  ///< [relative] radiance relative to a white surface at the scene lux
  double rcs_m2 = 1e-4;    ///< [m^2]
};

enum class ShadowSurface { kCeiling, kGround };

/// A straight shadow edge sliding across a horizontal surface (a person passing a lamp, a cloud):
/// the edge passes through e(t) = e0 + v tau (tau = t - t_start) with direction perpendicular to
/// v; the shadowed half-plane is behind the edge, {p : (p - e(t)) . v < 0}. Active on
/// [t_start, t_end].
struct ShadowConfig {
  ShadowSurface surface = ShadowSurface::kCeiling;
  double height_m = 5.0;                                   ///< [m] z of the surface
  Eigen::Vector2d edge_start_m = Eigen::Vector2d::Zero();  ///< [m] (x, y) of e0
  Eigen::Vector2d velocity_mps{0.5, 0.0};                  ///< [m/s] (x, y), non-zero
  double start_time_s = 0.0;                               ///< [s]
  double end_time_s = 0.0;                                 ///< [s]
  double darkness = 0.5;  ///< [0..1] fraction of the light removed inside the shadow
};

/// Another drone hovering nearby (a radar and camera confuser).
struct OtherDroneConfig {
  DroneConfig drone;
  HoverConfig hover;
  double yaw_rad = 0.0;  ///< [rad] fixed yaw
};

using DistractorConfig =
    std::variant<BallSourceConfig, BirdConfig, BlinkingLightConfig, ShadowConfig, OtherDroneConfig>;

/// One realised throw (after the seed has drawn its launch time and jitter).
struct BallThrow {
  int id = 0;
  int source_index = 0;  ///< index in the scenario's distractor list
  int throw_index = 0;
  DistractorKind kind = DistractorKind::kTennisBall;
  double launch_time_s = 0.0;                      ///< [s]
  double flight_time_s = 0.0;                      ///< [s]
  Eigen::Vector3d p0_W = Eigen::Vector3d::Zero();  ///< [m] launch position
  Eigen::Vector3d v0_W = Eigen::Vector3d::Zero();  ///< [m/s] launch velocity
};

struct BallDetail {
  int throw_index = 0;
  double launch_time_s = 0.0;  ///< [s]
  double flight_time_s = 0.0;  ///< [s]
};
struct BirdDetail {
  double wing_phase_rad = 0.0;  ///< [rad] 2 pi f tau, unwrapped
  double wing_beat_hz = 0.0;    ///< [Hz]
  double body_length_m = 0.0;   ///< [m]
};
struct LightDetail {
  bool on = false;
  double frequency_hz = 0.0;  ///< [Hz]
  double duty_cycle = 0.0;    ///< [0..1]
  double intensity = 0.0;     ///< [relative]
};
struct ShadowDetail {
  ShadowSurface surface = ShadowSurface::kCeiling;
  Eigen::Vector3d edge_direction_W = Eigen::Vector3d::UnitY();  ///< unit, along the edge
  Eigen::Vector3d shadow_side_W = -Eigen::Vector3d::UnitX();    ///< unit, into the shadow
  double darkness = 0.0;                                        ///< [0..1]
};
struct DroneDetail {
  int other_drone_index = 0;  ///< index into World::other_drones()
};

/// One distractor at one instant.
struct DistractorState {
  int id = 0;
  DistractorKind kind = DistractorKind::kTennisBall;
  /// Whether the object is in the scene at t (a ball in flight, a bird between its start and end
  /// times, a shadow while it moves; lights and drones always). Inactive entries keep their
  /// nearest active position and zero velocity.
  bool active = false;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m] centre (a point on the edge: shadow)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  /// [m] ball diameter, bird wingspan, light diameter, drone's larger footprint side, 0 (shadow).
  double size_m = 0.0;
  double reflectance = 0.0;  ///< [0..1] visual
  double rcs_m2 = 0.0;       ///< [m^2] radar
  std::variant<BallDetail, BirdDetail, LightDetail, ShadowDetail, DroneDetail> detail;
};

/// Launch velocity that takes a ballistic body from `from` to `to` in `flight_time_s`.
Eigen::Vector3d ballistic_launch_velocity(const Eigen::Vector3d& from_W,
                                          const Eigen::Vector3d& to_W, double flight_time_s);

/// The throws a ball source makes for `seed` (sorted by launch time, at most
/// kMaxThrowsPerSource), ids assigned from `source_index`.
std::vector<BallThrow> draw_ball_throws(const BallSourceConfig& source, int source_index,
                                        std::uint64_t seed);

/// Distractor id of the `source_index`-th entry (throw 0 for a ball source).
constexpr int distractor_id(int source_index, int throw_index = 0) {
  return kDistractorIdStride * (source_index + 1) + throw_index;
}

}  // namespace mmeloc::scenario
