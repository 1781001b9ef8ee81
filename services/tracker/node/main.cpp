// mmeloc-tracker: CCT as a DDS service. Subscribes to the pad's EventPacket and RadarScan topics,
// finds the landing drone in both, and publishes DroneMeasurement (one per event slice in which it
// is tracked) and ObjectTrackArray (every tracked object, for monitoring).
#include "conversions.hpp"

#include "mmeloc/app/main.hpp"
#include "mmeloc/dds/health_publisher.hpp"
#include "mmeloc/dds/node_cli.hpp"
#include "mmeloc/dds/node_config.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/msg/DroneMeasurementPubSubTypes.h"
#include "mmeloc/msg/EventPacketPubSubTypes.h"
#include "mmeloc/msg/ObjectTrackPubSubTypes.h"
#include "mmeloc/msg/RadarScanPubSubTypes.h"
#include "mmeloc/stats/stats.hpp"
#include "mmeloc/tracker/cct.hpp"
#include "mmeloc/tracker/params.hpp"
#include "mmeloc/tracker/scan_reorder.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <limits>
#include <optional>
#include <cstdio>
#include <mutex>

using namespace mmeloc;
namespace mdds = mmeloc::dds;  // Fast DDS declares a global namespace `dds`

int main(int argc, char** argv) {
  return app::run_main("mmeloc-tracker", [&] {
    mdds::ShutdownSignal shutdown;  // first: blocks the signals before any DDS thread starts

    CLI::App cli{"CCT: find and track the landing drone in events and radar"};
    std::string config_file = "config/tracker/tracker.yaml";
    std::string calibration_file = "config/calibration/pad_default.yaml";
    std::string pad_file = "config/pads/pad_A.yaml";
    mdds::NodeDdsOverrides overrides;
    cli.add_option("--config", config_file, "tracker YAML");
    cli.add_option("--calibration", calibration_file, "pad calibration YAML");
    cli.add_option("--pad-config", pad_file, "pad YAML (DDS domain, pad id, QoS file)");
    mdds::add_node_dds_options(cli, overrides);
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    const tracker::Params params = tracker::load_params(config_file);
    const geometry::Calibration calibration = geometry::load_calibration(calibration_file);
    mdds::NodeDdsConfig dds_cfg = mdds::load_node_dds_config(pad_file);
    overrides.apply(dds_cfg);
    const std::string partition = dds_cfg.partition();

    tracker::Cct cct(params, calibration);
    std::mutex cct_mutex;  // the event and radar callbacks run on different DDS threads
    std::atomic<std::uint64_t> measurements{0};

    // Publishes small samples only: a small shared-memory segment (Fast DDS keeps all of it
    // resident).
    auto participant_config = dds_cfg.participant("tracker");
    participant_config.shm_segment_bytes = mdds::kSmallShmSegmentBytes;
    mdds::Participant participant(participant_config);
    auto measurement_writer = participant.make_writer<msg::DroneMeasurementPubSubType>(
        mdds::topics::kDroneMeasurement, mdds::profiles::kEstimate, partition);
    auto tracks_writer = participant.make_writer<msg::ObjectTrackArrayPubSubType>(
        mdds::topics::kObjectTracks, mdds::profiles::kEstimate, partition);
    std::uint64_t measurement_seq = 0, tracks_seq = 0;
    msg::DroneMeasurement out;
    msg::ObjectTrackArray tracks_out;

    auto publish = [&](const tracker::DroneMeasurement& m, const msg::Header& trigger,
                       std::int64_t t_in) {
      tracker::to_msg(m, out);
      out.header() = trigger;  // carries the driver's stage stamps
      out.header().frame_id("E");
      out.header().stamp_ns(m.event_stamp_ns);
      out.header().seq(measurement_seq++);
      out.header().t_tracker_in_ns(t_in);
      out.header().t_tracker_out_ns(stats::monotonic_ns());
      measurement_writer.publish(out);
      measurements.fetch_add(1);
    };

    std::vector<event_driver::Event> events;
    // Scans wait here for the slices of their time (caller holds cct_mutex); see scan_reorder.hpp.
    struct HeldScan {
      std::int64_t stamp_ns;
      std::vector<radar_driver::RadarPoint> points;
      msg::Header header;
      std::int64_t t_in;
    };
    tracker::ScanReorderBuffer<HeldScan> held_scans(
        static_cast<std::int64_t>(params.input.radar_hold_ms * 1e6));
    std::optional<std::int64_t> last_slice_end_ns;
    std::optional<std::int64_t> last_packet_arrival_ns;  // host time
    std::optional<std::int64_t> first_scan_arrival_ns;   // host time, before any packet
    const auto event_timeout_ns = static_cast<std::int64_t>(params.input.event_timeout_ms * 1e6);
    const auto radar_hold_ns = static_cast<std::int64_t>(params.input.radar_hold_ms * 1e6);
    auto events_stalled = [&](std::int64_t now_ns) {
      return last_packet_arrival_ns && now_ns - *last_packet_arrival_ns >= event_timeout_ns;
    };
    auto take_scan = [&](HeldScan&& h) {
      // A measurement from radar alone comes only while the events are silent.
      const auto m = cct.feed_radar(h.stamp_ns, h.points);
      if (m) publish(*m, h.header, h.t_in);
    };
    auto events_reader = participant.make_reader<msg::EventPacketPubSubType>(
        mdds::topics::kEvents, mdds::profiles::kSensorStreamLarge, partition,
        [&](const msg::EventPacket& packet, const mdds::SampleMeta&) {
          const std::int64_t t_in = stats::monotonic_ns();
          std::lock_guard lock(cct_mutex);
          held_scans.release(packet.slice_end_ns(), false, t_in, take_scan);
          last_slice_end_ns = packet.slice_end_ns();
          last_packet_arrival_ns = t_in;
          tracker::from_msg(packet, events);
          const auto m = cct.feed_events(events, packet.slice_end_ns());
          if (m) publish(*m, packet.header(), t_in);
          tracker::to_msg(cct.tracks(), tracks_out);
          tracks_out.header() = packet.header();
          tracks_out.header().seq(tracks_seq++);
          tracks_out.header().t_tracker_in_ns(t_in);
          tracks_out.header().t_tracker_out_ns(stats::monotonic_ns());
          tracks_writer.publish(tracks_out);
        });
    auto radar_reader = participant.make_reader<msg::RadarScanPubSubType>(
        mdds::topics::kRadar, mdds::profiles::kSensorStream, partition,
        [&](const msg::RadarScan& scan, const mdds::SampleMeta&) {
          const std::int64_t t_in = stats::monotonic_ns();
          std::lock_guard lock(cct_mutex);
          HeldScan h{scan.header().stamp_ns(), {}, scan.header(), t_in};
          tracker::from_msg(scan, h.points);
          held_scans.push(h.stamp_ns, t_in, std::move(h));
          // Before the first packet the camera may not exist at all, or its path may be far
          // behind the radar's (up to 1.6 s measured): CCT tracks on radar, as if stalled, once
          // the whole hold has passed since the first scan. Earlier, a radar-acquired drone's
          // measurements would run ahead of the slices still to come.
          if (!last_packet_arrival_ns && !first_scan_arrival_ns) first_scan_arrival_ns = t_in;
          const bool stalled = last_packet_arrival_ns
                                   ? events_stalled(t_in)
                                   : t_in - *first_scan_arrival_ns >= radar_hold_ns;
          held_scans.release(last_slice_end_ns, stalled, t_in, take_scan);
        });

    mdds::HealthPublisher health(participant,
                                 {.service = "tracker", .pad_id = dds_cfg.pad_id,
                                  .instance = "tracker",
         .on_handshake_stalled = mdds::restart_on_stalled_handshake(shutdown)},
                                 partition);
    health.add_input(events_reader);
    health.add_input(radar_reader);
    health.add_output(measurement_writer);
    health.add_output(tracks_writer);
    health.add_counter("measurements", [&] { return measurements.load(); });
    // Scans that waited the whole radar_hold_ms: the events were silent or far behind.
    health.add_counter("radar_scans_hold_expired", [&] {
      std::lock_guard lock(cct_mutex);
      return held_scans.released_by_timeout();
    });
    // Bad input the core skipped, per kind (tracking goes on with what is left).
    auto core_counter = [&](std::uint64_t tracker::Counters::*field) {
      return [&cct, &cct_mutex, field] {
        std::lock_guard lock(cct_mutex);
        return cct.counters().*field;
      };
    };
    health.add_counter("events_out_of_range", core_counter(&tracker::Counters::events_out_of_range));
    health.add_counter("events_time_backwards",
                       core_counter(&tracker::Counters::events_time_backwards));
    health.add_counter("events_after_slice", core_counter(&tracker::Counters::events_after_slice));
    health.add_counter("slices_time_backwards",
                       core_counter(&tracker::Counters::slices_time_backwards));
    health.add_counter("radar_scans_time_backwards",
                       core_counter(&tracker::Counters::radar_scans_time_backwards));
    health.add_counter("radar_points_non_finite",
                       core_counter(&tracker::Counters::radar_points_non_finite));
    health.add_counter("radar_points_out_of_range",
                       core_counter(&tracker::Counters::radar_points_out_of_range));
    health.add_counter("radar_points_inconsistent",
                       core_counter(&tracker::Counters::radar_points_inconsistent));
    health.add_counter("clock_resets", core_counter(&tracker::Counters::clock_resets));
    health.add_counter("slices_without_radar",
                       core_counter(&tracker::Counters::slices_without_radar));
    health.add_counter("radar_only_measurements",
                       core_counter(&tracker::Counters::radar_only_measurements));
    health.add_counter("track_switches", core_counter(&tracker::Counters::track_switches));
    health.start();
    health.set_status(msg::HEALTH_OK, "tracking");
    spdlog::info("tracker: pad {} running", dds_cfg.pad_id);

    shutdown.wait();
    {
      // Scans still waiting for their slices go to CCT before the end (none is dropped).
      std::lock_guard lock(cct_mutex);
      held_scans.release(std::nullopt, true, std::numeric_limits<std::int64_t>::max(), take_scan);
    }
    health.stop();
    std::printf("tracker: %llu event packets and %llu radar scans in, %llu measurements out\n",
                static_cast<unsigned long long>(events_reader.counters().received),
                static_cast<unsigned long long>(radar_reader.counters().received),
                static_cast<unsigned long long>(measurements.load()));
    {
      std::lock_guard lock(cct_mutex);
      const tracker::Counters& c = cct.counters();
      std::printf(
          "tracker: skipped %llu events out of range, %llu back in time, %llu after their slice; "
          "%llu slices and %llu scans back in time; %llu radar points non-finite, %llu out of "
          "range, %llu inconsistent; %llu clock resets\n",
          static_cast<unsigned long long>(c.events_out_of_range),
          static_cast<unsigned long long>(c.events_time_backwards),
          static_cast<unsigned long long>(c.events_after_slice),
          static_cast<unsigned long long>(c.slices_time_backwards),
          static_cast<unsigned long long>(c.radar_scans_time_backwards),
          static_cast<unsigned long long>(c.radar_points_non_finite),
          static_cast<unsigned long long>(c.radar_points_out_of_range),
          static_cast<unsigned long long>(c.radar_points_inconsistent),
          static_cast<unsigned long long>(c.clock_resets));
    }
    return shutdown.restart_requested() ? app::ExitCode::kRestart : app::ExitCode::kOk;
  });
}
