// mmeloc-event-driver: turns the event camera (simulated by default, or a RAW / text recording)
// into EventPacket slices on DDS, paced by the events' own time. A slice larger than the transport
// is configured to carry is dropped whole, counted in every later packet and in health, and
// logged, so the driver never stalls behind a burst. Decode defects of a recording are counted per
// kind in health (decode_<kind>, input_<error>) and logged with their byte offsets (rate-limited).
#include "conversions.hpp"
#include "mmeloc/event_driver/event_slicer.hpp"
#include "issue_log.hpp"

#include "mmeloc/app/main.hpp"
#include "mmeloc/app/pacer.hpp"
#include "mmeloc/dds/health_publisher.hpp"
#include "mmeloc/dds/node_cli.hpp"
#include "mmeloc/dds/node_config.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/event_driver/event_driver_params.hpp"
#include "mmeloc/event_driver/file_source.hpp"
#include "mmeloc/event_driver/sim_camera.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/msg/EventPacketPubSubTypes.h"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"
#include "mmeloc/stats/stats.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>

using namespace mmeloc;
namespace mdds = mmeloc::dds;  // Fast DDS declares a global namespace `dds`
namespace ed = mmeloc::event_driver;

namespace {

app::PacingParams to_pacing(const ed::ReplayParams& r) {
  app::PacingParams p;
  if (r.pacing == ed::Pacing::kFast) p.mode = app::PacingParams::Mode::kFast;
  if (r.pacing == ed::Pacing::kRate) {
    p.mode = app::PacingParams::Mode::kRate;
    p.rate = r.rate_factor;
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("mmeloc-event-driver", [&] {
    mdds::ShutdownSignal shutdown;  // first: blocks the signals before any DDS thread starts

    CLI::App cli{"Publish event-camera slices (simulated or recorded) on DDS"};
    std::string config_file = "config/event-driver/event_driver.yaml";
    std::string pad_file = "config/pads/pad_A.yaml";
    std::string pacing_override;
    mdds::NodeDdsOverrides overrides;
    double duration_s = 0.0;
    std::string file_override;
    mdds::SubscriberWait wait;
    std::size_t max_events_per_packet = 2'000'000;  // 16 MB of packed events, < the 64 MiB segment
    cli.add_option("--config", config_file, "event-driver YAML");
    cli.add_option("--pad-config", pad_file, "pad YAML (DDS domain, pad id, QoS file)");
    cli.add_option("--pacing", pacing_override, "realtime | fast | <rate> (overrides the config)");
    cli.add_option("--duration", duration_s, "seconds of sensor time to publish (0 = all)");
    mdds::add_node_dds_options(cli, overrides);
    mdds::add_subscriber_wait_options(cli, wait);
    cli.add_option("--max-events-per-packet", max_events_per_packet,
                   "larger slices are dropped whole and counted");
    cli.add_option("--file", file_override,
                   "play this RAW / DAT / text recording (overrides the config's source)");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    ed::EventDriverParams params = ed::load_event_driver_params(config_file);
    if (!file_override.empty()) {
      if (params.source == ed::SourceKind::kSim) params.source = ed::SourceKind::kRaw;
      params.file_path = file_override;
    }
    mdds::NodeDdsConfig dds_cfg = mdds::load_node_dds_config(pad_file);
    overrides.apply(dds_cfg);
    app::PacingParams pacing = to_pacing(params.replay);
    if (!pacing_override.empty()) pacing = app::pacing_from_string(pacing_override);
    const std::string partition = dds_cfg.partition();

    // The source: the simulated camera on the scenario world, or a recording.
    std::unique_ptr<scenario::World> world;
    std::unique_ptr<ed::sim::EventCameraSimulator> camera;
    std::unique_ptr<ed::FileSource> file;
    ed::Geometry geometry;
    if (params.source == ed::SourceKind::kSim) {
      world = std::make_unique<scenario::World>(scenario::load_scenario(params.sim.scenario_file),
                                                params.sim.seed);
      const auto calibration = geometry::load_calibration(params.sim.calibration_file);
      camera = std::make_unique<ed::sim::EventCameraSimulator>(*world, calibration,
                                                               params.sim.camera, params.sim.seed);
      geometry = camera->geometry();
    }

    mdds::Participant participant(dds_cfg.participant("event-driver"));
    auto writer = participant.make_writer<msg::EventPacketPubSubType>(
        mdds::topics::kEvents, mdds::profiles::kSensorStreamLarge, partition);
    std::atomic<std::uint64_t> events_published{0}, overflow_slices{0}, write_failed_slices{0},
        read_errors{0};
    std::array<std::atomic<std::uint64_t>, ed::kDecodeIssueKinds> decode_issues{};
    std::array<std::atomic<std::uint64_t>, ed::kFileOpenErrors.size() + 1> open_errors{};
    mdds::HealthPublisher health(participant,
                                 {.service = "event-driver", .pad_id = dds_cfg.pad_id,
                                  .instance = "event-driver",
         .on_handshake_stalled = mdds::restart_on_stalled_handshake(shutdown)},
                                 partition);
    health.add_output(writer);
    health.add_counter("events_published", [&] { return events_published.load(); });
    health.add_counter("overflow_slices", [&] { return overflow_slices.load(); });
    health.add_counter("write_failed_slices", [&] { return write_failed_slices.load(); });
    // Every defect kind of a recording is its own counter, registered for every source so that a
    // monitor sees the same set (zeros) whatever plays.
    for (std::size_t k = 0; k < ed::kDecodeIssueKinds; ++k) {
      health.add_counter("decode_" + std::string(ed::to_string(static_cast<ed::DecodeIssue>(k))),
                         [&decode_issues, k] { return decode_issues[k].load(); });
    }
    for (const ed::FileOpenError e : ed::kFileOpenErrors) {
      health.add_counter("input_" + std::string(ed::to_string(e)), [&open_errors, e] {
        return open_errors[static_cast<std::size_t>(e)].load();
      });
    }
    health.add_counter("input_read_errors", [&] { return read_errors.load(); });
    health.start();
    health.set_status(msg::HEALTH_OK, "source " + ed::to_string(params.source));
    if (!mdds::wait_for_subscribers(wait, health, mdds::kSubscriberWaitTimeout, shutdown, writer)) {
      spdlog::warn("event-driver: {} subscriber(s) / {} monitor(s) not matched in time",
                   wait.subscribers, wait.monitors);
    }

    // A recording is opened once DDS is up, so that a file that cannot be read is reported in
    // health as well as in the log and the exit code.
    ed::IssueLog issue_log({},
                           [](const std::string& line) { spdlog::warn("event-driver: {}", line); });
    if (params.source != ed::SourceKind::kSim) {
      ed::FileSourceOptions options;
      options.on_issue = [&](const ed::IssueEvent& issue) {
        decode_issues[static_cast<std::size_t>(issue.kind)].fetch_add(issue.count);
        issue_log.on_issue(issue, stats::monotonic_ns());
      };
      auto opened = ed::FileSource::open(params.file_path, options);
      if (!opened.source) {
        open_errors[static_cast<std::size_t>(opened.kind)].fetch_add(1);
        spdlog::error("event-driver: input {} at byte {}: {}", ed::to_string(opened.kind),
                      opened.error_offset, opened.error);
        health.set_status(msg::HEALTH_ERROR, "input " + std::string(ed::to_string(opened.kind)));
        health.stop();  // the last report carries the counter
        std::fprintf(stderr, "mmeloc-event-driver: %s\n", opened.error.c_str());
        return app::ExitCode::kInputError;
      }
      file = std::move(opened.source);
      geometry = file->geometry();
    }

    // The simulator shares the pad's epoch with the other simulated sources; recordings keep their
    // own stamps and anchor on their first slice.
    app::Pacer pacer(pacing, params.source == ed::SourceKind::kSim ? app::sim_epoch_from_environment()
                                                                    : std::nullopt);
    ed::PacketCounters counters;
    msg::EventPacket packet;
    std::uint64_t seq = 0;
    bool stopped = false;
    bool interrupted = false;  // stopped by a shutdown request before the source was done
    auto publish_slice = [&](std::int64_t begin_us, std::int64_t end_us,
                             std::span<const ed::Event> events) {
      if (stopped) return;
      // The slice is complete at its end time: wait for it in sensor time (without pacing, a
      // shutdown is still seen at every slice).
      const auto due = pacer.due(end_us * 1000);
      if (due ? shutdown.wait_until(*due) : shutdown.requested()) {
        stopped = interrupted = true;
        return;
      }
      const std::int64_t complete_ns = stats::monotonic_ns();
      std::span<const ed::Event> sent = events;
      if (events.size() > max_events_per_packet) {
        ++counters.overflow_slices_total;
        counters.overflow_events_total += events.size();
        overflow_slices.fetch_add(1);
        health.count_skip();
        spdlog::warn("event-driver: slice [{}, {}) us has {} events, more than the {} a packet "
                     "carries: dropped whole ({} slices so far)",
                     begin_us, end_us, events.size(), max_events_per_packet,
                     counters.overflow_slices_total);
        sent = {};
      }
      if (file) {
        const auto& c = file->counters();
        counters.decode_errors_total = c.total_issues() - c.count(ed::DecodeIssue::kOutOfBounds);
        counters.out_of_range_total = c.count(ed::DecodeIssue::kOutOfBounds);
      }
      ed::to_msg(begin_us, end_us, sent, geometry, counters, dds_cfg.pad_id, seq++, packet);
      packet.header().t_source_complete_ns(complete_ns);
      packet.header().t_driver_out_ns(stats::monotonic_ns());
      if (writer.publish(packet)) {
        events_published.fetch_add(sent.size());
      } else {
        // The writer refused the slice (a reader held it past max_blocking_time): it is dropped
        // whole; the next slice goes on.
        const std::uint64_t n = write_failed_slices.fetch_add(1) + 1;
        health.count_error();
        if (n <= 10 || n % 1000 == 0) {
          spdlog::warn("event-driver: slice [{}, {}) us not accepted by DDS: dropped whole ({} so "
                       "far)", begin_us, end_us, n);
        }
      }
    };

    const auto limit_us = static_cast<std::int64_t>(std::llround(duration_s * 1e6));
    if (camera) {
      const auto start_us = static_cast<std::int64_t>(std::llround(params.sim.start_s * 1e6));
      const auto end_us = duration_s > 0
                              ? start_us + limit_us
                              : static_cast<std::int64_t>(std::llround(world->duration_s() * 1e6));
      std::vector<ed::Event> events;
      std::vector<ed::sim::EventLabel> labels;
      for (std::int64_t t = start_us; t + params.slice_us <= end_us && !stopped; t += params.slice_us) {
        camera->simulate(t, t + params.slice_us, events, labels);
        publish_slice(t, t + params.slice_us, events);
      }
    } else {
      std::int64_t first_us = -1;
      ed::EventSlicer slicer(params.slice_us, [&](std::int64_t b, std::int64_t e,
                                                   std::span<const ed::Event> ev) {
        if (first_us < 0) first_us = b;
        if (limit_us > 0 && e > first_us + limit_us) stopped = true;
        publish_slice(b, e, ev);
      });
      while (!stopped && file->read_chunk(slicer)) {
      }
      if (!stopped) slicer.flush();
      issue_log.flush();
      if (!file->io_error().empty()) {
        read_errors.fetch_add(1);
        spdlog::error("event-driver: {}", file->io_error());
      }
      const std::string issues = file->counters().describe_issues();
      if (!issues.empty()) {
        spdlog::warn("event-driver: decode issues in {}:\n{}", params.file_path, issues);
        health.set_status(msg::HEALTH_WARN, "decoded with " +
                                                std::to_string(file->counters().total_issues()) +
                                                " issue(s)");
      }
    }
    // Packets still unacknowledged by reliable readers get a bounded moment before the writer
    // goes (the end of a recording must not lose its last slices).
    writer.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    health.stop();
    std::printf("event-driver: published %llu slices, %llu events, %llu slices dropped (%s)\n",
                static_cast<unsigned long long>(seq),
                static_cast<unsigned long long>(events_published.load()),
                static_cast<unsigned long long>(counters.overflow_slices_total),
                interrupted ? "stopped" : "source complete");
    // A restart only for a run cut short by it; a source that finished is done.
    return interrupted && shutdown.restart_requested() ? app::ExitCode::kRestart
                                                       : app::ExitCode::kOk;
  });
}
