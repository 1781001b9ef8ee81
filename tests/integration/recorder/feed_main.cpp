// mmeloc-test-recorder-feed: publishes a synthetic pad on DDS at chosen rates (events, radar, IMU,
// measurements, object tracks, locations, ground truth, health), with contents derived from the
// sample index, for the recorder's tests and benchmark. Waits until every writer has a subscriber,
// publishes for --duration seconds on a 1 ms tick, waits for the reliable subscribers'
// acknowledgements and prints "feed: <topic> <count>" per topic.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "mmeloc/app/main.hpp"
#include "mmeloc/dds/health_publisher.hpp"
#include "mmeloc/dds/partition.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/msg/DroneLocationPubSubTypes.h"
#include "mmeloc/msg/DroneMeasurementPubSubTypes.h"
#include "mmeloc/msg/EventPacketPubSubTypes.h"
#include "mmeloc/msg/GroundTruthPubSubTypes.h"
#include "mmeloc/msg/ImuSamplePubSubTypes.h"
#include "mmeloc/msg/ObjectTrackPubSubTypes.h"
#include "mmeloc/msg/RadarScanPubSubTypes.h"
#include "mmeloc/msg/event_packing.hpp"

namespace mdds = mmeloc::dds;
namespace msg = mmeloc::msg;
using mmeloc::app::ExitCode;

namespace {

void fill_header(msg::Header& h, const std::string& pad, const char* frame, std::uint64_t i,
                 std::int64_t period_ns) {
  h.pad_id() = pad.c_str();
  h.frame_id() = frame;
  h.seq(i);
  h.stamp_ns(static_cast<std::int64_t>(i) * period_ns + 1'000'000'000);
  h.t_driver_out_ns(static_cast<std::int64_t>(i) + 7);
}

struct Stream {
  std::string topic;
  double rate_hz;
  std::function<bool(std::uint64_t)> publish;  // sample index -> published
  std::function<bool(std::chrono::nanoseconds)> wait_matched;
  std::function<void()> flush;  // reliable: wait for acknowledgements
  std::uint64_t count = 0;
};

template <class T>
Stream stream(std::string topic, double rate_hz, mdds::Writer<T>& w, std::function<void(T&, std::uint64_t)> make,
              bool reliable) {
  Stream s;
  s.topic = std::move(topic);
  s.rate_hz = rate_hz;
  auto sample = std::make_shared<T>();
  s.publish = [&w, sample, make](std::uint64_t i) {
    make(*sample, i);
    return w.publish(*sample);
  };
  s.wait_matched = [&w](std::chrono::nanoseconds t) { return w.wait_for_matched(1, t); };
  s.flush = [&w, reliable] {
    if (reliable) w.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  };
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  return mmeloc::app::run_main("mmeloc-test-recorder-feed", [&] {
    mdds::ShutdownSignal shutdown;
    CLI::App cli{"Synthetic pad publisher for the recorder tests"};
    int domain = 0;
    std::string pad = "A";
    std::string qos_file = mdds::shipped_qos_file().string();
    std::string profile{mdds::profiles::kParticipantLocal};
    double duration_s = 1.0, wait_s = 20.0, settle_s = 0.5;
    int events_per_packet = 100;
    double events_hz = 100, radar_hz = 50, imu_hz = 100, measurement_hz = 100, tracks_hz = 20,
           location_hz = 100, truth_hz = 50;
    bool health = false;
    std::string counts_file;
    std::vector<std::string> only;
    cli.add_option("--domain", domain)->check(CLI::Range(0, 232));
    cli.add_option("--pad", pad);
    cli.add_option("--qos-file", qos_file);
    cli.add_option("--participant-profile", profile);
    cli.add_option("--duration", duration_s)->check(CLI::Range(0.001, 3600.0));
    cli.add_option("--wait", wait_s, "seconds to wait for subscribers");
    cli.add_option("--settle", settle_s,
                   "seconds between matching and the first sample: a writer sees a reader before "
                   "the reader has seen the writer, and samples sent in between are not received");
    cli.add_option("--events-per-packet", events_per_packet)->check(CLI::Range(0, 1'000'000));
    cli.add_option("--events-hz", events_hz)->check(CLI::Range(0.0, 1000.0));
    cli.add_option("--radar-hz", radar_hz)->check(CLI::Range(0.0, 1000.0));
    cli.add_option("--imu-hz", imu_hz)->check(CLI::Range(0.0, 1000.0));
    cli.add_option("--measurement-hz", measurement_hz)->check(CLI::Range(0.0, 1000.0));
    cli.add_option("--tracks-hz", tracks_hz)->check(CLI::Range(0.0, 1000.0));
    cli.add_option("--location-hz", location_hz)->check(CLI::Range(0.0, 1000.0));
    cli.add_option("--truth-hz", truth_hz)->check(CLI::Range(0.0, 1000.0));
    cli.add_flag("--health", health, "also publish this process's ServiceHealth");
    cli.add_option("--only", only, "publish only these topics");
    cli.add_option("--counts-file", counts_file, "write '<topic> <count>' lines here at the end");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }
    const std::string partition = mdds::pad_partition(pad);
    mdds::Participant participant({.qos_file = qos_file, .profile = profile, .domain_id = domain,
                                   .name = pad + "/recorder-feed"});
    namespace topics = mdds::topics;
    namespace profiles = mdds::profiles;
    auto w_events = participant.make_writer<msg::EventPacketPubSubType>(topics::kEvents, profiles::kSensorStreamLarge, partition);
    auto w_radar = participant.make_writer<msg::RadarScanPubSubType>(topics::kRadar, profiles::kSensorStream, partition);
    auto w_imu = participant.make_writer<msg::ImuSamplePubSubType>(topics::kImu, profiles::kSensorStream, partition);
    auto w_meas = participant.make_writer<msg::DroneMeasurementPubSubType>(topics::kDroneMeasurement, profiles::kEstimate, partition);
    auto w_tracks = participant.make_writer<msg::ObjectTrackArrayPubSubType>(topics::kObjectTracks, profiles::kEstimate, partition);
    auto w_loc = participant.make_writer<msg::DroneLocationPubSubType>(topics::kDroneLocation, profiles::kEstimate, partition);
    auto w_truth = participant.make_writer<msg::GroundTruthPubSubType>(topics::kGroundTruth, profiles::kEstimate, partition);

    std::vector<Stream> streams;
    auto period = [](double hz) { return static_cast<std::int64_t>(1e9 / hz); };
    if (events_hz > 0)
      streams.push_back(stream<msg::EventPacket>(std::string(topics::kEvents), events_hz, w_events,
          [&, p = period(events_hz)](msg::EventPacket& m, std::uint64_t i) {
            fill_header(m.header(), pad, "E", i, p);
            m.width(1280);
            m.height(720);
            m.slice_begin_ns(m.header().stamp_ns() - p);
            m.slice_end_ns(m.header().stamp_ns());
            m.events().resize(static_cast<std::size_t>(events_per_packet));
            for (int e = 0; e < events_per_packet; ++e) {
              m.events()[e] = msg::pack_event(static_cast<std::uint32_t>((i + e) % 1280),
                                              static_cast<std::uint32_t>(e % 720), e % 2 == 0,
                                              static_cast<std::uint64_t>(e));
            }
            m.event_count(static_cast<std::uint32_t>(events_per_packet));
          }, false));
    if (radar_hz > 0)
      streams.push_back(stream<msg::RadarScan>(std::string(topics::kRadar), radar_hz, w_radar,
          [&, p = period(radar_hz)](msg::RadarScan& m, std::uint64_t i) {
            fill_header(m.header(), pad, "R", i, p);
            m.frame_number(static_cast<std::uint32_t>(i));
            m.points().resize(4);
            for (std::size_t k = 0; k < 4; ++k) m.points()[k].range(static_cast<float>(i % 100) * 0.1f + k);
          }, false));
    if (imu_hz > 0)
      streams.push_back(stream<msg::ImuSample>(std::string(topics::kImu), imu_hz, w_imu,
          [&, p = period(imu_hz)](msg::ImuSample& m, std::uint64_t i) {
            fill_header(m.header(), pad, "D", i, p);
            m.linear_acceleration({0.0, 0.0, 9.81 + 1e-3 * static_cast<double>(i % 10)});
          }, false));
    if (measurement_hz > 0)
      streams.push_back(stream<msg::DroneMeasurement>(std::string(topics::kDroneMeasurement), measurement_hz, w_meas,
          [&, p = period(measurement_hz)](msg::DroneMeasurement& m, std::uint64_t i) {
            fill_header(m.header(), pad, "E", i, p);
            m.track_id(1);
            m.box_cx(640.0f + static_cast<float>(i % 50));
            m.radar_distance(3.0 + 1e-3 * static_cast<double>(i));
          }, true));
    if (tracks_hz > 0)
      streams.push_back(stream<msg::ObjectTrackArray>(std::string(topics::kObjectTracks), tracks_hz, w_tracks,
          [&, p = period(tracks_hz)](msg::ObjectTrackArray& m, std::uint64_t i) {
            fill_header(m.header(), pad, "E", i, p);
            m.tracks().resize(2);
            m.tracks()[0].id(static_cast<std::uint32_t>(i));
          }, true));
    if (location_hz > 0)
      streams.push_back(stream<msg::DroneLocation>(std::string(topics::kDroneLocation), location_hz, w_loc,
          [&, p = period(location_hz)](msg::DroneLocation& m, std::uint64_t i) {
            fill_header(m.header(), pad, "W", i, p);
            m.track_id(1);
            const double t = static_cast<double>(i) * 1e-3;
            m.p_W({0.1 * t, -0.2 * t, 5.0 - t});
            m.status(msg::LOCATION_TRACKING);
          }, true));
    if (truth_hz > 0)
      streams.push_back(stream<msg::GroundTruth>(std::string(topics::kGroundTruth), truth_hz, w_truth,
          [&, p = period(truth_hz)](msg::GroundTruth& m, std::uint64_t i) {
            fill_header(m.header(), pad, "W", i, p);
            const double t = static_cast<double>(i) * 1e-3;
            m.p_W({0.1 * t, -0.2 * t, 5.0 - t});
            m.q_WD({1.0, 0.0, 0.0, 0.0});
          }, true));

    if (!only.empty()) {
      std::erase_if(streams, [&](const Stream& st) {
        return std::find(only.begin(), only.end(), st.topic) == only.end();
      });
    }

    std::unique_ptr<mdds::HealthPublisher> health_pub;
    if (health) {
      health_pub = std::make_unique<mdds::HealthPublisher>(
          participant, mdds::HealthConfig{.service = "recorder-feed", .pad_id = pad, .instance = "feed"},
          partition);
      health_pub->start();
    }

    const auto wait = std::chrono::nanoseconds(static_cast<std::int64_t>(wait_s * 1e9));
    for (auto& s : streams) {
      if (!s.wait_matched(wait)) {
        std::fprintf(stderr, "feed: no subscriber on %s after %.1f s\n", s.topic.c_str(), wait_s);
        return ExitCode::kRuntimeError;
      }
    }
    if (shutdown.wait_for(std::chrono::nanoseconds(static_cast<std::int64_t>(settle_s * 1e9)))) {
      return ExitCode::kOk;
    }
    // 1 ms ticks; a stream of rate r publishes sample i at tick floor(i * 1000 / r).
    const auto start = std::chrono::steady_clock::now();
    const auto ticks = static_cast<std::int64_t>(duration_s * 1000.0);
    for (std::int64_t tick = 0; tick < ticks; ++tick) {
      if (shutdown.wait_until(start + std::chrono::milliseconds(tick))) break;
      for (auto& s : streams) {
        while (static_cast<double>(s.count) * 1000.0 / s.rate_hz <= static_cast<double>(tick)) {
          if (!s.publish(s.count)) {
            std::fprintf(stderr, "feed: publish failed on %s\n", s.topic.c_str());
            return ExitCode::kRuntimeError;
          }
          ++s.count;
        }
      }
    }
    for (auto& s : streams) s.flush();
    if (health_pub) health_pub->stop();
    // Best-effort and asynchronous writers are never acknowledged: a moment for the last ones.
    shutdown.wait_for(std::chrono::milliseconds(300));
    for (const auto& s : streams) {
      std::printf("feed: %s %llu\n", s.topic.c_str(), static_cast<unsigned long long>(s.count));
    }
    std::fflush(stdout);
    if (!counts_file.empty()) {
      std::FILE* f = std::fopen(counts_file.c_str(), "w");
      if (f == nullptr) return ExitCode::kRuntimeError;
      for (const auto& s : streams) {
        std::fprintf(f, "%s %llu\n", s.topic.c_str(), static_cast<unsigned long long>(s.count));
      }
      std::fclose(f);
    }
    return ExitCode::kOk;
  });
}
