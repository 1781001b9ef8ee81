// mmeloc-test-tracker-feed: test helper for system.tracker_over_dds. Simulates a span of a
// scenario with the event camera and radar simulators (the drivers' own, through
// mmeloc::tracker_eval::simulate_inputs: 1 ms slices, 200 Hz scans, the drivers' stamps),
// publishes it as EventPackets and RadarScans in arrival order at the sensors' pace, and
// subscribes to the tracker's DroneMeasurement and ObjectTrackArray. Exits 0 only when
//  - at least --min-fraction of the slices gave a DroneMeasurement, all with one track id;
//  - the median |box centre - true image centre at the measurement's stamp| is at most
//    --tolerance-px and every measurement holds a valid event box or radar observation;
//  - ObjectTrackArrays came for at least --min-fraction of the slices and the landing track in
//    them sits on the drone (its box contains the true centre) in at least --min-fraction.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>
#include <variant>
#include <vector>

#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/partition.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/msg/DroneMeasurementPubSubTypes.h"
#include "mmeloc/msg/EventPacketPubSubTypes.h"
#include "mmeloc/msg/ObjectTrackPubSubTypes.h"
#include "mmeloc/msg/RadarScanPubSubTypes.h"
#include "mmeloc/msg/event_packing.hpp"
#include "mmeloc/tracker_eval/evaluation.hpp"

namespace mdds = mmeloc::dds;  // Fast DDS declares a global namespace `dds`
namespace msg = mmeloc::msg;
namespace te = mmeloc::tracker_eval;

namespace {

struct Slice {
  std::int64_t begin_us, end_us;
  std::vector<std::uint64_t> words;
};
struct Scan {
  std::int64_t stamp_ns;
  std::vector<mmeloc::radar_driver::RadarPoint> points;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Feed the tracker simulated sensor streams over DDS and check its output"};
  std::string pad = "T5", profile{mdds::profiles::kParticipantLocal};
  std::string scenario = "config/scenarios/indoor_default.yaml";
  int domain = 0;
  double seconds = 1.0, wait_s = 10.0, settle_s = 1.0, tolerance_px = 3.0, min_fraction = 0.8;
  double radar_lead_ms = 0.0, min_radar_fraction = 0.0;
  cli.add_option("--pad", pad, "pad id");
  cli.add_option("--domain", domain, "DDS domain id");
  cli.add_option("--participant-profile", profile, "participant profile");
  cli.add_option("--scenario", scenario, "scenario YAML");
  cli.add_option("--seconds", seconds, "[s] simulated span (from the first in-view window)");
  cli.add_option("--tolerance-px", tolerance_px, "[px] largest median box-centre error");
  cli.add_option("--min-fraction", min_fraction, "smallest share of slices with output");
  cli.add_option("--wait", wait_s, "[s] to wait for the tracker to match");
  cli.add_option("--radar-lead-ms", radar_lead_ms,
                 "[ms] publish each scan this long before the slices of its time (a camera "
                 "path behind the radar's, as over DDS on a loaded pad computer)");
  cli.add_option("--min-radar-fraction", min_radar_fraction,
                 "smallest share of measurements with a current radar observation; with it, no "
                 "measurement may be radar-only while the slices flow");
  cli.add_option("--settle", settle_s, "[s] pause after matching (discovery of the far side)");
  CLI11_PARSE(cli, argc, argv);
  try {
    te::EvalOptions o;
    o.scenario_file = scenario;
    o.seconds = seconds;
    o.start_s = te::find_in_view_window(o, seconds, 100.0, 0.0, 20.0);
    if (o.start_s < 0) {
      std::fprintf(stderr, "tracker-feed: the drone never stays in view for %.1f s\n", seconds);
      return 1;
    }
    // Simulated first (the simulators are slower than real time on this machine), published
    // at the sensors' pace afterwards.
    std::vector<std::variant<Slice, Scan>> items;
    te::simulate_inputs(
        o,
        [&](std::int64_t b, std::int64_t e, std::span<const mmeloc::event_driver::Event> ev) {
          Slice s{b, e, {}};
          s.words.reserve(ev.size());
          for (const auto& x : ev) {
            const std::int64_t dt_ns = std::max<std::int64_t>(0, (x.t_us - b) * 1000);
            s.words.push_back(msg::pack_event(x.x, x.y, x.p != 0, static_cast<std::uint64_t>(dt_ns)));
          }
          items.emplace_back(std::move(s));
        },
        [&](std::int64_t stamp, std::span<const mmeloc::radar_driver::RadarPoint> pts) {
          items.emplace_back(Scan{stamp, {pts.begin(), pts.end()}});
        });
    const te::DroneTruth truth(o);
    // With a lead, each scan moves ahead of the slices: every item is published at its due
    // sensor time (a slice at its end, a scan at its stamp minus the lead), paced from the first.
    auto due_us = [&](const std::variant<Slice, Scan>& item) -> double {
      if (const auto* sl = std::get_if<Slice>(&item)) return static_cast<double>(sl->end_us);
      return static_cast<double>(std::get<Scan>(item).stamp_ns) * 1e-3 - radar_lead_ms * 1e3;
    };
    if (radar_lead_ms > 0) {
      std::stable_sort(items.begin(), items.end(),
                       [&](const auto& a, const auto& b) { return due_us(a) < due_us(b); });
    }

    const std::string partition = mdds::pad_partition(pad);
    mdds::Participant participant(
        {.profile = profile,
         .domain_id = domain,
         .name = pad + "/test-tracker-feed",
         .security = std::nullopt});
    auto events_writer = participant.make_writer<msg::EventPacketPubSubType>(
        mdds::topics::kEvents, mdds::profiles::kSensorStreamLarge, partition);
    auto radar_writer = participant.make_writer<msg::RadarScanPubSubType>(
        mdds::topics::kRadar, mdds::profiles::kSensorStream, partition);
    std::mutex mutex;
    std::vector<msg::DroneMeasurement> measurements;
    std::uint64_t track_arrays = 0, landing_on_drone = 0, landing_seen = 0;
    auto m_reader = participant.make_reader<msg::DroneMeasurementPubSubType>(
        mdds::topics::kDroneMeasurement, mdds::profiles::kEstimate, partition,
        [&](const msg::DroneMeasurement& m, const mdds::SampleMeta&) {
          std::lock_guard lock(mutex);
          measurements.push_back(m);
        });
    auto t_reader = participant.make_reader<msg::ObjectTrackArrayPubSubType>(
        mdds::topics::kObjectTracks, mdds::profiles::kEstimate, partition,
        [&](const msg::ObjectTrackArray& a, const mdds::SampleMeta&) {
          const auto c = truth.image_centre(a.header().stamp_ns());
          std::lock_guard lock(mutex);
          ++track_arrays;
          for (const auto& t : a.tracks()) {
            if (!t.is_landing()) continue;
            ++landing_seen;
            if (c && std::abs(c->x() - t.box_cx()) <= 0.5 * t.box_width() &&
                std::abs(c->y() - t.box_cy()) <= 0.5 * t.box_height()) {
              ++landing_on_drone;
            }
          }
        });
    const auto wait =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(wait_s));
    if (!events_writer.wait_for_matched(1, wait) || !radar_writer.wait_for_matched(1, wait) ||
        !m_reader.wait_for_matched(1, wait) || !t_reader.wait_for_matched(1, wait)) {
      std::fprintf(stderr, "tracker-feed: tracker not matched after %.0f s\n", wait_s);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(settle_s));

    msg::EventPacket packet;
    msg::RadarScan scan;
    std::uint64_t event_seq = 0, radar_seq = 0, slices = 0;
    auto next = std::chrono::steady_clock::now();
    const auto start = next;
    const double first_due_us = items.empty() ? 0.0 : due_us(items.front());
    for (const auto& item : items) {
      if (radar_lead_ms > 0) {
        std::this_thread::sleep_until(
            start + std::chrono::microseconds(std::llround(due_us(item) - first_due_us)));
      }
      if (const auto* s = std::get_if<Slice>(&item)) {
        next += std::chrono::microseconds(s->end_us - s->begin_us);
        if (radar_lead_ms <= 0) std::this_thread::sleep_until(next);
        packet.header().pad_id(pad);
        packet.header().frame_id("E");
        packet.header().stamp_ns(s->end_us * 1000);
        packet.header().seq(event_seq++);
        packet.width(1280);
        packet.height(720);
        packet.slice_begin_ns(s->begin_us * 1000);
        packet.slice_end_ns(s->end_us * 1000);
        packet.events() = s->words;
        packet.event_count(static_cast<std::uint32_t>(s->words.size()));
        events_writer.publish(packet);
        ++slices;
      } else {
        const auto& r = std::get<Scan>(item);
        scan.header().pad_id(pad);
        scan.header().frame_id("R");
        scan.header().stamp_ns(r.stamp_ns);
        scan.header().seq(radar_seq++);
        scan.points().resize(r.points.size());
        for (std::size_t i = 0; i < r.points.size(); ++i) {
          const auto& p = r.points[i];
          auto& q = scan.points()[i];
          q.x(p.x);
          q.y(p.y);
          q.z(p.z);
          q.range(p.range);
          q.doppler(p.doppler);
          q.snr(p.snr_db);
          q.noise(p.noise_db);
        }
        radar_writer.publish(scan);
      }
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));  // the last outputs in flight

    std::lock_guard lock(mutex);
    std::vector<double> errors;
    std::vector<std::uint32_t> ids;
    std::uint64_t invalid = 0, radar_current = 0, radar_only = 0;
    for (const auto& m : measurements) {
      if ((m.flags() & msg::MEASUREMENT_RADAR_VALID) && !(m.flags() & msg::MEASUREMENT_RADAR_STALE)) {
        ++radar_current;
      }
      if (m.flags() & msg::MEASUREMENT_RADAR_ONLY) ++radar_only;
      if (std::find(ids.begin(), ids.end(), m.track_id()) == ids.end()) ids.push_back(m.track_id());
      if ((m.flags() & (msg::MEASUREMENT_EVENT_VALID | msg::MEASUREMENT_RADAR_VALID)) == 0) ++invalid;
      if (!(m.flags() & msg::MEASUREMENT_EVENT_VALID)) continue;
      const auto c = truth.image_centre(m.event_stamp_ns());
      if (c) errors.push_back(std::hypot(m.box_cx() - c->x(), m.box_cy() - c->y()));
    }
    const te::Distribution d = te::distribution(errors);
    const double n = static_cast<double>(slices);
    std::printf(
        "tracker-feed: %s from %.2f s: %llu slices published, %zu measurements (%zu track ids), "
        "box error median %.2f px p90 %.2f px; %llu track arrays, landing track on the drone in "
        "%llu of %llu; %llu with a current radar observation, %llu radar-only\n",
        scenario.c_str(), o.start_s, static_cast<unsigned long long>(slices), measurements.size(),
        ids.size(), d.median, d.p90, static_cast<unsigned long long>(track_arrays),
        static_cast<unsigned long long>(landing_on_drone),
        static_cast<unsigned long long>(landing_seen),
        static_cast<unsigned long long>(radar_current), static_cast<unsigned long long>(radar_only));
    bool ok = true;
    auto check = [&](bool c, const char* what) {
      if (!c) std::fprintf(stderr, "tracker-feed: FAILED: %s\n", what);
      ok = ok && c;
    };
    check(static_cast<double>(measurements.size()) >= min_fraction * n, "measurements per slice");
    check(ids.size() == 1, "one landing track id");
    check(invalid == 0, "every measurement holds an event box or a radar observation");
    check(d.n > 0 && d.median <= tolerance_px, "median box-centre error");
    check(static_cast<double>(track_arrays) >= min_fraction * n, "track arrays per slice");
    check(landing_seen > 0 &&
              static_cast<double>(landing_on_drone) >= min_fraction * static_cast<double>(landing_seen),
          "landing track on the drone");
    if (min_radar_fraction > 0) {
      check(static_cast<double>(radar_current) >=
                min_radar_fraction * static_cast<double>(measurements.size()),
            "measurements with a current radar observation");
      check(radar_only == 0, "no radar-only measurement while the slices flow");
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tracker-feed: %s\n", e.what());
    return 2;
  }
}
