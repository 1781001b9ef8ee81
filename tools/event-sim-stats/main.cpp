// mmeloc-event-sim-stats: runs the simulated event camera on a scenario and prints, from the
// ground-truth labels, the figures its realism is judged by: event rate, noise share, events per
// label class, each rotor's blade-pass frequency (dominant peak of its event-count spectrum) and
// the polarity balance of propeller, body and distractor bins. Optionally saves the run as an
// EVT 3.0 RAW file. Exit 0 on success, 2 on a bad command line or configuration.
#include "mmeloc/app/main.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mmeloc/event_driver/event_driver_params.hpp"
#include "mmeloc/event_driver/evt_encoders.hpp"
#include "mmeloc/event_driver/sim_analysis.hpp"
#include "mmeloc/event_driver/sim_camera.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/geometry/camera.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"

namespace {

using namespace mmeloc::event_driver;
using namespace mmeloc::event_driver::sim;

// [Hz] Spectral peaks are searched above this: a drone crossing a cell modulates its count
// below ~20 Hz, propellers turn at tens to hundreds of rev/s.
constexpr double kMinPeakHz = 50.0;

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void print_polarity(const char* name, const PolarityStats& p) {
  fmt::print(
      "polarity_{}: cells {}, events {}, mean_on_fraction {:.3f}, pooled_on_fraction {:.3f}, "
      "mean_imbalance {:.3f}, unipolar_share {:.3f}\n",
      name, p.bins, p.events, p.mean_on_fraction, p.pooled_on_fraction, p.mean_imbalance,
      p.unipolar_share);
}

}  // namespace

int main(int argc, char** argv) {
  return mmeloc::app::run_main("mmeloc-event-sim-stats", [&] {
    CLI::App cli{"Simulate the event camera on a scenario and print label statistics"};
    std::string scenario_file;
    std::string config_file =
        std::string(MMELOC_SOURCE_CONFIG_DIR) + "/event-driver/event_driver.yaml";
    std::string calibration_file;
    double seconds = 1.0;
    std::optional<double> start_s;
    std::optional<std::uint64_t> seed;
    std::string save_raw;
    std::int64_t slice_us = 1000;
    cli.add_option("--scenario", scenario_file, "scenario YAML")
        ->required()
        ->check(CLI::ExistingFile);
    cli.add_option("--config", config_file, "event-driver YAML (simulator parameters)")
        ->check(CLI::ExistingFile);
    cli.add_option("--calibration", calibration_file, "calibration YAML (default: the config's)")
        ->check(CLI::ExistingFile);
    cli.add_option("--seconds", seconds, "simulated duration [s]")->check(CLI::Range(1e-3, 600.0));
    cli.add_option("--start", start_s, "scenario time of the first slice [s] (default: config)");
    cli.add_option("--seed", seed, "seed (default: the scenario's)");
    cli.add_option("--save-raw", save_raw, "write the events as an EVT 3.0 RAW file");
    cli.add_option("--slice-us", slice_us, "slice length [us]")->check(CLI::Range(10, 1000000));
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<mmeloc::app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    const EventDriverParams cfg = load_event_driver_params(config_file);
    mmeloc::scenario::ScenarioConfig sc = mmeloc::scenario::load_scenario(scenario_file);
    const std::uint64_t s = seed.value_or(sc.seed);
    const mmeloc::scenario::World world(std::move(sc), s);
    const mmeloc::geometry::Calibration cal = mmeloc::geometry::load_calibration(
        calibration_file.empty() ? cfg.sim.calibration_file : calibration_file);
    const double t0_s = start_s.value_or(cfg.sim.start_s);
    const auto t0 = static_cast<std::int64_t>(std::llround(t0_s * 1e6));
    const auto t1 = t0 + static_cast<std::int64_t>(std::llround(seconds * 1e6));

    const double cpu_setup = cpu_seconds();
    EventCameraSimulator camera(world, cal, cfg.sim.camera, s);
    const double cpu_ready = cpu_seconds();

    SimStatsOptions so;
    so.t_begin_us = t0;
    so.t_end_us = t1;
    so.width = camera.geometry().width;
    so.height = camera.geometry().height;
    SimStats stats(so);
    std::unique_ptr<Evt3FileWriter> writer;
    if (!save_raw.empty()) writer = std::make_unique<Evt3FileWriter>(save_raw, camera.geometry());

    std::vector<Event> events;
    std::vector<EventLabel> labels;
    double cpu_sim = 0.0;
    // Region cells follow each rotor's hub (ground truth), so the blade phase seen by a cell does
    // not drift as the drone moves.
    const mmeloc::geometry::PinholeCamera pinhole(cal.camera);
    const Eigen::Isometry3d T_EW = cal.T_WE.inverse();
    std::vector<Eigen::Vector2d> centers;
    for (std::int64_t t = t0; t < t1; t += slice_us) {
      const auto drone = world.drone(static_cast<double>(t + slice_us / 2) * 1e-6);
      centers.clear();
      for (const auto& r : drone.rotors) {
        const auto c = pinhole.project(T_EW * r.hub_W);
        centers.push_back(c.value_or(Eigen::Vector2d(-1e6, -1e6)));
      }
      stats.set_rotor_centers(centers);
      const double c0 = cpu_seconds();
      camera.simulate(t, std::min(t + slice_us, t1), events, labels);
      cpu_sim += cpu_seconds() - c0;
      stats.add(events, labels);
      if (writer) writer->write(events);
    }
    if (writer) writer->close();

    const auto& model = world.drone_model();
    fmt::print("scenario: {}\nseed: {}\nwindow_s: [{:.3f}, {:.3f})\n", world.config().name, s,
               t0 * 1e-6, t1 * 1e-6);
    fmt::print("illuminance_lux: {:.0f}\nbackground_activity_hz_per_px: {:.3f}\n",
               world.scene().illuminance_lux, camera.background_activity_hz());
    fmt::print("events: {}\nrate_mev_per_s: {:.3f}\nnoise_share: {:.3f}\n", stats.total(),
               stats.rate_hz() * 1e-6, stats.noise_share());
    const std::size_t drone_events =
        stats.count(EventSource::kDroneBody) + stats.count(EventSource::kPropeller);
    fmt::print("target_drone_events: {} ({:.1f} %, {:.3f} Mev/s)\n", drone_events,
               stats.total() ? 100.0 * drone_events / stats.total() : 0.0,
               drone_events / stats.duration_s() * 1e-6);
    for (int k = 0; k < kEventSourceCount; ++k) {
      const auto src = static_cast<EventSource>(k);
      const std::size_t n = stats.count(src);
      fmt::print("class_{}: {} ({:.1f} %, {:.3f} Mev/s, ON {:.3f})\n", to_string(src), n,
                 stats.total() ? 100.0 * n / stats.total() : 0.0, n / stats.duration_s() * 1e-6,
                 stats.on_fraction(src));
    }
    for (std::size_t r = 0; r < model.rotors.size(); ++r) {
      const double bpf = model.rotors[r].blade_count * model.rotors[r].rev_per_s;
      const SpectralPeak pk =
          dominant_peak(stats.rotor_spectrum(static_cast<int>(r)), kMinPeakHz, 1e9);
      const SpectralPeak disc =
          dominant_peak(stats.rotor_disc_spectrum(static_cast<int>(r)), kMinPeakHz, 1e9);
      fmt::print(
          "rotor_{}: events {}, blade_pass_hz {:.1f}, region_peak_hz {:.1f} (resolution {:.2f}, "
          "runner-up {:.3f}), disc_sum_peak_hz {:.1f}\n",
          r, stats.rotor_events(static_cast<int>(r)), bpf, pk.freq_hz, pk.resolution_hz,
          pk.runner_up_ratio, disc.freq_hz);
    }
    print_polarity("propeller", stats.polarity(PolarityClass::kPropeller));
    print_polarity("drone_body", stats.polarity(PolarityClass::kDroneBody));
    print_polarity("distractor", stats.polarity(PolarityClass::kDistractor));
    print_polarity("noise", stats.polarity(PolarityClass::kNoise));
    fmt::print("cpu_setup_s: {:.3f}\ncpu_simulate_s: {:.3f}\nsimulated_s_per_cpu_s: {:.2f}\n",
               cpu_ready - cpu_setup, cpu_sim, cpu_sim > 0.0 ? seconds / cpu_sim : 0.0);
    if (!save_raw.empty()) fmt::print("saved: {}\n", save_raw);
    return mmeloc::app::ExitCode::kOk;
  });
}
