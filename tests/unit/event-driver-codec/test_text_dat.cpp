// Text (`t x y p`) and legacy DAT readers: parsing, errors with line numbers / offsets.
#include <gtest/gtest.h>

#include "codec_test_util.hpp"
#include "mmeloc/event_driver/dat_decoder.hpp"
#include "mmeloc/event_driver/text_decoder.hpp"

namespace {

using namespace codec_test;
using ed::DecodeIssue;
using ed::Event;

Decoded text(const std::string& s, ed::Geometry g = {}) {
  ed::DecoderOptions o;
  o.geometry = g;
  return decode_chunked<ed::TextDecoder>(bytes_of(s), o);
}

TEST(TextDecoder, GivenLinesCommentsAndSeparatorsWhenDecodedThenEvents) {
  const auto d =
      text("# t x y p\n\n10 1 2 1\n11\t3\t4\t0\r\n12,5,6,1\n   # indented comment\n13 7 8 0");
  const std::vector<Event> expected = {{10, 1, 2, 1}, {11, 3, 4, 0}, {12, 5, 6, 1}, {13, 7, 8, 0}};
  EXPECT_EQ(d.events, expected);
  EXPECT_EQ(d.counters.total_issues(), 0u);
  EXPECT_EQ(d.counters.on_events, 2u);
}

TEST(TextDecoder, GivenMalformedLinesWhenDecodedThenSkippedAndCountedWithLineNumbers) {
  // Line 2: three fields; 3: polarity 2; 4: a float time; 5: five fields; 6: negative x.
  const auto d = text("1 1 1 1\n2 2 2\n3 3 3 2\n4.5 4 4 1\n5 5 5 1 9\n6 -1 6 0\n7 7 7 0\n");
  EXPECT_EQ(d.events.size(), 2u);
  const auto& rec = d.counters.issue(DecodeIssue::kMalformedLine);
  EXPECT_EQ(rec.count, 5u);
  ASSERT_EQ(rec.locations, 4u);
  EXPECT_EQ(rec.lines[0], 2u);
  EXPECT_EQ(rec.offsets[0], 8u);
  EXPECT_EQ(rec.lines[1], 3u);
  EXPECT_EQ(rec.lines[3], 5u);
}

TEST(TextDecoder, GivenGeometryCommentWhenEventsOutsideThenDroppedAndCounted) {
  const auto d = text("# geometry 640x480\n1 639 479 1\n2 640 0 1\n3 0 480 0\n");
  EXPECT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.counters.count(DecodeIssue::kOutOfBounds), 2u);
  EXPECT_EQ(d.counters.issue(DecodeIssue::kOutOfBounds).lines[0], 3u);
}

TEST(TextDecoder, GivenTimeGoingBackWhenDecodedThenCountedWithLineAndEventKept) {
  const auto d = text("5000 1 1 1\n4999 1 1 1\n1000 1 1 1\n");
  EXPECT_EQ(d.events.size(), 3u);
  EXPECT_EQ(d.counters.count(DecodeIssue::kTimeBackwards), 1u);
  EXPECT_EQ(d.counters.issue(DecodeIssue::kTimeBackwards).lines[0], 3u);
}

TEST(TextDecoder, GivenOverlongLineWhenDecodedThenMalformedAndMemoryBounded) {
  std::string s = "1 1 1 1\n" + std::string(10000, '7') + "\n2 2 2 0\n";
  const auto d = text(s);
  EXPECT_EQ(d.events.size(), 2u);
  EXPECT_EQ(d.counters.count(DecodeIssue::kMalformedLine), 1u);
  EXPECT_EQ(d.counters.issue(DecodeIssue::kMalformedLine).lines[0], 2u);
}

std::vector<std::uint8_t> dat_record(std::uint32_t t, std::uint32_t x, std::uint32_t y,
                                     std::uint32_t p) {
  const std::uint32_t w = x | (y << 14) | (p << 28);
  std::vector<std::uint8_t> out;
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(t >> (8 * b)));
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(w >> (8 * b)));
  return out;
}

TEST(DatHeader, GivenNcarsStyleHeaderWhenParsedThenVersionTypeSizeAndOffset) {
  const std::string h =
      "% Data file containing N9Chronocam7Event2dE events.\n% Version 2\n% Date 2017-10-31\n";
  auto bytes = concat(bytes_of(h), {0x00, 0x08});
  EXPECT_TRUE(ed::looks_like_dat(bytes));
  const auto r = ed::parse_dat_header(bytes);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.header->version, 2);
  EXPECT_EQ(r.header->data_offset, h.size() + 2);
  EXPECT_FALSE(r.header->geometry.known());
  const auto g = ed::parse_dat_header(
      concat(bytes_of("% Version 2\n% Width 304\n% Height 240\n"), {0x0C, 0x08}));
  ASSERT_TRUE(g.ok()) << g.error;
  EXPECT_EQ(g.header->geometry, (ed::Geometry{304, 240}));
}

TEST(DatHeader, GivenUnsupportedVersionTypeOrSizeWhenParsedThenErrors) {
  EXPECT_FALSE(ed::parse_dat_header(concat(bytes_of("% Date x\n"), {0x00, 0x08})).ok());
  EXPECT_FALSE(ed::parse_dat_header(concat(bytes_of("% Version 1\n"), {0x00, 0x08})).ok());
  EXPECT_FALSE(ed::parse_dat_header(concat(bytes_of("% Version 2\n"), {0x05, 0x08})).ok());
  const auto r = ed::parse_dat_header(concat(bytes_of("% Version 2\n"), {0x00, 0x10}));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error_offset, 13u);
  EXPECT_FALSE(ed::parse_dat_header(bytes_of("% Version 2\n")).ok());
}

TEST(DatDecoder, GivenRecordsWhenDecodedThenFieldsFromBitLayout) {
  // w = x | y << 14 | p << 28: x 77, y 41, p 1.
  auto bytes = concat(dat_record(100, 77, 41, 1), dat_record(200, 0, 0, 0));
  ed::DecoderOptions o;
  const auto d = decode_chunked<ed::DatDecoder>(bytes, o);
  const std::vector<Event> expected = {{100, 77, 41, 1}, {200, 0, 0, 0}};
  EXPECT_EQ(d.events, expected);
}

TEST(DatDecoder, GivenBadPolarityOutOfBoundsBackwardsAndTruncationWhenDecodedThenCounted) {
  auto bytes = concat(dat_record(100, 1, 1, 3), dat_record(5000, 300, 1, 0));
  bytes = concat(bytes, dat_record(10, 1, 1, 0));  // 4990 us back
  bytes.insert(bytes.end(), {1, 2, 3, 4, 5});
  ed::DecoderOptions o;
  o.geometry = {304, 240};
  o.base_offset = 50;
  const auto d = decode_chunked<ed::DatDecoder>(bytes, o);
  EXPECT_EQ(d.events.size(), 2u);
  EXPECT_EQ(d.counters.issue(DecodeIssue::kUnknownWord).offsets[0], 50u);
  EXPECT_EQ(d.counters.count(DecodeIssue::kTimeBackwards), 1u);
  EXPECT_EQ(d.counters.issue(DecodeIssue::kTimeBackwards).offsets[0], 66u);
  EXPECT_EQ(d.counters.issue(DecodeIssue::kTruncatedWord).offsets[0], 74u);
}

TEST(DatDecoder, GivenThirtyTwoBitTimeWrapWhenDecodedThenUnrolled) {
  auto bytes = concat(dat_record(0xFFFFFFF0U, 1, 1, 0), dat_record(0x10, 1, 1, 0));
  ed::DecoderOptions o;
  const auto d = decode_chunked<ed::DatDecoder>(bytes, o);
  ASSERT_EQ(d.events.size(), 2u);
  EXPECT_EQ(d.events[1].t_us, (std::int64_t{1} << 32) + 0x10);
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

}  // namespace
