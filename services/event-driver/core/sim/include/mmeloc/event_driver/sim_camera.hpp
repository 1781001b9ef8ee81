/// @file
/// The simulated event camera: an upward-looking DVS (the EVK4 HD's IMX636 by default) watching
/// the scenario world, producing time-ordered events and a parallel array of ground-truth labels.
///
/// What fires (all through the per-pixel DVS model, none drawn as a picture):
///   - rotor blades: every pixel inside a projected rotor disc is crossed by each blade once per
///     blade pass; the crossing times come analytically from the world's blade phase and the
///     pixel's azimuth on the disc (ray-plane intersection in the rotor plane at both ends of a
///     step, interpolated), so no rendering at small time steps is needed;
///   - the drone's fuselage, arms and motors: a silhouette whose signed distance is evaluated at
///     each step; a pixel whose centre enters or leaves it gets a ramp of the body-to-background
///     contrast at the interpolated crossing time;
///   - balls (dark discs), birds (a body and flapping wings), a blinking light (on/off at the
///     exact switching times), a ceiling shadow (a moving edge of darker background);
///   - other drones like the target; the occluder hides part of the target (its events there
///     are dropped);
///   - background activity (Poisson per pixel, illumination dependent) and hot pixels.
/// Static structure (ceiling, mesh) fires only through noise: lighting flicker is not modelled.
///
/// Deterministic: the same world, calibration, parameters and seed give the same events for the
/// same sequence of contiguous slices, whatever the slice length. Memory is bounded (per-pixel
/// state plus one internal step of events).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "mmeloc/event_driver/event.hpp"
#include "mmeloc/event_driver/sim_labels.hpp"
#include "mmeloc/event_driver/sim_params.hpp"
#include "mmeloc/event_driver/sim_pixel.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/scenario/distractors.hpp"
#include "mmeloc/scenario/occlusion.hpp"
#include "mmeloc/scenario/scene.hpp"
#include "mmeloc/scenario/world.hpp"

namespace mmeloc::event_driver::sim {

/// A drone as the camera draws it.
struct DroneView {
  int id = scenario::kTargetDroneId;
  bool target = true;          ///< the target drone (labels kDroneBody / kPropeller)
  scenario::DroneState state;  ///< pose and rotors (hub_W, blade azimuth, speed, radius)
  Eigen::Vector3d size_m{0.25, 0.36, 0.07};  ///< [m] body box (with unfolded propellers)
  double reflectance = 0.25;                 ///< [0..1]
};

struct BallView {
  int id = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m] centre
  double diameter_m = 0.067;                      ///< [m]
  double reflectance = 0.6;                       ///< [0..1]
};

struct BirdView {
  int id = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< [m] body centre
  Eigen::Vector3d v_W = Eigen::Vector3d::UnitX();  ///< [m/s] heading (body axis)
  double wingspan_m = 0.3;                         ///< [m]
  double body_length_m = 0.15;                     ///< [m]
  double wing_phase_rad = 0.0;  ///< [rad] wing beat phase; span seen from below ~ |cos|
  double reflectance = 0.3;     ///< [0..1]
};

/// A blinking light: on while frac(f t + phase) < duty (the schedule, not one instant, so the
/// simulator can place the switching edges exactly).
struct LightView {
  int id = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  double diameter_m = 0.02;                       ///< [m]
  double frequency_hz = 2.0;                      ///< [Hz]
  double duty_cycle = 0.5;                        ///< [0..1]
  double phase_cycles = 0.0;                      ///< [cycles]
  double intensity = 1.0;  ///< [relative] radiance / white surface under the scene lux
};

/// A shadow edge on a horizontal surface at height_m: present on [start_s, end_s]; the shadow is
/// {p : (p - e(t)) . v < 0}, e(t) = edge_start_W + v (t - start_s). Only ceiling shadows are in
/// the camera's view.
struct ShadowView {
  int id = 0;
  bool on_ceiling = true;
  double height_m = 6.0;                                   ///< [m]
  Eigen::Vector2d edge_start_m = Eigen::Vector2d::Zero();  ///< [m] (x, y) of e at start_s
  Eigen::Vector2d velocity_mps{0.5, 0.0};                  ///< [m/s]
  double start_s = 0.0;                                    ///< [s]
  double end_s = 0.0;                                      ///< [s]
  double darkness = 0.5;                                   ///< [0..1] fraction of the light removed
};

/// Everything the camera may see at one instant. Only objects present at that instant are listed
/// (balls in flight, birds while active); lights and shadows carry their whole schedules.
struct SceneSnapshot {
  std::vector<DroneView> drones;  ///< the target (if any) first
  std::vector<BallView> balls;
  std::vector<BirdView> birds;
  std::vector<LightView> lights;
  std::vector<ShadowView> shadows;
  scenario::Occluder occluder;  ///< hides part of the target drone
};

/// The scene at time t [s] from the scenario start.
using SnapshotFunction = std::function<SceneSnapshot(double t_s)>;

/// Snapshots of a scenario world (which must outlive the returned function).
SnapshotFunction world_snapshots(const scenario::World& world);

/// Simulated event camera. Not thread-safe; one instance per stream.
class EventCameraSimulator {
 public:
  /// Camera in the world's scene with the world's drone, distractors and occluder.
  EventCameraSimulator(const scenario::World& world, const geometry::Calibration& calibration,
                       SimParams params, std::uint64_t seed);
  /// Camera in `scene` (static background and illuminance) seeing `snapshots` (tests build
  /// scenes no scenario file describes, e.g. a drone with a fixed tilt).
  EventCameraSimulator(SnapshotFunction snapshots, scenario::Scene scene,
                       const geometry::Calibration& calibration, SimParams params,
                       std::uint64_t seed);
  ~EventCameraSimulator();
  EventCameraSimulator(const EventCameraSimulator&) = delete;
  EventCameraSimulator& operator=(const EventCameraSimulator&) = delete;

  /// Replaces `events` and `labels` with the events of [t_begin_us, t_end_us) (scenario time,
  /// us), in non-decreasing time, labels[i] for events[i]. Slices should follow each other
  /// (t_begin_us = previous t_end_us); any other t_begin_us restarts the sensor there with every
  /// pixel settled on the scene. @throws std::invalid_argument if t_end_us < t_begin_us or
  /// t_begin_us < 0.
  void simulate(std::int64_t t_begin_us, std::int64_t t_end_us, std::vector<Event>& events,
                std::vector<EventLabel>& labels);

  /// Forgets the sensor state: the next simulate() starts afresh.
  void reset();

  [[nodiscard]] Geometry geometry() const;
  [[nodiscard]] const SimParams& params() const;
  [[nodiscard]] std::uint64_t seed() const;

  /// [lx] White-equivalent irradiance of pixel (x, y) looking at the static scene.
  [[nodiscard]] double background_lux(int x, int y) const;
  /// [lx] White-equivalent irradiance of a surface of `reflectance` facing the camera (a drone's,
  /// ball's or bird's underside).
  [[nodiscard]] double underside_lux(double reflectance) const;
  /// [Hz] Photoreceptor cutoff at white-equivalent irradiance `lux` (0 when disabled).
  [[nodiscard]] double cutoff_hz(double lux) const;
  /// [Hz/pixel] Background-activity rate at the scene's illuminance.
  [[nodiscard]] double background_activity_hz() const;
  /// Thresholds of pixel (x, y) after mismatch.
  [[nodiscard]] PixelThresholds thresholds(int x, int y) const;
  /// Hot pixels as y * width + x, with their rates [Hz].
  [[nodiscard]] const std::vector<std::pair<std::uint32_t, double>>& hot_pixels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mmeloc::event_driver::sim
