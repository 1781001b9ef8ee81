// The DDS helpers within one process: errors name what is wrong, topics are reused, readers in
// take mode, counters, waits that time out, clean reader destruction under traffic, and the
// HealthPublisher's last report.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <mmeloc/dds/health_publisher.hpp>
#include <mmeloc/dds/participant.hpp>
#include <mmeloc/dds/partition.hpp>
#include <mmeloc/dds/profiles.hpp>
#include <mmeloc/dds/topics.hpp>
#include <string>
#include <thread>

#include "probe_samples.hpp"

namespace mmeloc::dds {
namespace {

using namespace std::chrono_literals;

class ParticipantTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    prefix_ = std::string("test/") + info->test_suite_name() + "." + info->name();
    domain_ = static_cast<int>(getpid() % 200) + 10;
  }

  ParticipantConfig config() const {
    return {.qos_file = shipped_qos_file(),
            .profile = std::string(profiles::kParticipantLocal),
            .domain_id = domain_,
            .name = "test"};
  }

  std::string topic(std::string_view name) const { return prefix_ + "/" + std::string(name); }

  std::string prefix_;
  int domain_ = 0;
};

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const DdsError& e) {
    return e.what();
  }
  return "";
}

// [B] size of every Fast DDS shared-memory segment this process maps (its participants' own and
// the ones of participants it reads from), by file, from /proc/self/maps; port queues excluded.
std::map<std::string, std::uint64_t> mapped_shm_segments() {
  std::map<std::string, std::uint64_t> bytes;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto at = line.find("/dev/shm/fastrtps_");
    if (at == std::string::npos || line.find("fastrtps_port", at) != std::string::npos) continue;
    std::istringstream range(line.substr(0, line.find(' ')));
    std::uint64_t begin = 0, end = 0;
    char dash = 0;
    range >> std::hex >> begin >> dash >> end;
    bytes[line.substr(at)] += end - begin;
  }
  return bytes;
}

TEST_F(ParticipantTest, SmallShmSegmentIsTheOnlyOneMappedForASmallPublisher) {
  // GIVEN a participant with the profile's segment (64 MiB) and one asking for the small one
  const auto before = mapped_shm_segments();
  Participant large(config());
  const auto with_large = mapped_shm_segments();
  ParticipantConfig small_config = config();
  small_config.shm_segment_bytes = kSmallShmSegmentBytes;
  Participant small(small_config);
  const auto with_both = mapped_shm_segments();

  // THEN each maps one segment of its own, of its size (plus the segment's bookkeeping)
  std::uint64_t large_bytes = 0, small_bytes = 0;
  for (const auto& [file, n] : with_large) {
    if (!before.count(file)) large_bytes = n;
  }
  for (const auto& [file, n] : with_both) {
    if (!with_large.count(file)) small_bytes = n;
  }
  EXPECT_GE(large_bytes, 64ull << 20);
  EXPECT_GE(small_bytes, std::uint64_t{kSmallShmSegmentBytes});
  EXPECT_LT(small_bytes, 2ull * kSmallShmSegmentBytes);

  // AND the small publisher still delivers to a reader of the large one
  auto writer = small.make_writer<msg::DroneLocationPubSubType>(
      topic(topics::kDroneLocation), profiles::kEstimate, pad_partition("A"));
  auto reader = large.make_reader<msg::DroneLocationPubSubType>(
      topic(topics::kDroneLocation), profiles::kEstimate, pad_partition("A"));
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  ASSERT_TRUE(writer.publish(probe::make_drone_location("A", 7)));
  ASSERT_TRUE(reader.wait_for_data(5s));
  msg::DroneLocation sample;
  ASSERT_TRUE(reader.take(sample));
  EXPECT_EQ(sample, probe::make_drone_location("A", 7));
}

TEST_F(ParticipantTest, ErrorsNameTheMissingFileOrProfile) {
  ParticipantConfig missing_file = config();
  missing_file.qos_file = "/nonexistent/qos.xml";
  EXPECT_NE(error_of([&] { Participant p(missing_file); }).find("/nonexistent/qos.xml"),
            std::string::npos);

  ParticipantConfig missing_profile = config();
  missing_profile.profile = "no_such_participant";
  EXPECT_NE(error_of([&] { Participant p(missing_profile); }).find("no_such_participant"),
            std::string::npos);

  ParticipantConfig bad_domain = config();
  bad_domain.domain_id = 250;
  EXPECT_NE(error_of([&] { Participant p(bad_domain); }).find("250"), std::string::npos);

  Participant participant(config());
  EXPECT_NE(error_of([&] {
              participant.make_writer<msg::RadarScanPubSubType>(
                  topic(topics::kRadar), "no_such_writer", pad_partition("A"));
            }).find("no_such_writer"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              participant.make_reader<msg::RadarScanPubSubType>(
                  topic(topics::kRadar), "no_such_reader", pad_partition("A"));
            }).find("no_such_reader"),
            std::string::npos);
}

TEST_F(ParticipantTest, TopicsAreReusedAndATypeClashIsAnError) {
  Participant participant(config());
  auto first = participant.make_writer<msg::RadarScanPubSubType>(
      topic(topics::kRadar), profiles::kSensorStream, pad_partition("A"));
  auto second = participant.make_writer<msg::RadarScanPubSubType>(
      topic(topics::kRadar), profiles::kSensorStream, pad_partition("B"));
  auto reader = participant.make_reader<msg::RadarScanPubSubType>(
      topic(topics::kRadar), profiles::kSensorStream, pad_partition("A"));
  EXPECT_TRUE(first && second && reader);
  EXPECT_NE(error_of([&] {
              participant.make_writer<msg::ImuSamplePubSubType>(
                  topic(topics::kRadar), profiles::kSensorStream, pad_partition("A"));
            }).find("exists with type"),
            std::string::npos);
}

TEST_F(ParticipantTest, TakeModeReaderReceivesInOrderWithCounters) {
  // GIVEN a reliable writer and a take-mode reader in the same pad
  Participant participant(config());
  auto writer = participant.make_writer<msg::DroneLocationPubSubType>(
      topic(topics::kDroneLocation), profiles::kEstimate, pad_partition("A"));
  auto reader = participant.make_reader<msg::DroneLocationPubSubType>(
      topic(topics::kDroneLocation), profiles::kEstimate, pad_partition("A"));
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  ASSERT_TRUE(reader.wait_for_matched(1, 10s));

  // WHEN three samples are published
  for (std::uint64_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(writer.publish(probe::make_drone_location("A", k)));
  }

  // THEN they are taken in order, intact, with delivery details
  for (std::uint64_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(reader.wait_for_data(5s));
    msg::DroneLocation sample;
    SampleMeta meta;
    ASSERT_TRUE(reader.take(sample, meta));
    EXPECT_EQ(sample, probe::make_drone_location("A", k));
    EXPECT_EQ(meta.writer_sequence, k + 1);  // RTPS sequence numbers start at 1
    EXPECT_GT(meta.source_timestamp_ns, 0);
    EXPECT_GE(meta.reception_timestamp_ns, meta.source_timestamp_ns - 1'000'000);
  }
  msg::DroneLocation none;
  EXPECT_FALSE(reader.take(none));
  EXPECT_EQ(writer.counters().published, 3U);
  EXPECT_EQ(writer.counters().matched, 1);
  EXPECT_EQ(reader.counters().received, 3U);
  EXPECT_EQ(reader.counters().lost, 0U);
  EXPECT_TRUE(reader.wait_for_received(3, 0s));
}

TEST_F(ParticipantTest, WaitsTimeOutWithoutAPeer) {
  Participant participant(config());
  auto writer = participant.make_writer<msg::ImuSamplePubSubType>(
      topic(topics::kImu), profiles::kSensorStream, pad_partition("A"));
  const auto begin = std::chrono::steady_clock::now();
  EXPECT_FALSE(writer.wait_for_matched(1, 50ms));
  EXPECT_GE(std::chrono::steady_clock::now() - begin, 50ms);
}

TEST_F(ParticipantTest, EstimateReaderCountsAMissedDeadline) {
  // GIVEN a matched estimate writer and reader (100 ms deadline)
  Participant participant(config());
  auto writer = participant.make_writer<msg::DroneMeasurementPubSubType>(
      topic(topics::kDroneMeasurement), profiles::kEstimate, pad_partition("A"));
  std::atomic<int> received{0};
  auto reader = participant.make_reader<msg::DroneMeasurementPubSubType>(
      topic(topics::kDroneMeasurement), profiles::kEstimate, pad_partition("A"),
      [&](const msg::DroneMeasurement&, const SampleMeta&) { ++received; });
  ASSERT_TRUE(writer.wait_for_matched(1, 10s));
  ASSERT_TRUE(reader.wait_for_matched(1, 10s));
  // WHEN one sample is published and then nothing for longer than the deadline
  ASSERT_TRUE(writer.publish(probe::make_drone_measurement("A", 0)));
  ASSERT_TRUE(reader.wait_for_received(1, 5s));
  const auto quiet_until = std::chrono::steady_clock::now() + 350ms;
  // Waiting for a count that cannot come is the quiet period itself, not a synchronisation.
  EXPECT_FALSE(reader.wait_for_received(2, quiet_until - std::chrono::steady_clock::now()));
  // THEN both sides counted missed deadlines
  EXPECT_GE(reader.counters().deadline_missed, 1U);
  EXPECT_GE(writer.counters().deadline_missed, 1U);
  EXPECT_EQ(received.load(), 1);
}

TEST_F(ParticipantTest, ReaderDestroyedUnderTrafficStopsCallingBack) {
  // GIVEN a writer publishing as fast as it can from another thread
  Participant participant(config());
  auto writer = participant.make_writer<msg::RadarScanPubSubType>(
      topic(topics::kRadar), profiles::kSensorStream, pad_partition("A"));
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    for (std::uint64_t k = 0; !stop; ++k) {
      writer.publish(probe::make_radar_scan("A", k));
    }
  });
  // WHEN readers with callbacks are created and destroyed while samples arrive
  for (int round = 0; round < 5; ++round) {
    auto calls = std::make_shared<std::atomic<int>>(0);
    {
      auto reader = participant.make_reader<msg::RadarScanPubSubType>(
          topic(topics::kRadar), profiles::kSensorStream, pad_partition("A"),
          [calls](const msg::RadarScan&, const SampleMeta&) { ++*calls; });
      EXPECT_TRUE(reader.wait_for_received(10, 10s));
    }
    // THEN no callback runs after the reader is gone (an observation window, not a
    // synchronisation: nothing is expected to happen in it)
    const int after = calls->load();
    std::this_thread::sleep_for(20ms);
    EXPECT_EQ(calls->load(), after);
  }
  stop = true;
  publisher.join();
}

TEST_F(ParticipantTest, HealthPublisherSendsAFinalStoppingReport) {
  // GIVEN a take-mode health reader and a HealthPublisher with some status
  Participant participant(config());
  auto reader = participant.make_reader<msg::ServiceHealthPubSubType>(
      topics::kHealth, profiles::kHealth, pad_partition("A"));
  msg::ServiceHealth first;
  {
    HealthPublisher health(participant,
                           {.service = "unit", .pad_id = "A", .instance = "x", .period = 1s},
                           pad_partition("A"));
    ASSERT_TRUE(health.writer().wait_for_matched(1, 10s));
    health.count_error(2);
    health.count_skip(3);
    health.set_status(msg::HEALTH_WARN, "degraded");
    // WHEN it starts, THEN a first report comes at once
    health.start();
    ASSERT_TRUE(reader.wait_for_data(10s));
    ASSERT_TRUE(reader.take(first));
  }  // AND WHEN it is destroyed, THEN a last report says HEALTH_STOPPING
  ASSERT_TRUE(reader.wait_for_data(10s));
  msg::ServiceHealth last;
  ASSERT_TRUE(reader.take(last));
  EXPECT_EQ(first.level(), msg::HEALTH_WARN);
  EXPECT_EQ(first.message(), "degraded");
  EXPECT_EQ(first.errors_total(), 2U);
  EXPECT_EQ(first.skips_total(), 3U);
  EXPECT_EQ(first.service(), "unit");
  EXPECT_EQ(first.instance(), "A/x");
  EXPECT_EQ(last.level(), msg::HEALTH_STOPPING);
  EXPECT_EQ(last.header().seq(), first.header().seq() + 1);
  EXPECT_EQ(reader.counters().received, 2U);
}

}  // namespace
}  // namespace mmeloc::dds
