// mmeloc-flight-link: the link between mmE-Loc and the drone's flight controller. Receives the
// FC's MAVLink 2 stream (HIGHRES_IMU / SCALED_IMU, ATTITUDE, LOCAL_POSITION_NED, HEARTBEAT) over
// UDP or a serial port and publishes ImuSample; sends every usable DroneLocation to the FC as
// LANDING_TARGET (and optionally VISION_POSITION_ESTIMATE) at the rate the link allows; sends its
// own HEARTBEAT and reports the link's state and the codec's counters in its health.
#include "mmeloc/app/main.hpp"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <array>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>

#include "conversions.hpp"
#include "mmeloc/dds/health_publisher.hpp"
#include "mmeloc/dds/node_cli.hpp"
#include "mmeloc/dds/node_config.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/flight_link/link.hpp"
#include "mmeloc/flight_link/params.hpp"
#include "mmeloc/msg/DroneLocationPubSubTypes.h"
#include "mmeloc/msg/ImuSamplePubSubTypes.h"
#include "mmeloc/stats/stats.hpp"
#include "transport.hpp"

using namespace mmeloc;
namespace mdds = mmeloc::dds;  // Fast DDS declares a global namespace `dds`
namespace fl = mmeloc::flight_link;

namespace {
// The I/O thread wakes at least this often to send heartbeats and check the link timeout.
constexpr std::chrono::milliseconds kTick{50};
}  // namespace

int main(int argc, char** argv) {
  return app::run_main("mmeloc-flight-link", [&] {
    mdds::ShutdownSignal shutdown;  // first: blocks the signals before any DDS thread starts

    CLI::App cli{"MAVLink 2 link to the flight controller: IMU in, landing target out, over DDS"};
    std::string config_file = "config/flight-link/flight_link.yaml";
    std::string pad_file = "config/pads/pad_A.yaml";
    mdds::NodeDdsOverrides overrides;
    int bind_port = -1, remote_port = -1;
    cli.add_option("--config", config_file, "flight-link YAML");
    cli.add_option("--pad-config", pad_file, "pad YAML (DDS domain, pad id, QoS file)");
    mdds::add_node_dds_options(cli, overrides);
    cli.add_option("--bind-port", bind_port, "UDP port to receive on (overrides link.udp)")
        ->check(CLI::Range(0, 65535));
    cli.add_option("--remote-port", remote_port, "FC's UDP port (overrides link.udp)")
        ->check(CLI::Range(1, 65535));
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    fl::Params params = fl::load_params(config_file);
    if (bind_port >= 0) params.udp.bind_port = bind_port;
    if (remote_port >= 0) params.udp.remote_port = remote_port;
    mdds::NodeDdsConfig dds_cfg = mdds::load_node_dds_config(pad_file);
    overrides.apply(dds_cfg);
    const std::string partition = dds_cfg.partition();

    std::unique_ptr<fl::ByteLink> transport = params.transport == fl::Transport::Udp
                                                  ? fl::open_udp(params.udp)
                                                  : fl::open_serial(params.serial);

    std::mutex mutex;  // guards link
    fl::FlightLink link(params);
    std::atomic<std::uint64_t> imu_seq{0}, write_failures{0};

    // Publishes small samples only: a small shared-memory segment (Fast DDS keeps all of it
    // resident).
    auto participant_config = dds_cfg.participant("flight-link");
    participant_config.shm_segment_bytes = mdds::kSmallShmSegmentBytes;
    mdds::Participant participant(participant_config);
    auto imu_writer = participant.make_writer<msg::ImuSamplePubSubType>(
        mdds::topics::kImu, mdds::profiles::kSensorStream, partition);
    mdds::HealthPublisher health(
        participant,
        {.service = "flight-link", .pad_id = dds_cfg.pad_id, .instance = "flight-link",
         .on_handshake_stalled = mdds::restart_on_stalled_handshake(shutdown)}, partition);

    auto location_reader = participant.make_reader<msg::DroneLocationPubSubType>(
        mdds::topics::kDroneLocation, mdds::profiles::kEstimate, partition,
        [&](const msg::DroneLocation& in, const mdds::SampleMeta&) {
          const fl::LocationFix fix = fl::from_msg(in);
          std::vector<std::uint8_t> out;
          {
            std::lock_guard<std::mutex> lock(mutex);
            link.on_fix(fix, stats::monotonic_ns(), out);
          }
          if (!out.empty() && !transport->write(out)) {
            write_failures.fetch_add(1, std::memory_order_relaxed);
            health.count_error();
          }
        });

    // Health: the codec's skips and the link's traffic as named counters.
    auto counter = [&](auto field) {
      return [&, field]() -> std::uint64_t {
        std::lock_guard<std::mutex> lock(mutex);
        return field(link);
      };
    };
    using L = const fl::FlightLink&;
    health.add_counter("mavlink_frames_in",
                       counter([](L l) { return l.parser_counters().frames; }));
    health.add_counter("mavlink_crc_errors",
                       counter([](L l) { return l.parser_counters().crc_errors; }));
    health.add_counter("mavlink_truncated",
                       counter([](L l) { return l.parser_counters().truncated; }));
    health.add_counter("mavlink_unknown",
                       counter([](L l) { return l.parser_counters().unknown_messages; }));
    health.add_counter("mavlink_bad_flags",
                       counter([](L l) { return l.parser_counters().bad_flags; }));
    health.add_counter("mavlink_bytes_skipped",
                       counter([](L l) { return l.parser_counters().bytes_skipped; }));
    health.add_counter("fc_heartbeats_in", counter([](L l) { return l.counters().heartbeats_in; }));
    health.add_counter("landing_targets_out",
                       counter([](L l) { return l.counters().landing_targets_out; }));
    health.add_counter("vision_positions_out",
                       counter([](L l) { return l.counters().vision_positions_out; }));
    health.add_counter("fixes_rate_limited",
                       counter([](L l) { return l.counters().fixes_rate_limited; }));
    health.add_counter("fixes_unusable", counter([](L l) { return l.counters().fixes_unusable; }));
    health.add_counter("fixes_no_local_position",
                       counter([](L l) { return l.counters().fixes_no_local_position; }));
    health.add_counter("link_losses", counter([](L l) { return l.counters().link_losses; }));
    health.add_counter("link_write_failures", [&] { return write_failures.load(); });
    health.add_input(location_reader);
    health.add_output(imu_writer);
    health.start();
    health.set_status(msg::HEALTH_WARN, "waiting for the flight controller's heartbeat");
    spdlog::info("flight-link: pad {} on {}", dds_cfg.pad_id, transport->describe());

    std::jthread io([&](std::stop_token stop) {
      std::array<std::uint8_t, 4096> buf{};
      std::vector<fl::ImuReading> readings;
      std::vector<std::uint8_t> out;
      fl::LinkState reported = fl::LinkState::Waiting;
      while (!stop.stop_requested()) {
        bool datagram = false;
        std::size_t n = 0;
        try {
          n = transport->read(buf, kTick, datagram);
        } catch (const std::exception& e) {
          spdlog::error("flight-link: {}", e.what());
          health.count_error();
          health.set_status(msg::HEALTH_ERROR, e.what());
          shutdown.request();
          return;
        }
        const std::int64_t now = stats::monotonic_ns();
        readings.clear();
        out.clear();
        fl::LinkState state;
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (n > 0) {
            link.receive(std::span<const std::uint8_t>(buf.data(), n), now, datagram,
                         [&](const fl::ImuReading& r) { readings.push_back(r); });
          }
          link.heartbeat_due(now, out);
          state = link.link_state(now);
        }
        for (const fl::ImuReading& r : readings) {
          msg::ImuSample m = fl::to_msg(r, dds_cfg.pad_id, imu_seq.fetch_add(1), now);
          m.header().t_driver_out_ns(stats::monotonic_ns());
          imu_writer.publish(m);
        }
        if (!out.empty()) transport->write(out);  // before the first datagram: no peer yet
        if (state != reported) {
          reported = state;
          if (state == fl::LinkState::Up) {
            spdlog::info("flight-link: flight controller link up");
            health.set_status(msg::HEALTH_OK, "link up");
          } else if (state == fl::LinkState::Lost) {
            spdlog::warn("flight-link: no heartbeat for {:.1f} s: link lost",
                         params.link_timeout_s);
            health.set_status(msg::HEALTH_ERROR, "link lost: no flight controller heartbeat");
          }
        }
      }
    });

    shutdown.wait();
    io.request_stop();
    transport->wake();
    io.join();
    health.stop();
    location_reader = {};
    const fl::ParserCounters pc = link.parser_counters();
    const fl::LinkCounters lc = link.counters();
    std::printf(
        "flight-link: %llu frames in (%llu crc errors, %llu truncated, %llu unknown), "
        "%llu IMU samples out, %llu landing targets out, %llu link losses (stopped by signal %d)\n",
        static_cast<unsigned long long>(pc.frames), static_cast<unsigned long long>(pc.crc_errors),
        static_cast<unsigned long long>(pc.truncated),
        static_cast<unsigned long long>(pc.unknown_messages),
        static_cast<unsigned long long>(lc.imu_out),
        static_cast<unsigned long long>(lc.landing_targets_out),
        static_cast<unsigned long long>(lc.link_losses), shutdown.signal_number());
    return shutdown.restart_requested() ? app::ExitCode::kRestart : app::ExitCode::kOk;
  });
}
