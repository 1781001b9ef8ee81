// read_recorded_run on a small recording written here with the recorder's BagWriter: the samples
// come back decoded, per pad, and a recording it cannot evaluate is refused with a clear reason.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "mmeloc/evaluate/recording_reader.hpp"
#include "mmeloc/msg/DroneLocationPubSubTypes.h"
#include "mmeloc/msg/GroundTruthPubSubTypes.h"
#include "mmeloc/msg/ServiceHealthPubSubTypes.h"
#include "mmeloc/recorder/bag.hpp"
#include "mmeloc/test_support/scratch_dir.hpp"

namespace mmeloc::evaluate {
namespace {

template <class PubSubType>
std::vector<std::uint8_t> serialise(typename PubSubType::type& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return {payload.data, payload.data + payload.length};
}

class RecordingReader : public test_support::ScratchDirTest {
 protected:
  RecordingReader() : ScratchDirTest("mmeloc-evaluate-recording") {}
  const std::filesystem::path& dir() const { return dir_; }
  // Pad A: ground truth at 0, 10, 20 ms on x = t; two locations; one health report. Pad B: one
  // location. With `garbage`, one more DroneLocation of pad A that does not decode.
  std::filesystem::path write_bag(bool with_truth, bool with_pad_b, bool garbage = false) {
    const auto path = dir() / "run.db3";
    recorder::BagWriter w(path);
    auto topic = [&](const char* name, const char* type, const char* pad) {
      recorder::TopicInfo t;
      t.name = name;
      t.type_name = type;
      t.idl = "struct X {};";
      t.qos = "estimate";
      t.pad = pad;
      return w.add_topic(t);
    };
    const auto loc_a = topic("mmeloc/drone_location", "mmeloc::msg::DroneLocation", "A");
    const auto gt_a = topic("mmeloc/ground_truth", "mmeloc::msg::GroundTruth", "A");
    const auto health_a = topic("mmeloc/health", "mmeloc::msg::ServiceHealth", "A");
    std::int64_t receive = 1;
    auto put = [&](std::int64_t id, const std::vector<std::uint8_t>& bytes) {
      recorder::MessageIn m;
      m.topic_id = id;
      m.source_ns = receive;
      m.receive_ns = receive++;
      m.data = bytes;
      w.write(m);
    };
    if (with_truth) {
      for (int i = 2; i >= 0; --i) {  // out of order: the reader sorts by stamp
        msg::GroundTruth g;
        g.header().stamp_ns(i * 10'000'000LL);
        g.p_W({0.01 * i, 0.0, 2.0});
        put(gt_a, serialise<msg::GroundTruthPubSubType>(g));
      }
    }
    for (int i = 0; i < 2; ++i) {
      msg::DroneLocation l;
      l.header().stamp_ns(5'000'000LL + i * 10'000'000LL);  // 5 and 15 ms
      l.header().t_source_complete_ns(1000);
      l.header().t_driver_out_ns(2000);
      l.header().t_tracker_in_ns(3000);
      l.header().t_tracker_out_ns(4000);
      l.header().t_optimizer_in_ns(5000);
      l.header().t_optimizer_out_ns(6000 + i);
      l.p_W({0.005 + 0.01 * i, 0.02, 2.0});  // 0.02 m off the truth along y
      l.status(i == 0 ? msg::LocationStatus::LOCATION_TRACKING
                      : msg::LocationStatus::LOCATION_DEGRADED_NO_RADAR);
      put(loc_a, serialise<msg::DroneLocationPubSubType>(l));
    }
    if (garbage) put(loc_a, {0x00, 0x01, 0x00, 0x00, 0x42});
    msg::ServiceHealth h;
    h.service("tracker");
    h.instance("A/tracker");
    h.header().stamp_ns(7000);
    h.cpu_cores(0.25f);
    h.rss_bytes(64ull << 20);
    h.peak_rss_bytes(70ull << 20);
    put(health_a, serialise<msg::ServiceHealthPubSubType>(h));
    if (with_pad_b) {
      const auto loc_b = topic("mmeloc/drone_location", "mmeloc::msg::DroneLocation", "B");
      msg::DroneLocation l;
      l.header().stamp_ns(5'000'000LL);
      l.status(msg::LocationStatus::LOCATION_TRACKING);
      put(loc_b, serialise<msg::DroneLocationPubSubType>(l));
    }
    w.close();
    return path;
  }
};

TEST_F(RecordingReader, GivenOnePadThenItsSamplesComeBackDecoded) {
  const RecordedRun run = read_recorded_run(write_bag(true, false));
  EXPECT_EQ(run.pad, "A");
  ASSERT_EQ(run.truth.size(), 3u);
  EXPECT_EQ(run.truth.front().stamp_ns, 0);
  EXPECT_EQ(run.truth.back().stamp_ns, 20'000'000);
  ASSERT_EQ(run.locations.size(), 2u);
  EXPECT_EQ(run.locations[1].stamp_ns, 15'000'000);
  EXPECT_TRUE(run.locations[1].has_position);  // degraded still has a position
  EXPECT_EQ(run.locations[1].stages.optimizer_out_ns, 6001);
  EXPECT_TRUE(run.locations[0].stages.complete());
  ASSERT_EQ(run.health.size(), 1u);
  EXPECT_EQ(run.health[0].instance, "A/tracker");
  EXPECT_NEAR(run.health[0].cpu_cores, 0.25, 1e-6);
  EXPECT_EQ(run.topic_messages.at("mmeloc/drone_location"), 2u);

  const RecordingResult r = evaluate_recorded(run);
  EXPECT_EQ(r.scored, 2u);
  EXPECT_NEAR(r.error.mean, 0.02, 1e-9);
  EXPECT_NEAR(r.latency.p50_ms, 0.0050005, 1e-9);  // 1000 ns -> 6000 and 6001 ns
}

TEST_F(RecordingReader, GivenSeveralPadsThenOneMustBeChosen) {
  const auto bag = write_bag(true, true);
  try {
    read_recorded_run(bag);
    FAIL() << "two pads accepted without --pad";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("several pads (A, B)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_recorded_run(bag, "A").locations.size(), 2u);
  EXPECT_EQ(recorded_pads(bag), (std::vector<std::string>{"A", "B"}));
  EXPECT_THROW(read_recorded_run(bag, "C"), std::runtime_error);
}

TEST_F(RecordingReader, GivenNoGroundTruthThenTheReasonIsNamed) {
  try {
    read_recorded_run(write_bag(false, false));
    FAIL() << "a recording without ground truth was evaluated";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no GroundTruth of pad A"), std::string::npos)
        << e.what();
  }
}

TEST_F(RecordingReader, GivenUndecodableSampleThenItIsCountedNotScored) {
  const RecordedRun run = read_recorded_run(write_bag(true, false, /*garbage=*/true));
  EXPECT_EQ(run.undecodable, 1u);
  EXPECT_EQ(run.locations.size(), 2u);
}

TEST_F(RecordingReader, GivenMissingFileThenTheErrorNamesIt) {
  try {
    read_recorded_run(dir() / "nothing.db3");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nothing.db3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mmeloc::evaluate
