// mmeloc-flight-link-sim-fc: a simulated PX4 flight controller on the scenario's drone. Streams
// HEARTBEAT, HIGHRES_IMU (the scenario's IMU), ATTITUDE and LOCAL_POSITION_NED over MAVLink 2 /
// UDP in scenario time, and checks every LANDING_TARGET it receives against the true pad position
// in its local frame. No DDS: it stands where the drone's autopilot would.
//
// Exit code 0 when the run met the expectations given on the command line (--expect-*), 1 when
// not, 2 on a configuration error.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>

#include "mmeloc/app/main.hpp"
#include "mmeloc/app/pacer.hpp"
#include "mmeloc/config/reader.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/flight_link/params.hpp"
#include "mmeloc/flight_link/sim_fc.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "transport.hpp"

using namespace mmeloc;
namespace fl = mmeloc::flight_link;

namespace {

struct SimParams {
  std::string scenario_file;
  fl::UdpParams udp;
  fl::SimFcParams fc;
  app::PacingParams pacing;
  double duration_s = 0.0;  ///< [s] 0 = the scenario's duration
};

SimParams parse(const config::Reader& r) {
  SimParams p;
  p.scenario_file = r.required<std::string>("scenario");
  const auto udp = r.section("udp");
  p.udp.bind_address = udp.required<std::string>("bind_address");
  p.udp.bind_port = udp.required<int>("bind_port", {0, 65535});
  p.udp.remote_address = udp.required<std::string>("remote_address");
  p.udp.remote_port = udp.required<int>("remote_port", {1, 65535});
  const auto f = r.section("fc");
  p.fc.heading_W_x_deg = f.required<double>("heading_W_x_deg", {-360.0, 360.0}, "deg");
  const auto o = f.sequence<double>("origin_W_m", 3, {-1e4, 1e4}, "m");
  p.fc.origin_W = {o[0], o[1], o[2]};
  p.fc.attitude_rate_hz = f.required<double>("attitude_rate_hz", {1.0, 1000.0}, "Hz");
  p.fc.local_position_rate_hz = f.required<double>("local_position_rate_hz", {1.0, 1000.0}, "Hz");
  p.fc.heartbeat_rate_hz = f.required<double>("heartbeat_rate_hz", {0.2, 50.0}, "Hz");
  p.fc.system_id = static_cast<std::uint8_t>(f.required<int>("system_id", {1, 255}));
  p.fc.component_id = static_cast<std::uint8_t>(f.required<int>("component_id", {1, 255}));
  p.pacing = app::parse_pacing(r);
  p.duration_s = r.required<double>("duration_s", {0.0, 1e6}, "s");
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("mmeloc-flight-link-sim-fc", [&] {
    dds::ShutdownSignal shutdown;

    CLI::App cli{"Simulated flight controller for the scenario, speaking MAVLink 2 over UDP"};
    std::string config_file = "config/flight-link/sim_fc.yaml";
    std::string scenario_override, pacing_override;
    double duration = -1.0, silent_after = -1.0, max_pad_error = -1.0;
    int bind_port = -1, remote_port = -1;
    std::uint64_t expect_landing_targets = 0, expect_heartbeats = 0;
    cli.add_option("--config", config_file, "simulated FC YAML");
    cli.add_option("--scenario", scenario_override, "scenario YAML (overrides the config)");
    cli.add_option("--duration", duration, "seconds of scenario time");
    cli.add_option("--pacing", pacing_override, "realtime | fast | <rate>");
    cli.add_option("--bind-port", bind_port, "UDP port to receive on")->check(CLI::Range(0, 65535));
    cli.add_option("--remote-port", remote_port, "companion's UDP port")
        ->check(CLI::Range(1, 65535));
    cli.add_option("--silent-after", silent_after,
                   "stop sending after this many scenario seconds (the link falls silent), keep "
                   "running to the end");
    cli.add_option("--expect-landing-targets", expect_landing_targets,
                   "fail unless at least this many LANDING_TARGETs arrive");
    cli.add_option("--expect-heartbeats", expect_heartbeats,
                   "fail unless at least this many companion HEARTBEATs arrive");
    cli.add_option("--max-pad-error-m", max_pad_error,
                   "fail if a LANDING_TARGET is farther than this from the true pad position");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }
    SimParams p = config::load<SimParams>(config_file, 1, parse);
    if (!scenario_override.empty()) p.scenario_file = scenario_override;
    if (duration >= 0) p.duration_s = duration;
    if (!pacing_override.empty()) p.pacing = app::pacing_from_string(pacing_override);
    if (bind_port >= 0) p.udp.bind_port = bind_port;
    if (remote_port >= 0) p.udp.remote_port = remote_port;

    const scenario::ScenarioConfig scenario = scenario::load_scenario(p.scenario_file);
    const scenario::World world(scenario, scenario.seed);
    const double duration_s =
        p.duration_s > 0 ? std::min(p.duration_s, world.duration_s()) : world.duration_s();
    const auto end_ns = static_cast<std::int64_t>(std::llround(duration_s * 1e9));
    const auto silent_ns = silent_after >= 0
                               ? static_cast<std::int64_t>(std::llround(silent_after * 1e9))
                               : end_ns + 1;

    std::mutex mutex;  // guards fc
    fl::SimFc fc(world, p.fc);
    auto transport = fl::open_udp(p.udp);
    spdlog::info("sim-fc: scenario {} ({:.1f} s) on {}; pad at ({:.3f}, {:.3f}, {:.3f}) m in NED",
                 scenario.name, duration_s, transport->describe(), fc.pad_in_N().x(),
                 fc.pad_in_N().y(), fc.pad_in_N().z());

    std::jthread rx([&](std::stop_token stop) {
      std::array<std::uint8_t, 4096> buf{};
      while (!stop.stop_requested()) {
        bool datagram = false;
        const std::size_t n = transport->read(buf, std::chrono::milliseconds(200), datagram);
        if (n == 0) continue;
        std::lock_guard<std::mutex> lock(mutex);
        fc.receive(std::span<const std::uint8_t>(buf.data(), n));
      }
    });

    app::Pacer pacer(p.pacing, app::sim_epoch_from_environment());  // one pad clock
    std::vector<std::uint8_t> datagram;
    std::uint64_t sent = 0;
    bool stopped = false;
    while (true) {
      const std::int64_t t = fc.next_stamp_ns();
      if (t > end_ns) break;
      if (const auto due = pacer.due(t); due && shutdown.wait_until(*due)) {
        stopped = true;
        break;
      }
      // Every message of this instant in one datagram.
      datagram.clear();
      while (fc.next_stamp_ns() == t) fc.emit_next(datagram);
      if (t < silent_ns) {
        transport->write(datagram);
        ++sent;
      }
      if (shutdown.requested()) {
        stopped = true;
        break;
      }
    }
    rx.request_stop();
    transport->wake();
    rx.join();

    const fl::SimFcReport r = fc.report();
    const double mean_err = r.landing_targets_in > 0
                                ? r.sum_pad_error_m / static_cast<double>(r.landing_targets_in)
                                : 0.0;
    std::printf(
        "sim-fc: %llu datagrams sent; received %llu heartbeats, %llu landing targets (%llu of the "
        "wrong form), %llu vision positions, %llu skipped; pad error mean %.4f m, max %.4f m "
        "(%s)\n",
        static_cast<unsigned long long>(sent), static_cast<unsigned long long>(r.heartbeats_in),
        static_cast<unsigned long long>(r.landing_targets_in),
        static_cast<unsigned long long>(r.landing_targets_bad_form),
        static_cast<unsigned long long>(r.vision_positions_in),
        static_cast<unsigned long long>(r.skipped_in), mean_err, r.max_pad_error_m,
        stopped ? "stopped by signal" : "scenario complete");
    bool ok = r.landing_targets_in >= expect_landing_targets &&
              r.heartbeats_in >= expect_heartbeats && r.landing_targets_bad_form == 0;
    if (max_pad_error >= 0 && r.max_pad_error_m > max_pad_error) ok = false;
    return ok ? app::ExitCode::kOk : app::ExitCode::kRuntimeError;
  });
}
