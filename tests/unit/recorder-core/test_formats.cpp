// Export formats against hand-made expectations: the CDR Header layout, MCAP record structure (per
// the MCAP specification), TUM lines and the position error of a tiny trajectory, CSV quoting, and
// the shipped recorder configuration.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mmeloc/config/reader.hpp"
#include "mmeloc/recorder/cdr_header.hpp"
#include "mmeloc/recorder/mcap_writer.hpp"
#include "mmeloc/recorder/params.hpp"
#include "mmeloc/recorder/trajectory.hpp"

namespace fs = std::filesystem;
namespace rec = mmeloc::recorder;

namespace {

void put_u32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_i64(std::vector<std::uint8_t>& b, std::int64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
}

TEST(CdrHeader, DecodesTheHeaderFieldsFromAHandAssembledLittleEndianPayload) {
  // encapsulation CDR_LE, then pad_id "A" (length 2 incl. NUL), 2 bytes padding, frame_id "W",
  // 2 bytes padding to the 8-byte boundary, stamp, seq and the six stage stamps
  std::vector<std::uint8_t> b = {0x00, 0x01, 0x00, 0x00};
  put_u32(b, 2);
  b.insert(b.end(), {'A', 0, 0, 0});
  put_u32(b, 2);
  b.insert(b.end(), {'W', 0, 0, 0});
  put_i64(b, 123456789);
  put_i64(b, 42);
  for (int i = 1; i <= 6; ++i) put_i64(b, i * 10);
  const auto h = rec::decode_header(b);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->pad_id, "A");
  EXPECT_EQ(h->frame_id, "W");
  EXPECT_EQ(h->stamp_ns, 123456789);
  EXPECT_EQ(h->seq, 42u);
  EXPECT_EQ(h->t_source_complete_ns, 10);
  EXPECT_EQ(h->t_optimizer_out_ns, 60);
  // truncated or with a bad encapsulation it is refused
  b.resize(b.size() - 1);
  EXPECT_FALSE(rec::decode_header(b).has_value());
  EXPECT_FALSE(rec::decode_header(std::vector<std::uint8_t>{0x07, 0x01, 0, 0, 1, 0, 0, 0}).has_value());
}

// GIVEN hand-assembled payloads (little and big endian) WHEN restamped as a driver at time T THEN
// the source and driver stamps are T, the later stages 0, and every other byte is unchanged.
TEST(CdrHeader, RestampSetsTheDriverStagesInPlaceAndKeepsEverythingElse) {
  for (const bool little : {true, false}) {
    SCOPED_TRACE(little ? "little endian" : "big endian");
    auto put = [&](std::vector<std::uint8_t>& b, std::uint64_t v, int n) {
      for (int i = 0; i < n; ++i) {
        const int shift = 8 * (little ? i : n - 1 - i);
        b.push_back(static_cast<std::uint8_t>(v >> shift));
      }
    };
    // pad "AB" (length 3), 1 byte padding, frame "E" (length 2), 2 bytes padding to offset 16 of
    // the body, stamp, seq, six stages, then a payload of 4 bytes.
    std::vector<std::uint8_t> b = {0x00, static_cast<std::uint8_t>(little ? 0x01 : 0x00), 0, 0};
    put(b, 3, 4);
    b.insert(b.end(), {'A', 'B', 0, 0});
    put(b, 2, 4);
    b.insert(b.end(), {'E', 0, 0, 0});
    put(b, 777, 8);
    put(b, 5, 8);
    for (int i = 1; i <= 6; ++i) put(b, static_cast<std::uint64_t>(i * 10), 8);
    b.insert(b.end(), {0xDE, 0xAD, 0xBE, 0xEF});
    const std::vector<std::uint8_t> before = b;

    ASSERT_TRUE(rec::restamp_stages(b, 123456789012LL));
    const auto h = rec::decode_header(b);
    ASSERT_TRUE(h.has_value());
    EXPECT_EQ(h->pad_id, "AB");
    EXPECT_EQ(h->stamp_ns, 777);
    EXPECT_EQ(h->seq, 5u);
    EXPECT_EQ(h->t_source_complete_ns, 123456789012LL);
    EXPECT_EQ(h->t_driver_out_ns, 123456789012LL);
    EXPECT_EQ(h->t_tracker_in_ns, 0);
    EXPECT_EQ(h->t_optimizer_out_ns, 0);
    // The stages are bytes 4 + 32 .. 4 + 80; nothing else moved.
    ASSERT_EQ(b.size(), before.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (i >= 36 && i < 84) continue;
      EXPECT_EQ(b[i], before[i]) << "byte " << i;
    }
  }
  std::vector<std::uint8_t> short_payload = {0x00, 0x01, 0, 0, 2, 0, 0, 0, 'A', 0};
  EXPECT_FALSE(rec::restamp_stages(short_payload, 1));
}

std::uint64_t u64_at(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<std::uint8_t>(s[at + i]);
  return v;
}

TEST(McapWriter, WritesTheRecordsOfTheSpecificationInOrder) {
  const fs::path file = fs::temp_directory_path() / ("mmeloc-mcap-" + std::to_string(getpid()) + ".mcap");
  {
    rec::McapWriter w(file);
    const auto s = w.add_schema("pkg::T", "omgidl", "module pkg { struct T { long a; }; };");
    const auto c0 = w.add_channel(s, "/A/t", "cdr", {{"pad", "A"}});
    const auto c1 = w.add_channel(s, "/B/t", "cdr", {});
    const std::vector<std::uint8_t> data = {0, 1, 0, 0, 7, 0, 0, 0};
    w.add_message(c0, 1, 100, 90, data);
    w.add_message(c1, 1, 200, 190, data);
    w.add_message(c0, 2, 300, 290, data);
    w.finish();
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string f = ss.str();
  fs::remove(file);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(f.size(), 16u);
  EXPECT_EQ(f.substr(0, 8), magic);
  EXPECT_EQ(f.substr(f.size() - 8), magic);
  // records: opcode (1 byte) + content length (uint64) + content, from offset 8 to the end magic
  std::vector<int> opcodes;
  std::map<int, std::size_t> first_offset;
  std::size_t at = 8;
  while (at < f.size() - 8) {
    const int op = static_cast<std::uint8_t>(f[at]);
    first_offset.try_emplace(op, at);
    opcodes.push_back(op);
    at += 9 + u64_at(f, at + 1);
  }
  EXPECT_EQ(at, f.size() - 8);
  const std::vector<int> expected = {0x01, 0x03, 0x04, 0x04, 0x05, 0x05, 0x05, 0x0f,  // data
                                     0x03, 0x04, 0x04, 0x0b,                          // summary
                                     0x0e, 0x0e, 0x0e, 0x02};                         // offsets, footer
  EXPECT_EQ(opcodes, expected);
  // Footer: summary_start, summary_offset_start, summary_crc
  const std::size_t footer = f.size() - 8 - (9 + 20);
  EXPECT_EQ(static_cast<std::uint8_t>(f[footer]), 0x02);
  const std::uint64_t summary_start = u64_at(f, footer + 9);
  EXPECT_EQ(static_cast<std::uint8_t>(f[summary_start]), 0x03);
  EXPECT_EQ(static_cast<std::uint8_t>(f[u64_at(f, footer + 17)]), 0x0e);
  // Statistics: message_count first
  EXPECT_EQ(u64_at(f, first_offset.at(0x0b) + 9), 3u);
  // Message: channel_id (u16), sequence (u32), log_time (u64), publish_time (u64), data
  const std::size_t msg = first_offset.at(0x05) + 9;
  EXPECT_EQ(u64_at(f, msg + 6), 100u);
  EXPECT_EQ(u64_at(f, msg + 14), 90u);
}

TEST(Tum, LinesAreTimestampPositionQuaternionWithAnExactTimestamp) {
  std::vector<rec::PoseStamped> poses(2);
  poses[0].stamp_ns = 1'700'000'000'123'456'789;
  poses[0].p[0] = 1.5;
  poses[0].p[1] = -2.25;
  poses[0].p[2] = 3.0;
  poses[1].stamp_ns = 5;
  poses[1].q_xyzw[0] = 0.5;
  poses[1].q_xyzw[1] = 0.5;
  poses[1].q_xyzw[2] = 0.5;
  poses[1].q_xyzw[3] = 0.5;
  std::ostringstream out;
  rec::write_tum(out, poses);
  EXPECT_EQ(out.str(),
            "1700000000.123456789 1.500000000 -2.250000000 3.000000000 0.000000000 0.000000000 "
            "0.000000000 1.000000000\n"
            "0.000000005 0.000000000 0.000000000 0.000000000 0.500000000 0.500000000 0.500000000 "
            "0.500000000\n");
  std::istringstream in("# comment\n\n" + out.str());
  const auto back = rec::read_tum(in);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].p[1], -2.25);
  EXPECT_EQ(back[1].stamp_ns, 5);
  std::istringstream bad("1.0 2.0 3.0\n");
  EXPECT_THROW(rec::read_tum(bad), std::runtime_error);
}

TEST(PositionError, MatchesAHandComputedTinyCase) {
  // reference at t = 0, 1, 2 s on the x axis; estimate at 0, 1, 2 s (and one at 5 s with no
  // reference within 0.1 s) off by (0.1, 0, 0), (0, 0.2, 0) and (0, 0, -0.2) m.
  auto pose = [](double t, double x, double y, double z) {
    rec::PoseStamped p;
    p.stamp_ns = static_cast<std::int64_t>(t * 1e9);
    p.p[0] = x;
    p.p[1] = y;
    p.p[2] = z;
    return p;
  };
  const std::vector<rec::PoseStamped> ref = {pose(0, 0, 0, 0), pose(1, 1, 0, 0), pose(2, 2, 0, 0)};
  const std::vector<rec::PoseStamped> est = {pose(0, 0.1, 0, 0), pose(1.05, 1, 0.2, 0),
                                             pose(2, 2, 0, -0.2), pose(5, 9, 9, 9)};
  const auto e = rec::position_error(est, ref, 100'000'000);
  EXPECT_EQ(e.matched, 3u);
  // sqrt((0.01 + 0.04 + 0.04) / 3) = sqrt(0.03)
  EXPECT_NEAR(e.rmse_m, 0.17320508075688773, 1e-12);
  EXPECT_NEAR(e.max_m, 0.2, 1e-12);
}

TEST(Csv, QuotesFieldsThatNeedIt) {
  std::ostringstream out;
  rec::write_csv(out, {"a", "b"}, {{"1", "x,y"}, {"say \"hi\"", ""}});
  EXPECT_EQ(out.str(), "a,b\n1,\"x,y\"\n\"say \"\"hi\"\"\",\n");
}

TEST(RecorderParams, ShippedConfigurationLoads) {
  const auto p = rec::load_params("config/recorder/recorder.yaml");
  EXPECT_EQ(p.record.pads, std::vector<std::string>{"*"});
  EXPECT_LE(p.record.commit_interval_ms, 200);
  EXPECT_TRUE(p.record.synchronous_full);
}

TEST(RecorderParams, ABudgetWithoutSplittingIsAnErrorNamingTheKey) {
  const std::string text =
      "version: 1\nrecord:\n  pads: [\"*\"]\n  topics: []\n  commit_interval_ms: 100\n"
      "  queue_max_bytes: 1048576\n  synchronous: full\nsplit:\n  max_file_bytes: 0\n"
      "  max_file_duration_s: 0\n  disk_budget_bytes: 1073741824\n";
  auto doc = mmeloc::config::Document::load_string(text, "rec.yaml");
  try {
    (void)rec::parse_params(doc.root());
    FAIL() << "accepted";
  } catch (const mmeloc::config::ConfigError& e) {
    EXPECT_EQ(e.key_path(), "split.disk_budget_bytes");
  }
  const std::string slow = "version: 1\nrecord:\n  pads: [\"*\"]\n  topics: []\n"
                           "  commit_interval_ms: 500\n  queue_max_bytes: 1048576\n"
                           "  synchronous: full\nsplit:\n  max_file_bytes: 0\n"
                           "  max_file_duration_s: 0\n  disk_budget_bytes: 0\n";
  auto doc2 = mmeloc::config::Document::load_string(slow, "rec.yaml");
  EXPECT_THROW((void)rec::parse_params(doc2.root()), mmeloc::config::ConfigError);
}

}  // namespace
