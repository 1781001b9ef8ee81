// mmeloc-scenario-info: loads a scenario file as the simulators do and prints what it describes
// (drone, trajectory figures, scene, distractors, IMU). Exit 0 if the file is valid, 2 with the
// configuration error if not.
#include "mmeloc/app/main.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"

namespace {

using namespace mmeloc::scenario;

void print_drone(const DroneModel& m) {
  fmt::print(
      "drone: {}  {:.2f} x {:.2f} x {:.2f} m, {:.3f} kg, RCS {:.3g} m^2, reflectance {:.2f}\n",
      m.name, m.size_m.x(), m.size_m.y(), m.size_m.z(), m.mass_kg, m.rcs_m2, m.reflectance);
  for (std::size_t i = 0; i < m.rotors.size(); ++i) {
    const Rotor& r = m.rotors[i];
    fmt::print(
        "  rotor {}: hub ({:+.3f}, {:+.3f}, {:+.3f}) m, radius {:.3f} m, {} blades, "
        "{:.1f} rev/s {}, phase {:.3f} rad\n",
        i, r.p_in_D.x(), r.p_in_D.y(), r.p_in_D.z(), r.radius_m, r.blade_count, r.rev_per_s,
        r.spin == SpinDirection::kCounterClockwise ? "ccw" : "cw", r.phase_offset_rad);
  }
}

void print_distractor(const World& world, const DistractorConfig& cfg, int index) {
  const int id = distractor_id(index);
  if (const auto* b = std::get_if<BallSourceConfig>(&cfg)) {
    int n = 0;
    for (const auto& t : world.ball_throws()) n += t.source_index == index ? 1 : 0;
    const std::string ids = n == 0   ? "(none thrown)"
                            : n == 1 ? fmt::format("{}", id)
                                     : fmt::format("{}..{}", id, id + n - 1);
    fmt::print("  id {}: {} x{} (diameter {:.3f} m, flight {:.2f} s)\n", ids, to_string(b->kind), n,
               b->diameter_m, b->flight_time_s);
  } else if (const auto* bird = std::get_if<BirdConfig>(&cfg)) {
    fmt::print("  id {}: bird (wingspan {:.2f} m, {:.1f} Hz wing beat), active {:.1f}-{:.1f} s\n",
               id, bird->wingspan_m, bird->wing_beat_hz, bird->start_time_s, bird->end_time_s);
  } else if (const auto* l = std::get_if<BlinkingLightConfig>(&cfg)) {
    fmt::print("  id {}: blinking_light at ({:.2f}, {:.2f}, {:.2f}) m, {:.2f} Hz, duty {:.2f}\n",
               id, l->position_m.x(), l->position_m.y(), l->position_m.z(), l->frequency_hz,
               l->duty_cycle);
  } else if (const auto* s = std::get_if<ShadowConfig>(&cfg)) {
    fmt::print("  id {}: shadow on the {} at {:.2f} m, {:.2f} m/s, active {:.1f}-{:.1f} s\n", id,
               s->surface == ShadowSurface::kCeiling ? "ceiling" : "ground", s->height_m,
               s->velocity_mps.norm(), s->start_time_s, s->end_time_s);
  } else if (const auto* o = std::get_if<OtherDroneConfig>(&cfg)) {
    fmt::print("  id {}: drone {} hovering at ({:.2f}, {:.2f}, {:.2f}) m\n", id,
               o->drone.model.name, o->hover.position_m.x(), o->hover.position_m.y(),
               o->hover.position_m.z());
  }
}

}  // namespace

int main(int argc, char** argv) {
  return mmeloc::app::run_main("mmeloc-scenario-info", [&] {
    CLI::App cli{"Describe an mmE-Loc scenario file (config/scenarios/*.yaml)"};
    std::string file;
    std::optional<std::uint64_t> seed;
    cli.add_option("--scenario", file, "scenario YAML")->required()->check(CLI::ExistingFile);
    cli.add_option("--seed", seed, "random seed (default: the file's seed)");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<mmeloc::app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }
    ScenarioConfig config = load_scenario(file);
    const std::uint64_t s = seed.value_or(config.seed);
    const World world(std::move(config), s);
    const ScenarioConfig& c = world.config();

    fmt::print("scenario: {} ({})\n", c.name, c.description);
    fmt::print("seed: {}, duration: {:.1f} s\n", s, c.duration_s);
    print_drone(world.drone_model());

    const TrajectoryStats st = summarize(world.trajectory(), c.duration_s);
    fmt::print("trajectory: {}", world.trajectory().kind());
    if (c.trajectory.speed_band)
      fmt::print(" (speed band {})", to_string(*c.trajectory.speed_band));
    fmt::print("\n  x [{:+.3f}, {:+.3f}] m, y [{:+.3f}, {:+.3f}] m, z [{:.3f}, {:.3f}] m\n",
               st.min_W.x(), st.max_W.x(), st.min_W.y(), st.max_W.y(), st.min_W.z(), st.max_W.z());
    fmt::print(
        "  horizontal speed mean {:.3f} m/s, max {:.3f} m/s; 3-D speed max {:.3f} m/s; "
        "acceleration max {:.2f} m/s^2\n",
        st.mean_horizontal_speed_mps, st.max_horizontal_speed_mps, st.max_speed_mps,
        st.max_acceleration_mps2);

    const Scene& sc = world.scene();
    fmt::print("scene: {}, {:.0f} lx, {} planes, {} boxes", to_string(sc.environment),
               sc.illuminance_lux, sc.planes.size(), sc.boxes.size());
    if (sc.ceiling_mesh) {
      fmt::print(", ceiling mesh at {:.2f} m ({:.3f} m cells)", sc.ceiling_mesh->height_m,
                 sc.ceiling_mesh->cell_m);
    }
    fmt::print("\n");
    fmt::print("occlusion: {:.0f} % on the {} side\n", 100.0 * c.occlusion.fraction,
               to_string(c.occlusion.side));
    fmt::print("distractors: {}\n", c.distractors.size());
    for (std::size_t i = 0; i < c.distractors.size(); ++i) {
      print_distractor(world, c.distractors[i], static_cast<int>(i));
    }
    fmt::print("imu: {:.0f} Hz, noise {}, accel sigma {:.4f} m/s^2, gyro sigma {:.5f} rad/s\n",
               c.imu.rate_hz, c.imu.noise_enabled ? "on" : "off", c.imu.accel_noise_std(),
               c.imu.gyro_noise_std());
    return mmeloc::app::ExitCode::kOk;
  });
}
