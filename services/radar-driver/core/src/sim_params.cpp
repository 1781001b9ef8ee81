#include "mmeloc/radar_driver/sim_params.hpp"

#include <string>

#include "mmeloc/config/reader.hpp"

namespace mmeloc::radar_driver {

namespace {

using config::Reader;

// A [min, max] pair with min <= max inside `range`.
std::array<double, 2> interval(const Reader& r, std::string_view key, config::Range<double> range,
                               std::string_view unit) {
  const std::vector<double> v = r.sequence<double>(key, 2, range, unit);
  if (v[0] > v[1]) r.fail(key, "expected [min, max] with min <= max");
  return {v[0], v[1]};
}

SimRadarEquationParams parse_radar(const Reader& r) {
  SimRadarEquationParams p;
  p.noise_power_counts2 = r.required<double>("noise_power_counts2", {1e-6, 1e9}, "counts^2");
  p.reference_snr_db = r.required<double>("reference_snr_db", {-20.0, 100.0}, "dB");
  p.reference_rcs_m2 = r.required<double>("reference_rcs_m2", {1e-6, 100.0}, "m^2");
  p.reference_range_m = r.required<double>("reference_range_m", {0.1, 100.0}, "m");
  p.element_pattern_exponent = r.required<double>("element_pattern_exponent", {0.0, 20.0});
  p.pattern_floor_db = r.required<double>("pattern_floor_db", {-100.0, 0.0}, "dB");
  return p;
}

SimDroneParams parse_drone(const Reader& r) {
  SimDroneParams p;
  p.blade_rcs_fraction = r.required<double>("blade_rcs_fraction", {0.0, 1.0});
  p.blade_point_radii = r.sequence<double>("blade_point_radii", 0, {0.05, 1.0});
  if (p.blade_point_radii.empty() || p.blade_point_radii.size() > 4) {
    r.fail("blade_point_radii", "expected 1 to 4 fractions of the blade radius");
  }
  p.aspect_exponent = r.required<double>("aspect_exponent", {0.0, 20.0});
  p.aspect_floor = r.required<double>("aspect_floor", {0.0, 1.0});
  p.drift_sigma_db = r.required<double>("drift_sigma_db", {0.0, 20.0}, "dB");
  p.drift_time_constant_s = r.required<double>("drift_time_constant_s", {1e-3, 1e3}, "s");
  return p;
}

SimMultipathParams parse_multipath(const Reader& r) {
  SimMultipathParams p;
  p.enabled = r.required<bool>("enabled");
  p.centres = r.required<int>("centres", {0, 16});
  p.double_bounce = r.required<bool>("double_bounce");
  p.bounce_loss_db = r.required<double>("bounce_loss_db", {0.0, 60.0}, "dB");
  p.min_relative_db = r.required<double>("min_relative_db", {-120.0, 0.0}, "dB");
  return p;
}

SimClutterParams parse_clutter(const Reader& r) {
  SimClutterParams p;
  p.fov_half_angle_deg = r.required<double>("fov_half_angle_deg", {1.0, 89.0}, "deg");
  p.surface_reflectors = r.required<int>("surface_reflectors", {0, 2000});
  p.mesh_reflectors = r.required<int>("mesh_reflectors", {0, 2000});
  p.reflector_rcs_m2 = r.required<double>("reflector_rcs_m2", {0.0, 100.0}, "m^2");
  p.rcs_spread_db = r.required<double>("rcs_spread_db", {0.0, 30.0}, "dB");
  p.mesh_flutter_fraction = r.required<double>("mesh_flutter_fraction", {0.0, 1.0});
  p.mesh_flutter_amplitude_m = interval(r, "mesh_flutter_amplitude_m", {0.0, 0.2}, "m");
  p.mesh_flutter_frequency_hz = interval(r, "mesh_flutter_frequency_hz", {0.0, 1000.0}, "Hz");
  p.surface_vibrating_fraction = r.required<double>("surface_vibrating_fraction", {0.0, 1.0});
  p.surface_vibration_amplitude_m = interval(r, "surface_vibration_amplitude_m", {0.0, 0.05}, "m");
  p.surface_vibration_frequency_hz =
      interval(r, "surface_vibration_frequency_hz", {0.0, 1000.0}, "Hz");
  p.ceiling_fixtures = r.required<int>("ceiling_fixtures", {0, 500});
  p.fixture_rcs_m2 = r.required<double>("fixture_rcs_m2", {0.0, 100.0}, "m^2");
  p.fixture_drop_m = r.required<double>("fixture_drop_m", {0.0, 10.0}, "m");
  p.plane_speculars = r.required<bool>("plane_speculars");
  return p;
}

SimPlatformParams parse_platform(const Reader& r) {
  SimPlatformParams p;
  // First order in 4 pi delta / lambda: 1e-4 m is 0.33 rad at 77 GHz.
  p.vibration_rms_m = r.required<double>("vibration_rms_m", {0.0, 1e-4}, "m");
  p.vibration_frequency_hz = interval(r, "vibration_frequency_hz", {0.0, 5000.0}, "Hz");
  p.vibration_tones = r.required<int>("vibration_tones", {1, 16});
  return p;
}

SimLabelParams parse_labels(const Reader& r) {
  SimLabelParams p;
  p.range_scale_bins = r.required<double>("range_scale_bins", {0.1, 100.0}, "bins");
  p.velocity_scale_bins = r.required<double>("velocity_scale_bins", {0.1, 100.0}, "bins");
  p.angle_scale_deg = r.required<double>("angle_scale_deg", {0.1, 180.0}, "deg");
  p.gate = r.required<double>("gate", {0.1, 100.0});
  return p;
}

SimEnable parse_enable(const Reader& r) {
  SimEnable e;
  e.drone = r.required<bool>("drone");
  e.propellers = r.required<bool>("propellers");
  e.multipath = r.required<bool>("multipath");
  e.clutter = r.required<bool>("clutter");
  e.distractors = r.required<bool>("distractors");
  e.other_drones = r.required<bool>("other_drones");
  e.noise = r.required<bool>("noise");
  return e;
}

}  // namespace

SimParams parse_sim_params(const config::Reader& r) {
  SimParams p;
  p.radar = parse_radar(r.section("radar_equation"));
  p.drone = parse_drone(r.section("drone"));
  p.multipath = parse_multipath(r.section("multipath"));
  p.clutter = parse_clutter(r.section("clutter"));
  p.platform = parse_platform(r.section("platform"));
  p.labels = parse_labels(r.section("labels"));
  p.enable = parse_enable(r.section("enable"));
  p.max_dynamic_scatterers = r.required<int>("max_dynamic_scatterers", {1, 4096});
  return p;
}

}  // namespace mmeloc::radar_driver
