#pragma once
// Helpers shared by the simulated-camera tests: shipped files, a simulated window of a scenario,
// and hand-built scenes (a single rotor with a chosen pose) for the geometry checks.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "mmeloc/event_driver/event.hpp"
#include "mmeloc/event_driver/event_driver_params.hpp"
#include "mmeloc/event_driver/sim_analysis.hpp"
#include "mmeloc/event_driver/sim_camera.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/geometry/camera.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"

namespace mmeloc::event_driver::sim::test {

inline std::string source_path(const std::string& rel) {
  return std::string(MMELOC_SOURCE_DIR) + "/" + rel;
}
inline std::string scenario_path(const std::string& name) {
  return source_path("config/scenarios/" + name + ".yaml");
}

/// The shipped event-driver parameters (loaded once).
inline const EventDriverParams& shipped_params() {
  static const EventDriverParams p =
      load_event_driver_params(source_path("config/event-driver/event_driver.yaml"));
  return p;
}
inline const geometry::Calibration& calibration() {
  static const geometry::Calibration c =
      geometry::load_calibration(source_path("config/calibration/pad_default.yaml"));
  return c;
}

/// A simulated window: events and labels in order.
struct Recording {
  std::vector<Event> events;
  std::vector<EventLabel> labels;
  std::int64_t t_begin_us = 0, t_end_us = 0;
};

/// Simulates [t_begin, t_end) in slices of slice_us.
inline Recording record(EventCameraSimulator& camera, std::int64_t t_begin_us,
                        std::int64_t t_end_us, std::int64_t slice_us = 1000) {
  Recording r;
  r.t_begin_us = t_begin_us;
  r.t_end_us = t_end_us;
  std::vector<Event> ev;
  std::vector<EventLabel> lab;
  for (std::int64_t t = t_begin_us; t < t_end_us; t += slice_us) {
    camera.simulate(t, std::min(t + slice_us, t_end_us), ev, lab);
    r.events.insert(r.events.end(), ev.begin(), ev.end());
    r.labels.insert(r.labels.end(), lab.begin(), lab.end());
  }
  return r;
}

/// A scenario world with seed 1, loaded once per name.
inline const scenario::World& world(const std::string& name) {
  static std::vector<std::pair<std::string, std::unique_ptr<scenario::World>>> cache;
  for (const auto& [n, w] : cache) {
    if (n == name) return *w;
  }
  cache.emplace_back(
      name, std::make_unique<scenario::World>(scenario::load_scenario(scenario_path(name)), 1));
  return *cache.back().second;
}

/// Statistics of a recording, region cells following the world's rotor hubs.
inline SimStats stats_of(const Recording& r, const scenario::World& w) {
  SimStatsOptions o;
  o.t_begin_us = r.t_begin_us;
  o.t_end_us = r.t_end_us;
  SimStats s(o);
  const geometry::PinholeCamera cam(calibration().camera);
  const Eigen::Isometry3d T_EW = calibration().T_WE.inverse();
  std::size_t i = 0;
  std::vector<Eigen::Vector2d> centers;
  for (std::int64_t t = r.t_begin_us; t < r.t_end_us; t += 1000) {
    const auto drone = w.drone(static_cast<double>(t + 500) * 1e-6);
    centers.clear();
    for (const auto& rot : drone.rotors) {
      centers.push_back(cam.project(T_EW * rot.hub_W).value_or(Eigen::Vector2d(-1e6, -1e6)));
    }
    s.set_rotor_centers(centers);
    std::size_t j = i;
    while (j < r.events.size() && r.events[j].t_us < t + 1000) ++j;
    s.add(std::span(r.events).subspan(i, j - i), std::span(r.labels).subspan(i, j - i));
    i = j;
  }
  return s;
}

/// Blade-0 azimuth about +z_D for a rotor turning at rps with offset and spin sign.
inline double blade_azimuth(double t_s, double rps, double offset, double spin) {
  const double a = spin * (2.0 * std::numbers::pi * rps * t_s + offset);
  return std::remainder(a, 2.0 * std::numbers::pi);
}

/// A scene of open daylight sky (fast photoreceptor, so the whole disc fires) with one drone
/// holding a fixed pose: body origin p_W, attitude q_WD, one rotor at the body origin's
/// rotor plane (the body box's top face).
struct HoverRotor {
  Eigen::Vector3d p_W{0.0, 0.0, 3.05};
  Eigen::Quaterniond q_WD = Eigen::Quaterniond::Identity();
  double radius_m = 0.076;
  double rev_per_s = 140.0;
  int blade_count = 2;
  Eigen::Vector3d size_m{0.25, 0.36, 0.07};
  double reflectance = 0.25;
};

inline scenario::Scene daylight_scene(double lux = 20000.0) {
  scenario::Scene s;
  s.environment = scenario::Environment::kOutdoor;
  s.illuminance_lux = lux;
  scenario::Plane ground;
  ground.name = "ground";
  ground.reflectance = 0.3;
  s.planes.push_back(ground);
  return s;
}

inline SnapshotFunction hover_snapshots(const HoverRotor& h) {
  return [h](double t_s) {
    SceneSnapshot s;
    DroneView d;
    d.id = 0;
    d.target = true;
    d.size_m = h.size_m;
    d.reflectance = h.reflectance;
    d.state.t_s = t_s;
    d.state.p_W = h.p_W;
    d.state.q_WD = h.q_WD;
    scenario::RotorState r;
    // The rotor disc lies on the box's top face, centred above the body origin.
    r.hub_W = h.p_W + h.q_WD * Eigen::Vector3d(0.0, 0.0, 0.5 * h.size_m.z());
    r.rev_per_s = h.rev_per_s;
    r.radius_m = h.radius_m;
    r.blade_count = h.blade_count;
    r.spin = scenario::SpinDirection::kCounterClockwise;
    r.phase_rad = 2.0 * std::numbers::pi * h.rev_per_s * t_s;
    r.blade_azimuth_D_rad = blade_azimuth(t_s, h.rev_per_s, 0.0, 1.0);
    d.state.rotors.push_back(r);
    s.drones.push_back(d);
    return s;
  };
}

/// Parameters with the drone drawn as a bare rotor (no fuselage, arms or motor) and no noise,
/// so the rotor's events show its disc alone.
inline SimParams bare_rotor_params() {
  SimParams p = shipped_params().sim.camera;
  p.drone.fuselage_length_fraction = 0.0;
  p.drone.fuselage_width_fraction = 0.0;
  p.drone.arm_width_m = 0.0;
  p.background_activity.rate_hz = 0.0;
  p.hot_pixels.count = 0;
  return p;
}

}  // namespace mmeloc::event_driver::sim::test
