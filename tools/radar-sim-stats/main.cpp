// mmeloc-radar-sim-stats: runs the simulated radar (RadarSimulator -> FmcwProcessor -> labels)
// over a scenario and prints what the point clouds look like: points per frame, the share of
// each ground-truth label, the non-drone share, and how the target drone's points scatter about
// its true centre. Optionally saves the run as a UART capture (the sensor's packet form).
// Exit codes: 0 ok; 2 bad command line or configuration; 1 runtime failure (cannot write).
#include "mmeloc/app/main.hpp"

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"
#include "mmeloc/radar_driver/driver_config.hpp"
#include "mmeloc/radar_driver/sim_source.hpp"
#include "mmeloc/radar_driver/uart_tlv_writer.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/time.hpp"
#include "mmeloc/scenario/world.hpp"

namespace rd = mmeloc::radar_driver;
using mmeloc::app::ExitCode;

namespace {

// A path from the driver configuration: as given if it exists from here, else from the
// repository root (the shipped configuration names paths from there).
std::string resolve(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::path(path).is_absolute() || fs::exists(path)) return path;
  const fs::path from_root = fs::path(MMELOC_SOURCE_CONFIG_DIR).parent_path() / path;
  return fs::exists(from_root) ? from_root.string() : path;
}

struct Summary {
  std::size_t frames = 0, points = 0;
  std::size_t min_points = std::numeric_limits<std::size_t>::max(), max_points = 0;
  std::array<std::size_t, rd::kPointLabelKindCount> by_kind{};
  std::size_t drone_points = 0;
  Eigen::Vector3d offset_sum = Eigen::Vector3d::Zero();  // [m] drone point - true centre, W
  double sq_dist_sum = 0.0;                              // [m^2]
  double snr_sum = 0.0;                                  // [dB] drone points
  std::size_t frames_with_drone = 0;
  double dynamic_sum = 0.0, dropped_sum = 0.0;
  double synth_ms = 0.0, total_ms = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  return mmeloc::app::run_main("mmeloc-radar-sim-stats", [&] {
    CLI::App cli{"Statistics of the simulated radar's point clouds over a scenario"};
    std::string scenario_file, save_uart;
    std::string config_file =
        std::string(MMELOC_SOURCE_CONFIG_DIR) + "/radar-driver/radar_driver.yaml";
    double seconds = 1.0;
    std::int64_t seed = -1;
    cli.add_option("--scenario", scenario_file, "scenario YAML")->required();
    cli.add_option("--seconds", seconds, "simulated time [s] from the start time")
        ->check(CLI::Range(0.005, 600.0));
    cli.add_option("--seed", seed, "seed (default: the driver configuration's)");
    cli.add_option("--config", config_file, "radar driver YAML (simulator parameters)");
    cli.add_option("--save-uart", save_uart, "write the run as a UART capture (.dat)");
    long dump_frame = -1;
    cli.add_option("--dump-frame", dump_frame,
                   "print frame N's moving scatterers and labelled detections");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }
    const rd::RadarDriverConfig cfg = rd::load_radar_driver_config(resolve(config_file));
    const std::uint64_t the_seed = seed >= 0 ? static_cast<std::uint64_t>(seed) : cfg.sim.seed;
    const mmeloc::scenario::World world(mmeloc::scenario::load_scenario(scenario_file), the_seed);
    const rd::ChirpConfig chirp = rd::load_chirp_config(resolve(cfg.chirp_cfg));
    const rd::ProcessingParams processing = rd::load_processing_params(resolve(cfg.processing));
    const auto calib = mmeloc::geometry::load_calibration(resolve(cfg.calibration));
    const std::int64_t start_ns = mmeloc::scenario::to_nanoseconds(cfg.sim.start_time_s);
    rd::SimulatedRadarSource source(world, calib, chirp, processing, cfg.sim.params, the_seed,
                                    start_ns);
    const Eigen::Isometry3d T_WR = source.simulator().T_WR();

    std::vector<std::uint8_t> uart;
    Summary s;
    rd::RadarFrame frame;
    std::vector<rd::PointLabel> labels;
    rd::RadarCube cube;
    std::vector<rd::ScattererTruth> truth;
    const std::int64_t end_ns = start_ns + mmeloc::scenario::to_nanoseconds(seconds);
    using clock = std::chrono::steady_clock;
    while (source.next_frame_start_ns() < end_ns) {
      const std::int64_t t_ns = source.next_frame_start_ns();
      const auto t0 = clock::now();
      if (!source.next(frame, labels)) break;
      const auto t1 = clock::now();
      s.total_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
      ++s.frames;
      s.points += frame.points.size();
      s.min_points = std::min(s.min_points, frame.points.size());
      s.max_points = std::max(s.max_points, frame.points.size());
      s.dynamic_sum += source.simulator().last_stats().dynamic_scatterers;
      s.dropped_sum += source.simulator().last_stats().dropped_scatterers;
      const double t_mid = mmeloc::scenario::to_seconds(t_ns) +
                           0.5 * chirp.chirps_per_frame() * chirp.chirp_period_s();
      const Eigen::Vector3d centre_W = world.drone(t_mid).p_W;
      bool any = false;
      for (std::size_t i = 0; i < frame.points.size(); ++i) {
        const rd::PointLabel& l = labels[i];
        ++s.by_kind[static_cast<std::size_t>(l.kind)];
        if (!rd::is_target_drone(l.kind)) continue;
        const rd::RadarPoint& p = frame.points[i];
        const Eigen::Vector3d d = T_WR * Eigen::Vector3d(p.x, p.y, p.z) - centre_W;
        ++s.drone_points;
        s.offset_sum += d;
        s.sq_dist_sum += d.squaredNorm();
        s.snr_sum += p.snr_db;
        any = true;
      }
      s.frames_with_drone += any ? 1 : 0;
      if (static_cast<long>(s.frames) - 1 == dump_frame) {
        fmt::print("frame {} at {:.3f} s: scatterers (moving)\n", dump_frame,
                   mmeloc::scenario::to_seconds(t_ns));
        for (const rd::ScattererTruth& t : source.last_truth()) {
          if (t.is_static) continue;
          fmt::print(
              "  {:<11} id {:5} part {:3}  range {:6.3f} m  v {:+7.3f} m/s  dir ({:+.2f}, "
              "{:+.2f}, {:+.2f})  rcs {:.2e}  snr {:5.1f} dB (eff.)\n",
              rd::to_string(t.kind), t.object_id, t.part, t.range_m, t.radial_velocity_mps,
              t.direction_R.x(), t.direction_R.y(), t.direction_R.z(), t.rcs_m2, t.expected_snr_db);
        }
        fmt::print("detections\n");
        for (std::size_t i = 0; i < frame.points.size(); ++i) {
          const rd::RadarPoint& p = frame.points[i];
          fmt::print(
              "  range {:6.3f} m  v {:+7.3f} m/s  dir ({:+.2f}, {:+.2f}, {:+.2f})  snr "
              "{:5.1f} dB  -> {} (id {}, d {:.2f})\n",
              p.range, p.doppler, p.x / p.range, p.y / p.range, p.z / p.range, p.snr_db,
              rd::to_string(labels[i].kind), labels[i].object_id, labels[i].match_distance);
        }
      }
      if (!save_uart.empty()) rd::append_uart_packet(frame, uart);
    }
    if (s.frames == 0) {
      std::fprintf(stderr, "mmeloc-radar-sim-stats: no frame in the requested time\n");
      return ExitCode::kConfigError;
    }
    // The simulator's own share of the time, measured on a fresh instance over a few frames (the
    // run above timed synthesis + chain + labelling together).
    {
      rd::RadarSimulator sim(world, calib, chirp, cfg.sim.params, the_seed);
      const std::size_t n = std::min<std::size_t>(s.frames, 40);
      const auto t0 = clock::now();
      for (std::size_t k = 0; k < n; ++k) {
        sim.synthesize(
            start_ns + static_cast<std::int64_t>(k) * std::llround(chirp.frame_period_s * 1e9),
            cube, truth);
      }
      s.synth_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count() /
                   static_cast<double>(n) * static_cast<double>(s.frames);
    }

    const double nf = static_cast<double>(s.frames);
    const double np = std::max<double>(1.0, static_cast<double>(s.points));
    fmt::print("scenario          {} (seed {})\n", scenario_file, the_seed);
    fmt::print("frames            {} ({:.3f} s at {:.0f} Hz)\n", s.frames,
               nf * chirp.frame_period_s, chirp.frame_rate_hz());
    fmt::print("points per frame  min {} / mean {:.1f} / max {}\n", s.min_points, s.points / nf,
               s.max_points);
    fmt::print("labels            per frame   share\n");
    std::size_t non_drone = 0;
    for (int k = 0; k < rd::kPointLabelKindCount; ++k) {
      const auto kind = static_cast<rd::PointLabelKind>(k);
      const std::size_t n = s.by_kind[static_cast<std::size_t>(k)];
      if (!rd::is_target_drone(kind)) non_drone += n;
      fmt::print("  {:<14}  {:9.2f}  {:5.1f} %\n", rd::to_string(kind), n / nf, 100.0 * n / np);
    }
    fmt::print("non-drone         {:.1f} per frame, {:.1f} % of all points\n", non_drone / nf,
               100.0 * non_drone / np);
    if (s.drone_points > 0) {
      const double nd = static_cast<double>(s.drone_points);
      const Eigen::Vector3d mean = s.offset_sum / nd;
      fmt::print("drone points      {:.1f} per frame, in {:.1f} % of frames, mean SNR {:.1f} dB\n",
                 nd / nf, 100.0 * s.frames_with_drone / nf, s.snr_sum / nd);
      fmt::print(
          "  vs true centre  mean offset ({:+.3f}, {:+.3f}, {:+.3f}) m = {:.3f} m, RMS "
          "distance {:.3f} m (body diagonal {:.3f} m)\n",
          mean.x(), mean.y(), mean.z(), mean.norm(), std::sqrt(s.sq_dist_sum / nd),
          world.drone_model().size_m.norm());
    } else {
      fmt::print("drone points      none\n");
    }
    fmt::print("scatterers        {:.1f} moving per frame (dropped {:.1f}), {} static\n",
               s.dynamic_sum / nf, s.dropped_sum / nf,
               source.simulator().static_scatterers().size());
    fmt::print("time per frame    {:.2f} ms synthesis, {:.2f} ms synthesis + chain + labels\n",
               s.synth_ms / nf, s.total_ms / nf);
    if (!save_uart.empty()) {
      std::ofstream out(save_uart, std::ios::binary);
      out.write(reinterpret_cast<const char*>(uart.data()),
                static_cast<std::streamsize>(uart.size()));
      if (!out) {
        std::fprintf(stderr, "mmeloc-radar-sim-stats: %s: cannot be written\n", save_uart.c_str());
        return ExitCode::kRuntimeError;
      }
      fmt::print("saved             {} ({} bytes, {} frames)\n", save_uart, uart.size(), s.frames);
    }
    return ExitCode::kOk;
  });
}
