#include "mmeloc/event_driver/sim_params.hpp"

#include <filesystem>
#include <string>

#include "mmeloc/config/reader.hpp"
#include "mmeloc/event_driver/event_driver_params.hpp"

namespace mmeloc::event_driver {

namespace sim {

SimParams parse_sim_params(const config::Reader& r) {
  SimParams p;
  const auto px = r.section("pixel");
  p.pixel.contrast_on = px.required<double>("contrast_on", {0.01, 2.0}, "log intensity");
  p.pixel.contrast_off = px.required<double>("contrast_off", {0.01, 2.0}, "log intensity");
  p.pixel.mismatch_sigma = px.required<double>("mismatch_sigma", {0.0, 0.3});
  p.pixel.refractory_us = px.required<double>("refractory_us", {0.0, 100000.0}, "us");

  const auto pr = r.section("photoreceptor");
  p.photoreceptor.enabled = pr.required<bool>("enabled");
  p.photoreceptor.cutoff_hz = pr.required<double>("cutoff_hz", {0.1, 1e6}, "Hz");
  p.photoreceptor.reference_lux = pr.required<double>("reference_lux", {1e-3, 1e6}, "lx");
  p.photoreceptor.intensity_exponent = pr.required<double>("intensity_exponent", {0.0, 2.0});
  p.photoreceptor.min_cutoff_hz = pr.required<double>("min_cutoff_hz", {0.01, 1e6}, "Hz");
  p.photoreceptor.max_cutoff_hz = pr.required<double>("max_cutoff_hz", {0.01, 1e7}, "Hz");
  p.photoreceptor.dark_lux = pr.required<double>("dark_lux", {0.0, 1e4}, "lx");
  if (p.photoreceptor.max_cutoff_hz < p.photoreceptor.min_cutoff_hz) {
    pr.fail("max_cutoff_hz", "must not be below min_cutoff_hz");
  }

  const auto sn = r.section("shot_noise");
  p.shot_noise.enabled = sn.required<bool>("enabled");
  p.shot_noise.electrons_per_lux_s =
      sn.required<double>("electrons_per_lux_s", {1.0, 1e9}, "e/(lx s)");

  const auto ba = r.section("background_activity");
  p.background_activity.rate_hz = ba.required<double>("rate_hz", {0.0, 1000.0}, "Hz/pixel");
  p.background_activity.reference_lux = ba.required<double>("reference_lux", {1e-3, 1e6}, "lx");
  p.background_activity.illumination_exponent =
      ba.required<double>("illumination_exponent", {0.0, 3.0});
  p.background_activity.on_fraction = ba.required<double>("on_fraction", {0.0, 1.0});

  const auto hp = r.section("hot_pixels");
  p.hot_pixels.count = hp.required<int>("count", {0, 100000});
  p.hot_pixels.min_rate_hz = hp.required<double>("min_rate_hz", {0.0, 1e6}, "Hz");
  p.hot_pixels.max_rate_hz = hp.required<double>("max_rate_hz", {0.0, 1e6}, "Hz");
  if (p.hot_pixels.max_rate_hz < p.hot_pixels.min_rate_hz) {
    hp.fail("max_rate_hz", "must not be below min_rate_hz");
  }

  const auto d = r.section("drone_appearance");
  p.drone.fuselage_length_fraction = d.required<double>("fuselage_length_fraction", {0.0, 1.0});
  p.drone.fuselage_width_fraction = d.required<double>("fuselage_width_fraction", {0.0, 1.0});
  p.drone.arm_width_m = d.required<double>("arm_width_m", {0.0, 0.2}, "m");
  p.drone.hub_radius_fraction = d.required<double>("hub_radius_fraction", {0.0, 0.9});
  p.drone.root_chord_fraction = d.required<double>("root_chord_fraction", {0.0, 2.0});
  p.drone.tip_chord_fraction = d.required<double>("tip_chord_fraction", {0.0, 2.0});

  const auto rad = r.section("radiometry");
  p.radiometry.indoor_underside_lighting =
      rad.required<double>("indoor_underside_lighting", {0.0, 10.0});
  p.radiometry.sky_luminance_factor = rad.required<double>("sky_luminance_factor", {0.0, 100.0});

  p.time_step_us = r.required<std::int64_t>("time_step_us", {100, 100000}, "us");
  return p;
}

}  // namespace sim

std::string to_string(SourceKind kind) {
  switch (kind) {
    case SourceKind::kSim:
      return "sim";
    case SourceKind::kRaw:
      return "raw";
    case SourceKind::kText:
      return "text";
  }
  return "?";
}

std::string to_string(Pacing pacing) {
  switch (pacing) {
    case Pacing::kRealtime:
      return "realtime";
    case Pacing::kFast:
      return "fast";
    case Pacing::kRate:
      return "rate";
  }
  return "?";
}

namespace {

std::string resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || base_dir.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

EventDriverParams parse_event_driver_params(const config::Reader& r, const std::string& base_dir) {
  EventDriverParams p;
  const std::string source = r.choice("source", {"sim", "raw", "text"});
  p.source = source == "sim"   ? SourceKind::kSim
             : source == "raw" ? SourceKind::kRaw
                               : SourceKind::kText;
  const auto file = r.section("file");
  p.file_path = resolve(base_dir, file.required<std::string>("path"));
  if (p.source != SourceKind::kSim) {
    if (p.file_path.empty()) file.fail("path", "a " + source + " source needs a recording");
    if (!std::filesystem::is_regular_file(p.file_path)) {
      file.fail("path", "no such file: " + p.file_path);
    }
  }
  p.slice_us = r.required<std::int64_t>("slice_us", {10, 1000000}, "us");

  const auto replay = r.section("replay");
  const std::string pacing = replay.choice("pacing", {"realtime", "fast", "rate"});
  p.replay.pacing = pacing == "realtime" ? Pacing::kRealtime
                    : pacing == "fast"   ? Pacing::kFast
                                         : Pacing::kRate;
  p.replay.rate_factor = replay.required<double>("rate_factor", {1e-3, 1e4});

  const auto s = r.section("sim");
  p.sim.scenario_file = resolve(base_dir, s.required<std::string>("scenario_file"));
  p.sim.calibration_file = resolve(base_dir, s.required<std::string>("calibration_file"));
  p.sim.seed = s.required<std::uint64_t>("seed");
  p.sim.start_s = s.required<double>("start_s", {0.0, 600.0}, "s");
  p.sim.camera = sim::parse_sim_params(s.section("camera"));
  if (p.source == SourceKind::kSim) {
    if (!std::filesystem::is_regular_file(p.sim.scenario_file)) {
      s.fail("scenario_file", "no such file: " + p.sim.scenario_file);
    }
    if (!std::filesystem::is_regular_file(p.sim.calibration_file)) {
      s.fail("calibration_file", "no such file: " + p.sim.calibration_file);
    }
  }
  return p;
}

EventDriverParams load_event_driver_params(const std::string& file) {
  const std::string base = std::filesystem::path(file).parent_path().string();
  return config::load<EventDriverParams>(
      file, kEventDriverParamsVersion,
      [&](const config::Reader& r) { return parse_event_driver_params(r, base); });
}

}  // namespace mmeloc::event_driver
