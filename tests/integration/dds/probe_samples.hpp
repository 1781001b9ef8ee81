#pragma once
// Deterministic samples of every topic type, shared by mmeloc-dds-probe (which publishes them) and
// the tests (which rebuild the expected sample from the received header's pad id and seq and
// compare all fields). Every field is set to a value that depends on the sample index.

#include <mmeloc/msg/DroneLocationPubSubTypes.h>
#include <mmeloc/msg/DroneMeasurementPubSubTypes.h>
#include <mmeloc/msg/EventPacketPubSubTypes.h>
#include <mmeloc/msg/GroundTruthPubSubTypes.h>
#include <mmeloc/msg/ImuSamplePubSubTypes.h>
#include <mmeloc/msg/ObjectTrackPubSubTypes.h>
#include <mmeloc/msg/RadarScanPubSubTypes.h>
#include <mmeloc/msg/ServiceHealthPubSubTypes.h>

#include <cstdint>
#include <mmeloc/dds/profiles.hpp>
#include <mmeloc/dds/topics.hpp>
#include <mmeloc/msg/event_packing.hpp>
#include <string>
#include <string_view>

namespace mmeloc::dds::probe {

/// Events in the large test packets: 1 ms at 50 M ev/s, and ~1 MB.
inline constexpr std::uint32_t kEventsPerMillisecondAt50M = 50'000;
inline constexpr std::uint32_t kEventsPerMegabyte = 125'000;

inline double value(std::uint64_t k, double scale, double offset) {
  return static_cast<double>(k % 1000) * scale + offset;
}
inline float valuef(std::uint64_t k, float scale, float offset) {
  return static_cast<float>(k % 1000) * scale + offset;
}

inline msg::Header make_header(std::string_view pad, std::string_view frame, std::uint64_t k) {
  msg::Header h;
  h.pad_id(std::string(pad));
  h.frame_id(std::string(frame));
  const auto base = static_cast<std::int64_t>(1'700'000'000'000'000'000LL + k * 1'000'000);
  h.stamp_ns(base);
  h.seq(k);
  h.t_source_complete_ns(base + 1);
  h.t_driver_out_ns(base + 2);
  h.t_tracker_in_ns(base + 3);
  h.t_tracker_out_ns(base + 4);
  h.t_optimizer_in_ns(base + 5);
  h.t_optimizer_out_ns(base + 6);
  return h;
}

/// An EventPacket of `n` events whose content depends on k.
inline msg::EventPacket make_event_packet(std::string_view pad, std::uint64_t k, std::uint32_t n) {
  msg::EventPacket p;
  p.header(make_header(pad, "E", k));
  p.width(1280);
  p.height(720);
  p.slice_begin_ns(p.header().stamp_ns() - 1'000'000);
  p.slice_end_ns(p.header().stamp_ns());
  p.event_count(n);
  p.decode_errors_total(k + 1);
  p.out_of_range_total(k + 2);
  p.overflow_events_total(k + 3);
  p.overflow_slices_total(k + 4);
  auto& events = p.events();
  events.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint64_t j = i + k * 7919;
    events[i] = msg::pack_event(static_cast<std::uint32_t>(j % 1280),
                                static_cast<std::uint32_t>((j / 1280) % 720), ((j ^ k) & 1U) != 0,
                                static_cast<std::uint64_t>(i) * 20);
  }
  return p;
}

/// Small packets on the all-types topic; the size varies with k.
inline msg::EventPacket make_small_event_packet(std::string_view pad, std::uint64_t k) {
  return make_event_packet(pad, k, 1000 + static_cast<std::uint32_t>(k % 7) * 13);
}

/// Alternately 1 ms at 50 M ev/s (400 kB) and ~1 MB.
inline msg::EventPacket make_large_event_packet(std::string_view pad, std::uint64_t k) {
  return make_event_packet(pad, k, k % 2 == 0 ? kEventsPerMillisecondAt50M : kEventsPerMegabyte);
}

inline msg::RadarScan make_radar_scan(std::string_view pad, std::uint64_t k) {
  msg::RadarScan s;
  s.header(make_header(pad, "R", k));
  s.frame_number(static_cast<std::uint32_t>(k * 3 + 1));
  auto& info = s.info();
  info.range_resolution(0.044F);
  info.max_range(valuef(k, 0.01F, 20.0F));
  info.doppler_resolution(0.13F);
  info.max_doppler(8.2F);
  info.num_tx(3);
  info.num_rx(4);
  info.chirps_per_frame(static_cast<std::uint16_t>(96 + k % 3));
  info.samples_per_chirp(256);
  info.frame_period_ns(5'000'000);
  const std::uint64_t n = 3 + k % 5;
  for (std::uint64_t i = 0; i < n; ++i) {
    msg::RadarPoint pt;
    pt.x(valuef(k + i, 0.1F, -1.0F));
    pt.y(valuef(k + i, 0.2F, 2.0F));
    pt.z(valuef(k + i, 0.3F, 0.5F));
    pt.range(valuef(k + i, 0.4F, 3.0F));
    pt.doppler(valuef(k + i, -0.05F, 1.5F));
    pt.snr(valuef(k + i, 0.5F, 12.0F));
    pt.noise(valuef(k + i, 0.25F, 60.0F));
    s.points().push_back(pt);
  }
  s.parse_errors_total(k + 11);
  s.frames_dropped_total(k + 12);
  return s;
}

inline msg::ImuSample make_imu_sample(std::string_view pad, std::uint64_t k) {
  msg::ImuSample s;
  s.header(make_header(pad, "D", k));
  s.angular_velocity({value(k, 0.01, 0.1), value(k, -0.02, 0.2), value(k, 0.03, -0.3)});
  s.linear_acceleration({value(k, 0.1, 0.0), value(k, 0.2, 0.1), value(k, -0.1, 9.81)});
  s.orientation_valid(k % 2 == 0);
  s.orientation({1.0, value(k, 1e-3, 0.0), value(k, 2e-3, 0.0), value(k, 3e-3, 0.0)});
  return s;
}

inline msg::DroneMeasurement make_drone_measurement(std::string_view pad, std::uint64_t k) {
  msg::DroneMeasurement m;
  m.header(make_header(pad, "E", k));
  m.track_id(static_cast<std::uint32_t>(k % 17 + 1));
  m.box_cx(valuef(k, 0.5F, 640.0F));
  m.box_cy(valuef(k, -0.25F, 360.0F));
  m.box_width(valuef(k, 0.01F, 42.0F));
  m.box_height(valuef(k, 0.01F, 30.0F));
  m.event_stamp_ns(m.header().stamp_ns());
  m.radar_distance(value(k, 0.01, 12.5));
  m.radar_direction({0.0, value(k, 1e-4, 0.6), 0.8});
  m.radar_translation_E({0.05, -0.02, value(k, 1e-3, 0.01)});
  m.radar_stamp_ns(m.header().stamp_ns() - 2'000'000);
  m.radar_point_count(static_cast<std::uint32_t>(k % 9));
  m.association_score(valuef(k, 1e-4F, 0.9F));
  m.micro_motion_score(valuef(k, 1e-4F, 0.7F));
  m.symmetry_score(valuef(k, 1e-4F, 0.6F));
  m.confidence(valuef(k, 1e-4F, 0.8F));
  m.flags(k % 2 == 0 ? (msg::MEASUREMENT_EVENT_VALID | msg::MEASUREMENT_RADAR_VALID)
                     : (msg::MEASUREMENT_EVENT_VALID | msg::MEASUREMENT_RADAR_STALE));
  return m;
}

inline msg::ObjectTrackArray make_object_track_array(std::string_view pad, std::uint64_t k) {
  msg::ObjectTrackArray a;
  a.header(make_header(pad, "E", k));
  const std::uint64_t n = k % 4;
  for (std::uint64_t i = 0; i < n; ++i) {
    msg::ObjectTrack t;
    t.id(static_cast<std::uint32_t>(k * 10 + i));
    t.box_cx(valuef(k + i, 1.0F, 100.0F));
    t.box_cy(valuef(k + i, 0.5F, 200.0F));
    t.box_width(valuef(k + i, 0.1F, 20.0F));
    t.box_height(valuef(k + i, 0.1F, 25.0F));
    t.velocity_x(valuef(k + i, -0.3F, 5.0F));
    t.velocity_y(valuef(k + i, 0.3F, -5.0F));
    t.age_ns(static_cast<std::int64_t>(k * 1'000'000 + i));
    t.hits(static_cast<std::uint32_t>(k + i));
    t.misses(static_cast<std::uint32_t>(i));
    t.state(static_cast<msg::TrackState>((k + i) % 4));
    t.is_drone(i == 0);
    t.is_landing(k % 3 == 0);
    t.drone_score(valuef(k + i, 1e-4F, 0.5F));
    t.micro_motion_score(valuef(k + i, 1e-4F, 0.4F));
    t.symmetry_score(valuef(k + i, 1e-4F, 0.3F));
    t.association_score(valuef(k + i, 1e-4F, 0.2F));
    a.tracks().push_back(t);
  }
  return a;
}

inline msg::DroneLocation make_drone_location(std::string_view pad, std::uint64_t k) {
  msg::DroneLocation l;
  l.header(make_header(pad, "W", k));
  l.track_id(static_cast<std::uint32_t>(k % 17 + 1));
  l.t_ED({value(k, 0.01, 0.3), value(k, 0.01, -0.2), value(k, 0.01, 12.0)});
  l.p_W({value(k, 0.02, 1.0), value(k, 0.02, 2.0), value(k, -0.02, 12.0)});
  l.v_W({value(k, 1e-3, 0.1), value(k, 1e-3, 0.2), value(k, 1e-3, -0.5)});
  std::array<double, 9> cov{};
  for (std::size_t i = 0; i < cov.size(); ++i) {
    cov[i] = (i % 4 == 0) ? value(k, 1e-5, 0.01) : value(k + i, 1e-6, 0.0);
  }
  l.covariance_W(cov);
  l.status(static_cast<msg::LocationStatus>(k % 6));
  l.window_size(static_cast<std::uint32_t>(10 + k % 20));
  l.solve_time_us(static_cast<std::uint32_t>(300 + k % 100));
  return l;
}

inline msg::GroundTruth make_ground_truth(std::string_view pad, std::uint64_t k) {
  msg::GroundTruth g;
  g.header(make_header(pad, "W", k));
  g.object_id(7);
  g.p_W({value(k, 0.02, 1.0), value(k, 0.02, 2.0), value(k, -0.02, 12.0)});
  g.v_W({value(k, 1e-3, 0.1), value(k, 1e-3, 0.2), value(k, 1e-3, -0.5)});
  g.q_WD({0.9238795325112867, 0.0, 0.0, 0.3826834323650898});
  g.angular_velocity_D({value(k, 1e-3, 0.0), 0.0, value(k, -1e-3, 0.1)});
  for (std::uint64_t i = 0; i < 4; ++i) {
    g.rotor_phase().push_back(value(k + i, 0.001, 0.5 * static_cast<double>(i)));
  }
  return g;
}

inline msg::ServiceHealth make_service_health(std::string_view pad, std::uint64_t k) {
  msg::ServiceHealth h;
  h.header(make_header(pad, "", k));
  h.service("probe");
  h.instance(std::string(pad) + "/probe");
  msg::TopicRate in;
  in.topic("mmeloc/events");
  in.rate_hz(value(k, 0.1, 999.0));
  in.count(k * 1000);
  in.drops(k);
  h.inputs().push_back(in);
  msg::TopicRate out = in;
  out.topic("mmeloc/drone_measurement");
  out.rate_hz(value(k, 0.1, 100.0));
  h.outputs().push_back(out);
  h.queue_depth(static_cast<std::uint32_t>(k % 5));
  h.cpu_cores(valuef(k, 1e-3F, 0.35F));
  h.rss_bytes(100'000'000 + k);
  h.peak_rss_bytes(120'000'000 + k);
  h.uptime_ns(static_cast<std::int64_t>(k * 1'000'000'000));
  h.level(static_cast<msg::HealthLevel>(k % 5));
  h.message("probe sample " + std::to_string(k));
  h.errors_total(k / 2);
  h.skips_total(k / 3);
  msg::NamedCounter c;
  c.name("skipped_slices");
  c.value(k * 2);
  h.counters().push_back(c);
  return h;
}

/// Topic, QoS profile and sample maker of each message type, as in docs/topics.md.
template <class PubSubType>
struct TopicCase;

#define MMELOC_PROBE_TOPIC_CASE(PUBSUB, TOPIC, PROFILE, MAKE)                                     \
  template <>                                                                                     \
  struct TopicCase<msg::PUBSUB> {                                                                 \
    static constexpr std::string_view kTopic = topics::TOPIC;                                     \
    static constexpr std::string_view kProfile = profiles::PROFILE;                               \
    static msg::PUBSUB::type make(std::string_view pad, std::uint64_t k) { return MAKE(pad, k); } \
  }

MMELOC_PROBE_TOPIC_CASE(EventPacketPubSubType, kEvents, kSensorStreamLarge,
                        make_small_event_packet);
MMELOC_PROBE_TOPIC_CASE(RadarScanPubSubType, kRadar, kSensorStream, make_radar_scan);
MMELOC_PROBE_TOPIC_CASE(ImuSamplePubSubType, kImu, kSensorStream, make_imu_sample);
MMELOC_PROBE_TOPIC_CASE(DroneMeasurementPubSubType, kDroneMeasurement, kEstimate,
                        make_drone_measurement);
MMELOC_PROBE_TOPIC_CASE(ObjectTrackArrayPubSubType, kObjectTracks, kEstimate,
                        make_object_track_array);
MMELOC_PROBE_TOPIC_CASE(DroneLocationPubSubType, kDroneLocation, kEstimate, make_drone_location);
MMELOC_PROBE_TOPIC_CASE(GroundTruthPubSubType, kGroundTruth, kEstimate, make_ground_truth);
MMELOC_PROBE_TOPIC_CASE(ServiceHealthPubSubType, kHealth, kHealth, make_service_health);

#undef MMELOC_PROBE_TOPIC_CASE

/// Topic name of the test's own copy of a topic: "<prefix>/<topic>".
inline std::string prefixed(std::string_view prefix, std::string_view topic) {
  return std::string(prefix) + "/" + std::string(topic);
}

/// Topic of the large-packet test.
inline constexpr std::string_view kLargeEventsTopic = "mmeloc/events_large";

}  // namespace mmeloc::dds::probe
