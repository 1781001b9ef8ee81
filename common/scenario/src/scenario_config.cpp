#include "mmeloc/scenario/scenario_config.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "mmeloc/config/reader.hpp"

namespace mmeloc::scenario {

namespace {

using config::Range;
using config::Reader;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

Eigen::Vector3d vec3(const Reader& r, std::string_view key, Range<double> range,
                     std::string_view unit) {
  const auto v = r.sequence<double>(key, 3, range, unit);
  return {v[0], v[1], v[2]};
}

Eigen::Vector2d vec2(const Reader& r, std::string_view key, Range<double> range,
                     std::string_view unit) {
  const auto v = r.sequence<double>(key, 2, range, unit);
  return {v[0], v[1]};
}

// ---------------------------------------------------------------------------------------------
// Drone: a catalogue model plus optional overrides of any of its figures.

DroneConfig parse_drone(const Reader& r) {
  const std::string model = r.choice("model", builtin_drone_names());
  DroneConfig d;
  d.model = *builtin_drone(model);
  DroneModel& m = d.model;
  const Rotor nominal = m.rotors.front();
  if (r.has("size_m")) m.size_m = vec3(r, "size_m", {0.05, 3.0}, "m");
  m.mass_kg = r.optional<double>("mass_kg", m.mass_kg, {0.05, 50.0}, "kg");
  const double radius = r.optional<double>("rotor_radius_m", nominal.radius_m, {0.01, 0.6}, "m");
  const int blades = r.optional<int>("blade_count", nominal.blade_count, {2, 6});
  const double rps =
      r.optional<double>("rotor_rev_per_s", nominal.rev_per_s, {10.0, 500.0}, "rev/s");
  m.rcs_m2 = r.optional<double>("rcs_m2", m.rcs_m2, {1e-5, 10.0}, "m^2");
  m.reflectance = r.optional<double>("reflectance", m.reflectance, {0.0, 1.0});
  d.rev_per_s_spread = r.optional<double>("rotor_rev_per_s_spread", 0.0, {0.0, 0.2});

  if (r.has("rotors")) {
    m.layout = RotorLayout::kCustom;
    m.rotors.clear();
    for (const Reader& e : r.sections("rotors")) {
      Rotor rotor;
      rotor.p_in_D = vec3(e, "position_m", {-2.0, 2.0}, "m");
      rotor.spin = e.choice("spin", {"ccw", "cw"}) == "ccw" ? SpinDirection::kCounterClockwise
                                                            : SpinDirection::kClockwise;
      rotor.radius_m = radius;
      rotor.blade_count = blades;
      rotor.rev_per_s = rps;
      m.rotors.push_back(rotor);
    }
    if (m.rotors.empty()) r.fail("rotors", "at least one rotor is needed");
    for (std::size_t i = 0; i < m.rotors.size(); ++i) {
      const Rotor& rotor = m.rotors[i];
      if (std::abs(rotor.p_in_D.x()) + radius > 0.5 * m.size_m.x() + 1e-9 ||
          std::abs(rotor.p_in_D.y()) + radius > 0.5 * m.size_m.y() + 1e-9) {
        r.fail("rotors", fmt::format("rotor {}'s disc (radius {:.3f} m) leaves the {:.3f} x {:.3f} "
                                     "m footprint",
                                     i, radius, m.size_m.x(), m.size_m.y()));
      }
    }
  } else {
    try {
      m.rotors = layout_rotors(m.layout, m.size_m, radius, blades, rps, m.coaxial_gap_m);
    } catch (const std::invalid_argument& e) {
      r.fail("rotor_radius_m", fmt::format("{} (body {:.3f} x {:.3f} m, rotor radius {:.3f} m)",
                                           e.what(), m.size_m.x(), m.size_m.y(), radius));
    }
  }
  if (r.has("phase_offsets_rad")) {
    d.phase_offsets_rad =
        r.sequence<double>("phase_offsets_rad", m.rotors.size(), {-2.0 * kPi, 2.0 * kPi}, "rad");
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// Trajectory.

double parse_speed(const Reader& r, std::optional<SpeedBand>& band) {
  const bool has_band = r.has("speed"), has_mean = r.has("mean_speed_mps");
  if (has_band == has_mean) {
    r.fail(has_band ? "mean_speed_mps" : "speed",
           "give exactly one of 'speed' (slow | medium | rapid) and 'mean_speed_mps'");
  }
  if (has_mean) return r.required<double>("mean_speed_mps", {0.05, 5.0}, "m/s");
  const std::string b = r.choice("speed", {"slow", "medium", "rapid"});
  band = b == "slow" ? SpeedBand::kSlow : (b == "medium" ? SpeedBand::kMedium : SpeedBand::kRapid);
  return speed_band_target(*band);
}

YawConfig parse_yaw(const Reader& r) {
  YawConfig y;
  const std::string mode = r.choice("mode", {"fixed", "constant_rate", "heading"});
  if (mode == "heading") {
    y.mode = YawMode::kHeading;
  } else {
    y.mode = mode == "fixed" ? YawMode::kFixed : YawMode::kConstantRate;
    y.initial_rad = r.required<double>("initial_rad", {-kPi, kPi}, "rad");
    if (y.mode == YawMode::kConstantRate) {
      y.rate_rad_per_s = r.required<double>("rate_rad_per_s", {-3.0, 3.0}, "rad/s");
    }
  }
  return y;
}

// Highest point [m] the drone's origin reaches, and the key that sets it.
struct Ceiling {
  double altitude_m;
  const char* key;
};

TrajectoryConfig parse_trajectory(const Reader& r, Ceiling& top) {
  TrajectoryConfig t;
  const std::string kind = r.choice("kind", {"zigzag", "square_spiral", "descent", "hover"});
  t.yaw = parse_yaw(r.section("yaw"));
  const Range<double> altitude{0.3, 100.0};
  if (kind == "zigzag") {
    ZigzagConfig z;
    z.mean_speed_mps = parse_speed(r, t.speed_band);
    z.center_m = vec2(r, "center_m", {-50.0, 50.0}, "m");
    z.area_m = vec2(r, "area_m", {0.2, 50.0}, "m");
    const Eigen::Vector2d alt = vec2(r, "altitude_m", altitude, "m");
    if (alt.x() > alt.y()) r.fail("altitude_m", "expected [min, max] with min <= max");
    z.altitude_min_m = alt.x();
    z.altitude_max_m = alt.y();
    z.altitude_period_s = r.required<double>("altitude_period_s", {1.0, 1000.0}, "s");
    z.legs_per_sweep = r.required<int>("legs_per_sweep", {1, 100});
    z.turn_overshoot_m = r.required<double>("turn_overshoot_m", {0.01, 10.0}, "m");
    if (z.turn_overshoot_m >= 0.5 * z.area_m.x()) {
      r.fail("turn_overshoot_m", "must be less than half the area's x extent");
    }
    top = {z.altitude_max_m, "altitude_m"};
    t.shape = z;
  } else if (kind == "square_spiral") {
    SquareSpiralConfig s;
    s.mean_speed_mps = parse_speed(r, t.speed_band);
    s.center_m = vec2(r, "center_m", {-50.0, 50.0}, "m");
    const Eigen::Vector2d half = vec2(r, "half_side_m", {0.1, 50.0}, "m");
    s.start_half_side_m = half.x();
    s.end_half_side_m = half.y();
    const Eigen::Vector2d alt = vec2(r, "altitude_m", altitude, "m");
    s.start_altitude_m = alt.x();
    s.end_altitude_m = alt.y();
    s.corner_fraction = r.required<double>("corner_fraction", {0.02, 0.98});
    top = {alt.maxCoeff(), "altitude_m"};
    t.shape = s;
  } else if (kind == "descent") {
    DescentConfig d;
    d.mean_speed_mps = parse_speed(r, t.speed_band);
    d.start_m = vec3(r, "start_m", {-50.0, 100.0}, "m");
    if (d.start_m.z() < altitude.min) r.fail("start_m", "the start must be at least 0.3 m up");
    d.touchdown_m = vec2(r, "touchdown_m", {-50.0, 50.0}, "m");
    d.touchdown_height_m = r.required<double>("touchdown_height_m", {0.05, 5.0}, "m");
    if (d.touchdown_height_m >= d.start_m.z()) {
      r.fail("touchdown_height_m", "must be below the start altitude");
    }
    d.start_time_s = r.required<double>("start_time_s", {0.0, 600.0}, "s");
    top = {d.start_m.z(), "start_m"};
    t.shape = d;
  } else {
    HoverConfig h;
    h.position_m = vec3(r, "position_m", {-50.0, 100.0}, "m");
    if (h.position_m.z() < altitude.min) r.fail("position_m", "must be at least 0.3 m up");
    if (const auto sway = r.optional_section("sway")) {
      h.sway_amplitude_m = vec3(*sway, "amplitude_m", {0.0, 2.0}, "m");
      h.sway_period_s = vec3(*sway, "period_s", {0.2, 600.0}, "s");
    }
    top = {h.position_m.z() + h.sway_amplitude_m.z(), "position_m"};
    t.shape = h;
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// Scene.

Scene parse_scene(const Reader& r, Eigen::Vector2d& room_half) {
  Scene s;
  s.environment = r.choice("environment", {"indoor", "outdoor"}) == "indoor"
                      ? Environment::kIndoor
                      : Environment::kOutdoor;
  s.illuminance_lux = r.required<double>("illuminance_lux", {0.1, 150000.0}, "lx");
  const Reader g = r.section("ground");
  Plane ground;
  ground.name = "ground";
  ground.reflectance = g.required<double>("reflectance", {0.0, 1.0});
  ground.radar_reflectivity = g.required<double>("radar_reflectivity", {0.0, 1.0});
  room_half.setConstant(kInf);

  const auto room = r.optional_section("room");
  if (s.environment == Environment::kIndoor && !room) {
    r.fail("room", "an indoor scene needs a 'room' section (size_m, height_m, ...)");
  }
  if (s.environment == Environment::kOutdoor && room) {
    r.fail("room", "an outdoor scene has no room (walls and ceiling)");
  }
  std::optional<double> room_height;
  if (room) {
    const Eigen::Vector2d size = vec2(*room, "size_m", {1.0, 200.0}, "m");
    const double h = room->required<double>("height_m", {2.0, 50.0}, "m");
    const double wall_refl = room->required<double>("wall_reflectance", {0.0, 1.0});
    const double wall_radar = room->required<double>("wall_radar_reflectivity", {0.0, 1.0});
    const double ceil_refl = room->required<double>("ceiling_reflectance", {0.0, 1.0});
    const double ceil_radar = room->required<double>("ceiling_radar_reflectivity", {0.0, 1.0});
    room_half = 0.5 * size;
    room_height = h;
    ground.half_extent_m = room_half;
    s.planes.push_back(ground);
    // Walls: normals point into the room; u along the wall, half-extents (along, vertical).
    struct WallSpec {
      const char* name;
      Eigen::Vector3d normal;
      double offset, along;
    };
    const WallSpec walls[] = {{"wall_+x", -Eigen::Vector3d::UnitX(), room_half.x(), room_half.y()},
                              {"wall_-x", Eigen::Vector3d::UnitX(), room_half.x(), room_half.y()},
                              {"wall_+y", -Eigen::Vector3d::UnitY(), room_half.y(), room_half.x()},
                              {"wall_-y", Eigen::Vector3d::UnitY(), room_half.y(), room_half.x()}};
    for (const auto& w : walls) {
      Plane p;
      p.name = w.name;
      p.normal_W = w.normal;
      p.point_W = -w.normal * w.offset + Eigen::Vector3d(0.0, 0.0, 0.5 * h);
      p.u_W = Eigen::Vector3d::UnitZ().cross(w.normal);
      p.half_extent_m = {w.along, 0.5 * h};
      p.reflectance = wall_refl;
      p.radar_reflectivity = wall_radar;
      s.planes.push_back(p);
    }
    Plane ceiling;
    ceiling.name = "ceiling";
    ceiling.point_W = {0.0, 0.0, h};
    ceiling.normal_W = -Eigen::Vector3d::UnitZ();
    ceiling.u_W = Eigen::Vector3d::UnitX();
    ceiling.half_extent_m = room_half;
    ceiling.reflectance = ceil_refl;
    ceiling.radar_reflectivity = ceil_radar;
    s.planes.push_back(ceiling);
  } else {
    s.planes.push_back(ground);
  }

  if (const auto mesh = r.optional_section("ceiling_mesh")) {
    if (!room) r.fail("ceiling_mesh", "a ceiling mesh needs an indoor room");
    CeilingMesh m;
    m.height_m = mesh->required<double>("height_m", {1.0, 50.0}, "m");
    if (m.height_m >= *room_height) {
      mesh->fail("height_m",
                 fmt::format("the mesh must hang below the ceiling ({} m)", *room_height));
    }
    m.cell_m = mesh->required<double>("cell_m", {0.005, 1.0}, "m");
    m.wire_diameter_m = mesh->required<double>("wire_diameter_m", {0.0002, 0.05}, "m");
    if (m.wire_diameter_m >= m.cell_m) mesh->fail("wire_diameter_m", "must be below cell_m");
    m.reflectance = mesh->required<double>("reflectance", {0.0, 1.0});
    m.radar_reflectivity = mesh->required<double>("radar_reflectivity", {0.0, 1.0});
    m.half_extent_m = room_half;
    s.ceiling_mesh = m;
  }

  if (const auto rain = r.optional_section("rain")) {
    if (s.environment != Environment::kOutdoor) r.fail("rain", "rain needs an outdoor scene");
    Rain rn;
    rn.rate_mm_per_h = rain->required<double>("rate_mm_per_h", {0.1, 200.0}, "mm/h");
    s.rain = rn;
  }

  for (const Reader& b : r.optional_sections("boxes")) {
    Box box;
    box.name = b.required<std::string>("name");
    box.center_W = vec3(b, "center_m", {-500.0, 500.0}, "m");
    box.size_m = vec3(b, "size_m", {0.01, 500.0}, "m");
    box.yaw_rad = b.required<double>("yaw_rad", {-kPi, kPi}, "rad");
    box.reflectance = b.required<double>("reflectance", {0.0, 1.0});
    box.radar_reflectivity = b.required<double>("radar_reflectivity", {0.0, 1.0});
    s.boxes.push_back(box);
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Distractors.

// An [start, end] activity window read from `key`.
void require_window(const Reader& r, const char* key, double start, double end, double duration) {
  if (end <= start) r.fail(key, "expected [start, end] with start < end");
  if (start > duration) {
    r.fail(key, fmt::format("starts after the end of the scenario ({} s)", duration));
  }
}

BallSourceConfig parse_balls(const Reader& r, DistractorKind kind, double duration) {
  BallSourceConfig b;
  b.kind = kind;
  const bool tennis = kind == DistractorKind::kTennisBall;
  b.diameter_m = r.optional<double>("diameter_m", tennis ? 0.067 : 0.20, {0.01, 0.5}, "m");
  b.reflectance = r.optional<double>("reflectance", tennis ? 0.6 : 0.5, {0.0, 1.0});
  b.rcs_m2 = r.optional<double>("rcs_m2", tennis ? 3.5e-4 : 6e-3, {1e-6, 1.0}, "m^2");
  const bool listed = r.has("launch_times_s"), drawn = r.has("rate_hz");
  if (listed == drawn) {
    r.fail(listed ? "rate_hz" : "launch_times_s",
           "give exactly one of 'launch_times_s' (a list) and 'rate_hz' (+ launch_window_s)");
  }
  if (listed) {
    b.launch_times_s = r.sequence<double>("launch_times_s", 0, {0.0, duration}, "s");
    if (b.launch_times_s.empty()) r.fail("launch_times_s", "at least one launch time is needed");
    if (static_cast<int>(b.launch_times_s.size()) > kMaxThrowsPerSource) {
      r.fail("launch_times_s", fmt::format("at most {} throws per entry", kMaxThrowsPerSource));
    }
  } else {
    b.rate_hz = r.required<double>("rate_hz", {1e-3, 10.0}, "1/s");
    const Eigen::Vector2d window = vec2(r, "launch_window_s", {0.0, duration}, "s");
    if (window.x() >= window.y()) r.fail("launch_window_s", "expected [first, last], first < last");
    b.first_launch_s = window.x();
    b.last_launch_s = window.y();
    if (b.rate_hz * (b.last_launch_s - b.first_launch_s) > 300.0) {
      r.fail("rate_hz", "more than 300 expected throws: lower the rate or the window");
    }
  }
  b.from_m = vec3(r, "from_m", {-100.0, 100.0}, "m");
  b.to_m = vec3(r, "to_m", {-100.0, 100.0}, "m");
  b.flight_time_s = r.required<double>("flight_time_s", {0.1, 10.0}, "s");
  b.position_spread_m = r.required<double>("position_spread_m", {0.0, 5.0}, "m");
  b.flight_time_spread_s = r.required<double>("flight_time_spread_s", {0.0, 2.0}, "s");
  if (b.flight_time_spread_s >= b.flight_time_s) {
    r.fail("flight_time_spread_s", "must be below flight_time_s");
  }
  const double radius = 0.5 * b.diameter_m;
  if (b.from_m.z() - b.position_spread_m < radius) r.fail("from_m", "launch point below ground");
  if (b.to_m.z() - b.position_spread_m < radius) r.fail("to_m", "catch point below ground");
  return b;
}

BirdConfig parse_bird(const Reader& r, double duration) {
  BirdConfig b;
  b.start_m = vec3(r, "start_m", {-100.0, 200.0}, "m");
  b.velocity_mps = vec3(r, "velocity_mps", {-30.0, 30.0}, "m/s");
  const Eigen::Vector2d window = vec2(r, "active_s", {0.0, 1e6}, "s");
  b.start_time_s = window.x();
  b.end_time_s = window.y();
  require_window(r, "active_s", b.start_time_s, b.end_time_s, duration);
  b.wingspan_m = r.required<double>("wingspan_m", {0.05, 3.0}, "m");
  b.body_length_m = r.required<double>("body_length_m", {0.03, 2.0}, "m");
  b.wing_beat_hz = r.required<double>("wing_beat_hz", {0.5, 60.0}, "Hz");
  b.bob_amplitude_m = r.required<double>("bob_amplitude_m", {0.0, 1.0}, "m");
  b.reflectance = r.optional<double>("reflectance", 0.3, {0.0, 1.0});
  b.rcs_m2 = r.optional<double>("rcs_m2", 0.01, {1e-6, 1.0}, "m^2");
  return b;
}

BlinkingLightConfig parse_light(const Reader& r) {
  BlinkingLightConfig l;
  l.position_m = vec3(r, "position_m", {-100.0, 100.0}, "m");
  l.frequency_hz = r.required<double>("frequency_hz", {0.01, 10000.0}, "Hz");
  l.duty_cycle = r.required<double>("duty_cycle", {0.0, 1.0});
  l.phase_cycles = r.optional<double>("phase_cycles", 0.0, {0.0, 1.0}, "cycles");
  l.diameter_m = r.required<double>("diameter_m", {0.001, 1.0}, "m");
  l.intensity = r.required<double>("intensity", {0.0, 1000.0});
  l.rcs_m2 = r.optional<double>("rcs_m2", 1e-4, {1e-6, 1.0}, "m^2");
  return l;
}

ShadowConfig parse_shadow(const Reader& r, double duration) {
  ShadowConfig s;
  s.surface = r.choice("surface", {"ceiling", "ground"}) == "ceiling" ? ShadowSurface::kCeiling
                                                                      : ShadowSurface::kGround;
  s.height_m = r.required<double>("height_m", {0.0, 100.0}, "m");
  s.edge_start_m = vec2(r, "edge_start_m", {-100.0, 100.0}, "m");
  s.velocity_mps = vec2(r, "velocity_mps", {-20.0, 20.0}, "m/s");
  if (s.velocity_mps.norm() < 1e-3) r.fail("velocity_mps", "the edge must move (|v| >= 1 mm/s)");
  const Eigen::Vector2d window = vec2(r, "active_s", {0.0, 1e6}, "s");
  s.start_time_s = window.x();
  s.end_time_s = window.y();
  require_window(r, "active_s", s.start_time_s, s.end_time_s, duration);
  s.darkness = r.required<double>("darkness", {0.0, 1.0});
  return s;
}

OtherDroneConfig parse_other_drone(const Reader& r) {
  OtherDroneConfig o;
  o.drone = parse_drone(r);
  o.hover.position_m = vec3(r, "position_m", {-100.0, 100.0}, "m");
  if (const auto sway = r.optional_section("sway")) {
    o.hover.sway_amplitude_m = vec3(*sway, "amplitude_m", {0.0, 2.0}, "m");
    o.hover.sway_period_s = vec3(*sway, "period_s", {0.2, 600.0}, "s");
  }
  o.yaw_rad = r.required<double>("yaw_rad", {-kPi, kPi}, "rad");
  return o;
}

std::vector<DistractorConfig> parse_distractors(const std::vector<Reader>& entries,
                                                double duration) {
  std::vector<DistractorConfig> out;
  for (const Reader& e : entries) {
    const std::string kind =
        e.choice("kind", {"tennis_ball", "football", "bird", "blinking_light", "shadow", "drone"});
    if (kind == "tennis_ball") {
      out.push_back(parse_balls(e, DistractorKind::kTennisBall, duration));
    } else if (kind == "football") {
      out.push_back(parse_balls(e, DistractorKind::kFootball, duration));
    } else if (kind == "bird") {
      out.push_back(parse_bird(e, duration));
    } else if (kind == "blinking_light") {
      out.push_back(parse_light(e));
    } else if (kind == "shadow") {
      out.push_back(parse_shadow(e, duration));
    } else {
      out.push_back(parse_other_drone(e));
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

OcclusionConfig parse_occlusion(const Reader& r) {
  OcclusionConfig o;
  o.fraction = r.required<double>("fraction", {0.0, 0.9});
  const std::string side = r.choice("side", {"+x", "-x", "+y", "-y"});
  o.side = side == "+x"   ? OcclusionSide::kPlusX
           : side == "-x" ? OcclusionSide::kMinusX
           : side == "+y" ? OcclusionSide::kPlusY
                          : OcclusionSide::kMinusY;
  return o;
}

ImuConfig parse_imu(const Reader& r) {
  ImuConfig c;
  c.rate_hz = r.optional<double>("rate_hz", 400.0, {200.0, 10000.0}, "Hz");
  c.noise_enabled = r.required<bool>("noise");
  c.accel_noise_density = r.required<double>("accel_noise_density", {0.0, 1.0}, "m/s^2/sqrt(Hz)");
  c.gyro_noise_density = r.required<double>("gyro_noise_density", {0.0, 1.0}, "rad/s/sqrt(Hz)");
  c.accel_bias_mps2 = vec3(r, "accel_bias_mps2", {-2.0, 2.0}, "m/s^2");
  c.gyro_bias_rad_per_s = vec3(r, "gyro_bias_rad_per_s", {-0.5, 0.5}, "rad/s");
  return c;
}

// Checks that need the whole trajectory: the shape can be built, its figures respect the room.
void check_trajectory(const Reader& root, const Reader& tr, const ScenarioConfig& s,
                      const Ceiling& top, const Eigen::Vector2d& room_half) {
  std::shared_ptr<const Trajectory> traj;
  try {
    traj = make_trajectory(s.trajectory, s.duration_s);
  } catch (const std::invalid_argument& e) {
    tr.fail("kind", e.what());
  }
  const double overhead = s.scene.overhead_limit_m();
  const double half_height = 0.5 * s.drone.model.size_m.z();
  if (top.altitude_m + half_height >= overhead) {
    tr.fail(top.key, fmt::format("the drone would reach {:.2f} m, at or above the {} at {:.2f} m",
                                 top.altitude_m + half_height,
                                 s.scene.ceiling_mesh ? "ceiling mesh" : "ceiling", overhead));
  }
  const TrajectoryStats stats = summarize(*traj, s.duration_s, 0.01);
  const double half_span = 0.5 * std::max(s.drone.model.size_m.x(), s.drone.model.size_m.y());
  for (int i = 0; i < 2; ++i) {
    if (stats.max_W[i] + half_span >= room_half[i] || stats.min_W[i] - half_span <= -room_half[i]) {
      tr.fail(s.trajectory.shape.index() == 0 ? "area_m" : "kind",
              fmt::format("the flight leaves the room ({} extent {:.1f} m)", i == 0 ? "x" : "y",
                          2.0 * room_half[i]));
    }
  }
  if (s.trajectory.yaw.mode == YawMode::kHeading && stats.min_horizontal_speed_mps < 0.05) {
    tr.section("yaw").fail("mode", fmt::format("a heading yaw needs horizontal motion, but the "
                                               "speed drops to {:.3f} m/s",
                                               stats.min_horizontal_speed_mps));
  }
  if (const auto* d = std::get_if<DescentConfig>(&s.trajectory.shape)) {
    const DescentTrajectory descent(*d, s.trajectory.yaw);
    if (descent.touchdown_time_s() > s.duration_s) {
      root.fail("duration_s", fmt::format("the descent touches down at {:.2f} s, after the end "
                                          "of the scenario",
                                          descent.touchdown_time_s()));
    }
  }
}

}  // namespace

ScenarioConfig parse_scenario(const Reader& root, const std::string& name) {
  ScenarioConfig s;
  s.name = name;
  s.description = root.required<std::string>("description");
  s.seed = root.optional<std::uint64_t>("seed", 1);
  s.duration_s = root.required<double>("duration_s", {1.0, 600.0}, "s");
  s.drone = parse_drone(root.section("drone"));
  Ceiling top{0.0, ""};
  const Reader tr = root.section("trajectory");
  s.trajectory = parse_trajectory(tr, top);
  Eigen::Vector2d room_half;
  s.scene = parse_scene(root.section("scene"), room_half);
  s.distractors = parse_distractors(root.optional_sections("distractors"), s.duration_s);
  s.occlusion = parse_occlusion(root.section("occlusion"));
  s.imu = parse_imu(root.section("imu"));
  if (const auto span = root.optional_section("scored_span")) {
    ScoredSpan sp;
    sp.start_s = span->required<double>("start_s", {0.0, s.duration_s}, "s");
    sp.seconds = span->required<double>("seconds", {0.01, s.duration_s}, "s");
    if (sp.start_s + sp.seconds > s.duration_s + 1e-9) {
      span->fail("seconds", fmt::format("the span ends at {:.2f} s, after the scenario's {:.2f} s",
                                        sp.start_s + sp.seconds, s.duration_s));
    }
    s.scored_span = sp;
  }
  check_trajectory(root, tr, s, top, room_half);
  return s;
}

ScenarioConfig load_scenario(const std::string& file) {
  const std::string name = std::filesystem::path(file).stem().string();
  return config::load<ScenarioConfig>(file, kScenarioFileVersion,
                                      [&](const Reader& r) { return parse_scenario(r, name); });
}

ScenarioConfig load_scenario_text(const std::string& text, const std::string& source_name) {
  const config::Document doc = config::Document::load_string(text, source_name);
  const Reader r = doc.root();
  const int version = r.required<int>("version", {1, 1000});
  if (version != kScenarioFileVersion) {
    r.fail("version", fmt::format("expected version {}, got {}", kScenarioFileVersion, version));
  }
  ScenarioConfig s = parse_scenario(r, source_name);
  doc.finish();
  return s;
}

}  // namespace mmeloc::scenario
