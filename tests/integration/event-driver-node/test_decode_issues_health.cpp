// The real event-driver node on small generated recordings: each decode defect injected into an
// EVT 3.0 RAW file shows as its own health counter (decode_<kind>), counted exactly; the node
// publishes the good events and exits 0 at the end of the file. A file it cannot open is reported
// as input_<error> in health and exits 3.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/partition.hpp"
#include "mmeloc/dds/profiles.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/event_driver/evt3_decoder.hpp"
#include "mmeloc/event_driver/evt_encoders.hpp"
#include "mmeloc/event_driver/raw_header.hpp"
#include "mmeloc/msg/EventPacketPubSubTypes.h"
#include "mmeloc/msg/ServiceHealthPubSubTypes.h"
#include "mmeloc/msg/event_packing.hpp"

namespace {

namespace mdds = mmeloc::dds;  // Fast DDS declares a global namespace `dds`
namespace ed = mmeloc::event_driver;
namespace msg = mmeloc::msg;
using namespace std::chrono_literals;

constexpr ed::Geometry kGeometry{1280, 720};
constexpr auto kTimeout = std::chrono::seconds(40);

/// The event-driver's last health report (level HEALTH_STOPPING) in one partition.
class HealthWatch {
 public:
  HealthWatch(mdds::Participant& participant, const std::string& partition)
      : reader_(participant.make_reader<msg::ServiceHealthPubSubType>(
            mdds::topics::kHealth, mdds::profiles::kHealth, partition,
            [this](const msg::ServiceHealth& report, const mdds::SampleMeta&) {
              if (report.service() != "event-driver") return;
              std::lock_guard<std::mutex> lock(mutex_);
              if (report.level() == msg::HEALTH_STOPPING) last_ = report;
              changed_.notify_all();
            })) {}

  std::optional<msg::ServiceHealth> wait_for_last(std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return last_.has_value(); });
    return last_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<msg::ServiceHealth> last_;
  mdds::Reader<msg::ServiceHealth> reader_;
};

std::map<std::string, std::uint64_t> counters_of(const msg::ServiceHealth& report) {
  std::map<std::string, std::uint64_t> out;
  for (const auto& c : report.counters()) out[c.name().to_string()] = c.value();
  return out;
}

/// One decoded event as the packets carry it.
struct Received {
  std::int64_t t_us;
  std::uint16_t x, y;
  bool p;
};

class EventDriverNode : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    ++counter;
    dir_ = std::filesystem::temp_directory_path() /
           ("mmeloc_evt_node_" + std::to_string(getpid()) + "_" + std::to_string(counter));
    std::filesystem::create_directories(dir_);
    domain_ = 20 + static_cast<int>((getpid() + counter) % 200);
    pad_ = "evt" + std::to_string(getpid() % 100000) + "x" + std::to_string(counter);
    pad_file_ = (dir_ / "pad.yaml").string();
    std::ofstream pad(pad_file_);
    pad << "version: 1\n"
           "dds:\n"
           "  domain_id: 0\n"
           "  pad_id: A\n"
           "  qos_file: "
        << MMELOC_SOURCE_DIR
        << "/config/qos/mmeloc_qos.xml\n"
           "  participant_profile: mmeloc_participant_local\n";
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  std::string write_file(const std::string& name, const std::vector<std::uint8_t>& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    return path;
  }

  mdds::Participant participant() {
    return mdds::Participant({.qos_file = mdds::shipped_qos_file(),
                              .profile = std::string(mdds::profiles::kParticipantLocal),
                              .domain_id = domain_,
                              .name = "test/event-driver-node"});
  }

  std::vector<std::string> node_args(const std::string& file) const {
    return {MMELOC_EVENT_DRIVER,
            "--pad-config",
            pad_file_,
            "--domain",
            std::to_string(domain_),
            "--pad",
            pad_,
            "--pacing",
            "fast",
            "--wait-subscribers",
            "1",
            "--wait-monitors",
            "1",
            "--file",
            file};
  }

  std::filesystem::path dir_;
  std::string pad_file_;
  std::string pad_;
  int domain_ = 0;
};

std::uint16_t word_at(const std::vector<std::uint8_t>& s, std::size_t w) {
  return static_cast<std::uint16_t>(s[2 * w] | (s[2 * w + 1] << 8));
}
void set_word(std::vector<std::uint8_t>& s, std::size_t w, std::uint16_t value) {
  s[2 * w] = static_cast<std::uint8_t>(value & 0xFF);
  s[2 * w + 1] = static_cast<std::uint8_t>(value >> 8);
}

TEST_F(EventDriverNode, CountsEveryInjectedDefectByKindInHealthAndPublishesTheGoodEvents) {
  // GIVEN 1000 events 20 us apart (20 ms), each at its own time, so that the EVT 3.0 encoder
  // writes each as one TIME_LOW + ADDR_X (+ ADDR_Y when the row changes)
  std::vector<ed::Event> events;
  for (int i = 0; i < 1000; ++i) {
    events.push_back(ed::Event{20 * i + 5, static_cast<std::uint16_t>((i * 37) % 1280),
                               static_cast<std::uint16_t>((i * 13) % 720),
                               static_cast<std::uint8_t>(i % 2)});
  }
  ed::Evt3Encoder encoder(kGeometry);
  std::vector<std::uint8_t> stream;
  encoder.encode(events, stream);
  std::vector<std::size_t> addr_x;    // word index of event i's ADDR_X
  std::vector<std::size_t> time_low;  // word index of the TIME_LOW before event i
  std::size_t last_time_low = 0;
  for (std::size_t w = 0; w < stream.size() / 2; ++w) {
    const auto type = word_at(stream, w) >> 12;
    if (type == ed::evt3::kTimeLow) last_time_low = w;
    if (type == ed::evt3::kAddrX) {
      addr_x.push_back(w);
      time_low.push_back(last_time_low);
    }
  }
  ASSERT_EQ(addr_x.size(), events.size());

  // AND these defects, counted by hand:
  //   3 words of an undefined type (0x1) where events 100, 300, 500 were     -> unknown_word 3
  const std::set<int> unknown = {100, 300, 500};
  for (int i : unknown) set_word(stream, addr_x[i], 0x1000 | (word_at(stream, addr_x[i]) & 0xFFF));
  //   2 events moved to x = 2000, outside the 1280-pixel width (200, 400)  -> out_of_bounds 2
  const std::set<int> outside = {200, 400};
  for (int i : outside) {
    set_word(stream, addr_x[i],
             static_cast<std::uint16_t>((word_at(stream, addr_x[i]) & 0xF800) | 2000));
  }
  //   1 TIME_LOW set 1500 us back (tolerance 1000 us) before event k     -> time_backwards 1
  int k = 700;
  while ((events[k].t_us & 0xFFF) < 1600) ++k;
  set_word(
      stream, time_low[k],
      static_cast<std::uint16_t>((ed::evt3::kTimeLow << 12) | ((events[k].t_us & 0xFFF) - 1500)));
  //   1 ADDR_X word before the first TIME_HIGH                              -> no_time_base 1
  //   1 stray byte at the end of the file (half a word)                     -> truncated_word 1
  const std::string header = ed::make_raw_header(ed::RawEncoding::kEvt3, kGeometry);
  std::vector<std::uint8_t> file(header.begin(), header.end());
  file.push_back(0x05);
  file.push_back(0x20);  // ADDR_X x = 5
  file.insert(file.end(), stream.begin(), stream.end());
  file.push_back(0x42);
  const std::string path = write_file("corrupt.raw", file);

  mdds::Participant p = participant();
  const std::string partition = mdds::pad_partition(pad_);
  HealthWatch health(p, partition);
  std::mutex mutex;
  std::map<std::uint64_t, msg::EventPacket> packets;
  auto reader = p.make_reader<msg::EventPacketPubSubType>(
      mdds::topics::kEvents, mdds::profiles::kSensorStreamLarge, partition,
      [&](const msg::EventPacket& packet, const mdds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(mutex);
        packets[packet.header().seq()] = packet;
      });

  // WHEN the node plays the file as fast as it can
  mdds::test::ChildProcess node(node_args(path));

  // THEN it exits 0 at the end of the file
  EXPECT_EQ(node.wait_for_exit(kTimeout), std::optional<int>(0));
  // AND its last health report counts each defect kind exactly
  const auto last = health.wait_for_last(kTimeout);
  ASSERT_TRUE(last.has_value());
  const auto c = counters_of(*last);
  EXPECT_EQ(c.at("decode_unknown_word"), 3U);
  EXPECT_EQ(c.at("decode_out_of_bounds"), 2U);
  EXPECT_EQ(c.at("decode_time_backwards"), 1U);
  EXPECT_EQ(c.at("decode_no_time_base"), 1U);
  EXPECT_EQ(c.at("decode_truncated_word"), 1U);
  EXPECT_EQ(c.at("decode_malformed_line"), 0U);
  for (const char* name : {"input_bad_header", "input_unknown_format", "input_empty",
                           "input_unreadable", "input_no_geometry", "input_read_errors"}) {
    EXPECT_EQ(c.at(name), 0U) << name;
  }
  EXPECT_EQ(c.at("events_published"), 995U);

  // AND the 995 good events arrived in 20 slices of 1 ms, in order, as encoded (the event after
  // the backward TIME_LOW keeps its pixel; its time is the decoder's)
  ASSERT_TRUE(reader.wait_for_received(20, kTimeout));
  std::vector<Received> got;
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(packets.size(), 20U);
    for (const auto& [seq, packet] : packets) {
      for (std::uint64_t w : packet.events()) {
        const auto e = msg::unpack_event(w);
        got.push_back({(packet.slice_begin_ns() + static_cast<std::int64_t>(e.dt_ns)) / 1000, e.x,
                       e.y, e.polarity});
      }
    }
  }
  std::vector<int> expected;
  for (int i = 0; i < 1000; ++i) {
    if (!unknown.count(i) && !outside.count(i)) expected.push_back(i);
  }
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t j = 0; j < got.size(); ++j) {
    const ed::Event& e = events[expected[j]];
    SCOPED_TRACE("event " + std::to_string(expected[j]));
    EXPECT_EQ(got[j].x, e.x);
    EXPECT_EQ(got[j].y, e.y);
    EXPECT_EQ(got[j].p, e.p != 0);
    if (expected[j] != k) {
      EXPECT_EQ(got[j].t_us, e.t_us);
    }
  }
}

struct BadFile {
  const char* name;
  std::string bytes;
  const char* counter;  // the one input_* counter expected at 1
};

class EventDriverNodeBadFile : public EventDriverNode,
                               public ::testing::WithParamInterface<BadFile> {};

TEST_P(EventDriverNodeBadFile, ReportsTheFileErrorInHealthAndExits3) {
  // GIVEN a file the node cannot decode at all
  const BadFile& bad = GetParam();
  const std::string path =
      write_file("bad.raw", std::vector<std::uint8_t>(bad.bytes.begin(), bad.bytes.end()));
  mdds::Participant p = participant();
  const std::string partition = mdds::pad_partition(pad_);
  HealthWatch health(p, partition);
  auto reader = p.make_reader<msg::EventPacketPubSubType>(
      mdds::topics::kEvents, mdds::profiles::kSensorStreamLarge, partition,
      [](const msg::EventPacket&, const mdds::SampleMeta&) {});

  // WHEN the node is given it
  mdds::test::ChildProcess node(node_args(path));

  // THEN it exits 3 (unusable input) and its last report names the error kind, once
  EXPECT_EQ(node.wait_for_exit(kTimeout), std::optional<int>(3));
  const auto last = health.wait_for_last(kTimeout);
  ASSERT_TRUE(last.has_value());
  const auto c = counters_of(*last);
  for (const char* name : {"input_bad_header", "input_unknown_format", "input_empty",
                           "input_unreadable", "input_no_geometry"}) {
    EXPECT_EQ(c.at(name), std::string(name) == bad.counter ? 1U : 0U) << name;
  }
  EXPECT_EQ(c.at("events_published"), 0U);
  EXPECT_EQ(reader.counters().received, 0U);
}

INSTANTIATE_TEST_SUITE_P(
    Files, EventDriverNodeBadFile,
    ::testing::Values(
        BadFile{"GarbageInHeader",
                std::string(
                    "% evt 3.0\n% format EVT3;height=720;width=1280\n% cam\x01\x02 x\n% end\n") +
                    std::string(64, '\0'),
                "input_bad_header"},
        BadFile{"UnsupportedFormat",
                "% format EVT21;height=720;width=1280\n% end\n" + std::string(64, '\0'),
                "input_unknown_format"},
        BadFile{"NoHeaderBinary",
                std::string("\x00\x80\xff\x13\x07\x99\x00\x00", 8) + std::string(64, '\x81'),
                "input_unknown_format"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
