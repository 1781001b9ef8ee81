#include <gtest/gtest.h>

#include <random>

#include "mmeloc/flight_link/mavlink.hpp"
#include "mmeloc/flight_link/messages.hpp"
#include "test_util.hpp"

namespace fl = mmeloc::flight_link;
using fl::test::hand_frame;
using Bytes = std::vector<std::uint8_t>;

namespace {

struct Collect {
  std::vector<fl::Frame> frames;
  fl::Parser::Callback cb() {
    return [this](const fl::Frame& f) { frames.push_back(f); };
  }
};

// HEARTBEAT of an onboard controller: custom_mode 0, type 18, autopilot 8, base_mode 0,
// system_status 4, mavlink_version 3 (wire order: custom_mode u32 first).
const Bytes kHeartbeatPayload{0, 0, 0, 0, 18, 8, 0, 4, 3};

Bytes heartbeat_frame(std::uint8_t seq) { return hand_frame(seq, 1, 1, 0, kHeartbeatPayload, 50); }

}  // namespace

TEST(FlightLinkFraming, EncoderWritesTheHandBuiltHeartbeat) {
  // GIVEN our heartbeat WHEN encoded as system 1, component 191 THEN the bytes are exactly the
  // frame assembled by hand with an independently computed checksum.
  fl::Encoder enc(1, 191);
  fl::Heartbeat hb;
  hb.type = 18;
  hb.autopilot = 8;
  hb.system_status = 4;
  Bytes out;
  EXPECT_EQ(fl::encode(enc, hb, out), 21u);
  EXPECT_EQ(out, hand_frame(0, 1, 191, 0, kHeartbeatPayload, 50));
  // The sequence number advances per frame.
  out.clear();
  fl::encode(enc, hb, out);
  EXPECT_EQ(out[4], 1);
}

TEST(FlightLinkFraming, TrailingZerosAreTruncatedButOneByteKept) {
  // GIVEN a LANDING_TARGET whose only non-zero field is time_usec = 5 (first payload byte)
  // WHEN encoded THEN the payload is the single byte 0x05.
  fl::Encoder enc(1, 191);
  fl::LandingTarget lt;
  lt.time_usec = 5;
  Bytes out;
  fl::encode(enc, lt, out);
  EXPECT_EQ(out, hand_frame(0, 1, 191, 149, {0x05}, 200));
  // An all-zero payload keeps its first byte.
  fl::LandingTarget zero;
  out.clear();
  fl::encode(enc, zero, out);
  EXPECT_EQ(out, hand_frame(1, 1, 191, 149, {0x00}, 200));
  EXPECT_EQ(fl::truncated_length(Bytes{1, 0, 2, 0, 0}), 3u);
}

TEST(FlightLinkFraming, ParserDecodesHandBuiltFrameAndZeroFillsTruncatedPayload) {
  // LANDING_TARGET with time_usec = 0x0102 and frame = 1 at byte 29: 30 payload bytes.
  Bytes payload(30, 0);
  payload[0] = 0x02;
  payload[1] = 0x01;
  payload[29] = 1;
  fl::Parser parser(fl::find_message);
  Collect c;
  parser.feed(hand_frame(9, 1, 191, 149, payload, 200), c.cb());
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].seq, 9);
  EXPECT_EQ(c.frames[0].payload_len, 30);
  fl::LandingTarget lt;
  ASSERT_TRUE(fl::decode(c.frames[0], lt));
  EXPECT_EQ(lt.time_usec, 0x0102u);
  EXPECT_EQ(lt.frame, 1);
  EXPECT_EQ(lt.position_valid, 0);  // extension absent on the wire reads as zero
  EXPECT_EQ(parser.counters().frames, 1u);
  EXPECT_EQ(parser.counters().skipped_total(), 0u);
}

TEST(FlightLinkFraming, ByteByByteFeedingGivesTheSameFrames) {
  Bytes stream;
  for (std::uint8_t s = 0; s < 5; ++s) {
    const Bytes f = heartbeat_frame(s);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  fl::Parser parser(fl::find_message);
  Collect c;
  for (const std::uint8_t b : stream) parser.feed(Bytes{b}, c.cb());
  ASSERT_EQ(c.frames.size(), 5u);
  for (std::uint8_t s = 0; s < 5; ++s) EXPECT_EQ(c.frames[s].seq, s);
  EXPECT_EQ(parser.pending_bytes(), 0u);
}

TEST(FlightLinkFraming, GarbageBeforeAFrameIsSkippedAndCounted) {
  Bytes stream{0x00, 0x11, 0x22, 0x33};
  const Bytes f = heartbeat_frame(3);
  stream.insert(stream.end(), f.begin(), f.end());
  fl::Parser parser(fl::find_message);
  Collect c;
  parser.feed(stream, c.cb());
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(parser.counters().bytes_skipped, 4u);
}

TEST(FlightLinkFraming, CorruptFrameIsCountedOnceAndTheNextFrameSurvives) {
  Bytes bad = heartbeat_frame(1);
  bad[12] ^= 0x40;  // a payload bit flipped
  Bytes stream = bad;
  const Bytes good = heartbeat_frame(2);
  stream.insert(stream.end(), good.begin(), good.end());
  fl::Parser parser(fl::find_message);
  Collect c;
  parser.feed(stream, c.cb());
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].seq, 2);
  EXPECT_EQ(parser.counters().crc_errors, 1u);
  EXPECT_EQ(parser.counters().truncated, 0u);
  EXPECT_EQ(parser.counters().bytes_skipped, bad.size());
}

TEST(FlightLinkFraming, WrongCrcExtraIsACrcError) {
  // A frame checksummed with another CRC_EXTRA (a sender with a different definition).
  fl::Parser parser(fl::find_message);
  Collect c;
  parser.feed(hand_frame(0, 1, 1, 0, kHeartbeatPayload, 51), c.cb());
  parser.feed(heartbeat_frame(1), c.cb());
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(parser.counters().crc_errors, 1u);
}

TEST(FlightLinkFraming, CutShortFrameIsTruncatedAndTheFrameInsideItIsFound) {
  // GIVEN a LANDING_TARGET cut after 8 of its bytes, directly followed by two heartbeats
  // WHEN parsed THEN both heartbeats come out and the cut frame counts as truncated.
  fl::Encoder enc(1, 1);
  fl::LandingTarget lt;
  lt.time_usec = 123456;
  lt.position_valid = 1;
  Bytes full;
  fl::encode(enc, lt, full);
  Bytes stream(full.begin(), full.begin() + 8);
  for (std::uint8_t s = 0; s < 2; ++s) {
    const Bytes f = heartbeat_frame(s);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  fl::Parser parser(fl::find_message);
  Collect c;
  // No more input: the heartbeats are not held back by the cut frame's claimed length.
  parser.feed(stream, c.cb());
  ASSERT_EQ(c.frames.size(), 2u);
  EXPECT_EQ(parser.counters().truncated, 1u);
  EXPECT_EQ(parser.counters().crc_errors, 0u);
}

TEST(FlightLinkFraming, IncompleteFrameAtTheEndOfADatagramIsTruncated) {
  Bytes datagram = heartbeat_frame(0);
  const Bytes f = heartbeat_frame(1);
  datagram.insert(datagram.end(), f.begin(), f.begin() + 11);
  fl::Parser parser(fl::find_message);
  Collect c;
  parser.feed(datagram, c.cb());
  EXPECT_EQ(c.frames.size(), 1u);
  parser.flush(c.cb());
  EXPECT_EQ(parser.counters().truncated, 1u);
  EXPECT_EQ(parser.pending_bytes(), 0u);
  // The next datagram starts clean.
  parser.feed(heartbeat_frame(2), c.cb());
  EXPECT_EQ(c.frames.size(), 2u);
}

TEST(FlightLinkFraming, UnknownMessageIsSkippedWhole) {
  // Message id 0x012345 (unknown here) with a payload containing a start byte.
  Bytes stream = hand_frame(0, 1, 1, 0x012345, {0xFD, 0x09, 0x00, 0x00, 0x07}, 0x55);
  const Bytes good = heartbeat_frame(1);
  stream.insert(stream.end(), good.begin(), good.end());
  fl::Parser parser(fl::find_message);
  Collect c;
  parser.feed(stream, c.cb());
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(parser.counters().unknown_messages, 1u);
  EXPECT_EQ(parser.counters().bytes_skipped, stream.size() - good.size());
  EXPECT_EQ(parser.counters().crc_errors, 0u);
}

TEST(FlightLinkFraming, SignedFrameIsDeliveredAndUnknownIncompatFlagDropped) {
  Bytes signed_frame = hand_frame(4, 1, 1, 0, kHeartbeatPayload, 50, 0x01);
  for (int i = 0; i < 13; ++i) signed_frame.push_back(static_cast<std::uint8_t>(0xA0 + i));
  Bytes stream = signed_frame;
  const Bytes flagged = hand_frame(5, 1, 1, 0, kHeartbeatPayload, 50, 0x02);
  stream.insert(stream.end(), flagged.begin(), flagged.end());
  const Bytes good = heartbeat_frame(6);
  stream.insert(stream.end(), good.begin(), good.end());
  fl::Parser parser(fl::find_message);
  Collect c;
  parser.feed(stream, c.cb());
  ASSERT_EQ(c.frames.size(), 2u);
  EXPECT_TRUE(c.frames[0].signed_frame);
  EXPECT_EQ(c.frames[1].seq, 6);
  EXPECT_EQ(parser.counters().bad_flags, 1u);
  EXPECT_EQ(parser.counters().signed_frames, 1u);
}

TEST(FlightLinkFraming, MavlinkOneFrameIsDecoded) {
  // v1: FE len seq sys comp msgid payload crc(len..payload + CRC_EXTRA).
  Bytes f{0xFE, 9, 7, 1, 1, 0};
  f.insert(f.end(), kHeartbeatPayload.begin(), kHeartbeatPayload.end());
  Bytes covered(f.begin() + 1, f.end());
  covered.push_back(50);
  const std::uint16_t crc = fl::test::bitwise_crc(covered);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  fl::Parser parser(fl::find_message);
  Collect c;
  parser.feed(f, c.cb());
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].version, 1);
  EXPECT_EQ(c.frames[0].seq, 7);
  fl::Heartbeat hb;
  ASSERT_TRUE(fl::decode(c.frames[0], hb));
  EXPECT_EQ(hb.type, 18);
}

TEST(FlightLinkFraming, FloodOfGarbageDoesNotStallTheLink) {
  // GIVEN 2 MB of random bytes with a good frame after every 997 bytes of garbage, fed in
  // chunks of odd sizes WHEN parsed THEN every good frame comes out, the buffer stays bounded and
  // the garbage is counted.
  std::mt19937 rng(12345);
  Bytes stream;
  int embedded = 0;
  while (stream.size() < 2'000'000) {
    for (int i = 0; i < 997; ++i) {
      std::uint8_t b = static_cast<std::uint8_t>(rng());
      stream.push_back(b);
    }
    const Bytes f = heartbeat_frame(static_cast<std::uint8_t>(embedded));
    stream.insert(stream.end(), f.begin(), f.end());
    ++embedded;
  }
  fl::Parser parser(fl::find_message);
  std::size_t got = 0, max_pending = 0;
  std::size_t pos = 0, chunk = 1;
  while (pos < stream.size()) {
    const std::size_t n = std::min(chunk, stream.size() - pos);
    parser.feed(std::span<const std::uint8_t>(stream.data() + pos, n), [&](const fl::Frame& f) {
      if (f.msgid == 0 && f.sysid == 1 && f.compid == 1) {
        if (f.seq != static_cast<std::uint8_t>(got)) {
          ADD_FAILURE() << "frame " << got << " has seq " << int(f.seq) << " at " << pos;
        }
        ++got;
      }
    });
    max_pending = std::max(max_pending, parser.pending_bytes());
    pos += n;
    chunk = chunk * 7 % 1500 + 1;
  }
  // No frame is held back by garbage claiming a longer frame, even without the end of input.
  EXPECT_EQ(got, static_cast<std::size_t>(embedded));
  EXPECT_LE(max_pending, 2 * fl::kMaxFrameLen);
  EXPECT_GT(parser.counters().bytes_skipped, 1'900'000u);
}
