// mmeloc-radar-driver: turns the radar (simulated by default, a DCA1000 raw capture through the
// host FMCW chain, or the TI demo's UART TLV stream from a serial port or a capture file) into
// RadarScan frames on DDS. Corrupt input is counted, logged with its byte offset and skipped;
// the stream resynchronises. With the live UART source and `uart.send_cfg`, the .cfg is sent to
// the sensor's CLI port first; a command it refuses (or does not answer) ends start-up with the
// .cfg line and the reply: exit 2 for a refusal (fix the .cfg), 1 for no answer.
#include "conversions.hpp"

#include "mmeloc/app/main.hpp"
#include "mmeloc/app/pacer.hpp"
#include "mmeloc/dds/health_publisher.hpp"
#include "mmeloc/dds/node_cli.hpp"
#include "mmeloc/dds/node_config.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/msg/RadarScanPubSubTypes.h"
#include "mmeloc/radar_driver/cfg_sender.hpp"
#include "mmeloc/radar_driver/dca1000_source.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"
#include "mmeloc/radar_driver/serial_port.hpp"
#include "mmeloc/radar_driver/driver_config.hpp"
#include "mmeloc/radar_driver/sim_source.hpp"
#include "mmeloc/radar_driver/uart_tlv_parser.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"
#include "mmeloc/stats/stats.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace mmeloc;
namespace mdds = mmeloc::dds;  // Fast DDS declares a global namespace `dds`
namespace rd = mmeloc::radar_driver;

int main(int argc, char** argv) {
  return app::run_main("mmeloc-radar-driver", [&] {
    mdds::ShutdownSignal shutdown;  // first: blocks the signals before any DDS thread starts

    CLI::App cli{"Publish radar scans (simulated, DCA1000 raw, or TI UART) on DDS"};
    std::string config_file = "config/radar-driver/radar_driver.yaml";
    std::string pad_file = "config/pads/pad_A.yaml";
    std::string pacing_override, uart_file;
    mdds::NodeDdsOverrides overrides;
    double duration_s = 0.0;
    mdds::SubscriberWait wait;
    cli.add_option("--config", config_file, "radar-driver YAML");
    cli.add_option("--pad-config", pad_file, "pad YAML (DDS domain, pad id, QoS file)");
    cli.add_option("--pacing", pacing_override, "realtime | fast | <rate> (sim and dca1000)");
    cli.add_option("--duration", duration_s, "seconds of sensor time to publish (0 = all)");
    mdds::add_node_dds_options(cli, overrides);
    cli.add_option("--uart-capture", uart_file,
                   "replay a TI UART capture file instead of the configured source");
    mdds::add_subscriber_wait_options(cli, wait);
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    const rd::RadarDriverConfig cfg = rd::load_radar_driver_config(config_file);
    mdds::NodeDdsConfig dds_cfg = mdds::load_node_dds_config(pad_file);
    overrides.apply(dds_cfg);
    const std::string partition = dds_cfg.partition();
    const rd::ChirpConfig chirp = rd::load_chirp_config(cfg.chirp_cfg);
    const geometry::Calibration calibration = geometry::load_calibration(cfg.calibration);
    app::PacingParams pacing;
    if (cfg.source == rd::RadarSourceKind::kSim && !cfg.sim.realtime) {
      pacing.mode = app::PacingParams::Mode::kFast;
    }
    if (!pacing_override.empty()) pacing = app::pacing_from_string(pacing_override);
    const rd::RadarSourceKind source = uart_file.empty() ? cfg.source : rd::RadarSourceKind::kUart;

    // Configure the live sensor before any DDS entity exists: a refused .cfg fails fast.
    if (source == rd::RadarSourceKind::kUart && uart_file.empty() && cfg.uart.send_cfg) {
      rd::SerialPort cli_port(cfg.uart.cli_device, cfg.uart.cli_baud);
      cli_port.flush_input();
      rd::CfgSendOptions options;
      options.reply_timeout = std::chrono::milliseconds(
          static_cast<std::int64_t>(std::llround(cfg.uart.cli_reply_timeout_s * 1e3)));
      try {
        const rd::CfgSendResult sent = rd::send_cfg_file(cli_port, cfg.chirp_cfg, options);
        spdlog::info("radar-driver: {} commands of {} accepted by the sensor on {}",
                     sent.replies.size(), cfg.chirp_cfg, cfg.uart.cli_device);
      } catch (const rd::CfgSendError& e) {
        std::fprintf(stderr, "mmeloc-radar-driver: %s: %s\n", cfg.uart.cli_device.c_str(),
                     e.what());
        return e.rejected() ? app::ExitCode::kConfigError : app::ExitCode::kRuntimeError;
      }
    }

    // Publishes small samples only: a small shared-memory segment (Fast DDS keeps all of it
    // resident).
    auto participant_config = dds_cfg.participant("radar-driver");
    participant_config.shm_segment_bytes = mdds::kSmallShmSegmentBytes;
    mdds::Participant participant(participant_config);
    auto writer = participant.make_writer<msg::RadarScanPubSubType>(
        mdds::topics::kRadar, mdds::profiles::kSensorStream, partition);
    mdds::HealthPublisher health(participant,
                                 {.service = "radar-driver", .pad_id = dds_cfg.pad_id,
                                  .instance = "radar-driver",
         .on_handshake_stalled = mdds::restart_on_stalled_handshake(shutdown)},
                                 partition);
    health.add_output(writer);
    health.start();
    health.set_status(msg::HEALTH_OK, std::string("source ") + rd::to_string(source));
    if (!mdds::wait_for_subscribers(wait, health, mdds::kSubscriberWaitTimeout, shutdown, writer)) {
      spdlog::warn("radar-driver: {} subscriber(s) / {} monitor(s) not matched in time",
                   wait.subscribers, wait.monitors);
    }

    rd::ScanCounters counters;
    msg::RadarScan scan;
    std::uint64_t seq = 0;
    // The simulator shares the pad's epoch with the other simulated sources; recordings keep their
    // own stamps and anchor on their first scan.
    app::Pacer pacer(pacing, source == rd::RadarSourceKind::kSim ? app::sim_epoch_from_environment()
                                                                  : std::nullopt);
    bool stopped = false;
    bool interrupted = false;  // stopped by a shutdown request before the source was done
    const auto limit_ns = static_cast<std::int64_t>(std::llround(duration_s * 1e9));
    std::int64_t first_stamp_ns = -1;
    // Publishes one frame; `paced` frames wait for their own time (files and the simulator),
    // live UART frames go out as they arrive.
    auto publish = [&](const rd::RadarFrame& frame, bool paced) {
      if (stopped) return;
      if (first_stamp_ns < 0) first_stamp_ns = frame.stamp_ns;
      if (limit_ns > 0 && frame.stamp_ns - first_stamp_ns >= limit_ns) {
        stopped = true;
        return;
      }
      if (paced) {
        const std::int64_t complete_ns =
            frame.stamp_ns + static_cast<std::int64_t>(std::llround(chirp.frame_period_s * 1e9));
        if (const auto due = pacer.due(complete_ns); due && shutdown.wait_until(*due)) {
          stopped = interrupted = true;
          return;
        }
      }
      const std::int64_t complete = stats::monotonic_ns();
      rd::to_msg(frame, chirp, counters, dds_cfg.pad_id, seq++, scan);
      scan.header().t_source_complete_ns(complete);
      scan.header().t_driver_out_ns(stats::monotonic_ns());
      if (!writer.publish(scan)) health.count_error();
      if (shutdown.requested()) stopped = interrupted = true;
    };

    rd::RadarFrame frame;
    if (source == rd::RadarSourceKind::kSim) {
      const scenario::World world(scenario::load_scenario(cfg.sim.scenario), cfg.sim.seed);
      rd::SimulatedRadarSource sim(world, calibration, chirp,
                                   rd::load_processing_params(cfg.processing), cfg.sim.params,
                                   cfg.sim.seed,
                                   static_cast<std::int64_t>(std::llround(cfg.sim.start_time_s * 1e9)));
      std::vector<rd::PointLabel> labels;
      while (!stopped && sim.next(frame, labels)) publish(frame, true);
    } else if (source == rd::RadarSourceKind::kDca1000) {
      rd::Dca1000Source capture(cfg.dca1000.file, chirp, calibration.radar,
                                rd::load_processing_params(cfg.processing), cfg.dca1000.loop);
      while (!stopped && capture.next(frame)) publish(frame, true);
    } else {
      // TI demo UART stream: a capture file (replayed as fast as it parses; its frames carry no
      // host time, so they are stamped on arrival here) or the live data port.
      rd::UartTlvParser parser(
          [&](const rd::RadarFrame& f) {
            rd::RadarFrame stamped = f;
            stamped.stamp_ns = stats::monotonic_ns();
            publish(stamped, false);
          },
          [&](const rd::UartParseError& e) {
            ++counters.parse_errors_total;
            if (e.frame_dropped) ++counters.frames_dropped_total;
            health.count_skip();
            spdlog::warn("radar-driver: UART {} at byte {}: {}", rd::to_string(e.kind), e.offset,
                         e.detail);
          });
      std::vector<std::uint8_t> buffer(1 << 16);
      const std::string path = uart_file.empty() ? cfg.uart.data_device : uart_file;
      if (std::filesystem::is_regular_file(path)) {
        std::ifstream in(path, std::ios::binary);
        while (!stopped && in) {
          in.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(buffer.size()));
          parser.feed({buffer.data(), static_cast<std::size_t>(in.gcount())});
        }
      } else {
        rd::SerialPort port(path, cfg.uart.data_baud);
        while (!stopped && !shutdown.requested()) {
          const std::size_t n = port.read(buffer, std::chrono::milliseconds(100));
          parser.feed({buffer.data(), n});
        }
        interrupted = interrupted || shutdown.requested();  // a live port is never done
      }
      parser.finish();
    }
    health.stop();
    std::printf("radar-driver: published %llu scans, %llu parse errors (%s)\n",
                static_cast<unsigned long long>(seq),
                static_cast<unsigned long long>(counters.parse_errors_total),
                interrupted ? "stopped" : "source complete");
    // A restart only for a run cut short by it; a source that finished is done.
    return interrupted && shutdown.restart_requested() ? app::ExitCode::kRestart
                                                       : app::ExitCode::kOk;
  });
}
