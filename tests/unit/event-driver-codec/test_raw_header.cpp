// RAW header parsing: new-style and old-style headers, fall-backs, and the errors with offsets.
#include <gtest/gtest.h>

#include "codec_test_util.hpp"
#include "mmeloc/event_driver/raw_header.hpp"

namespace {

using namespace codec_test;
using ed::Geometry;
using ed::RawEncoding;

ed::RawHeaderResult parse(const std::string& text) { return ed::parse_raw_header(bytes_of(text)); }

TEST(RawHeader, GivenEvk4StyleHeaderWhenParsedThenFormatGeometryAndDataOffsetFromIt) {
  const std::string header =
      "% camera_integrator_name Prophesee\n% evt 3.0\n% format EVT3;height=720;width=1280\n"
      "% geometry 1280x720\n% plugin_name hal_plugin_imx636_evk4\n% system_ID 49\n% end\n";
  const auto r = parse(header + "\x01\x80");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.header->encoding, RawEncoding::kEvt3);
  EXPECT_EQ(r.header->geometry, (Geometry{1280, 720}));
  EXPECT_EQ(r.header->data_offset, header.size());
  EXPECT_TRUE(r.header->has_end_marker);
  EXPECT_EQ(r.header->system_id, 49);
  EXPECT_EQ(r.header->fields.size(), 6u);
}

TEST(RawHeader, GivenOldHeaderWithoutEndWhenParsedThenDataStartsAtFirstNonHeaderLine) {
  const std::string header = "% Date 2020-09-25 07:48:29\n% evt 3.0\n% system_ID 48\n";
  const auto r = parse(header + "\x2d\x8b\x00\x60");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.header->data_offset, header.size());
  EXPECT_FALSE(r.header->has_end_marker);
  EXPECT_EQ(r.header->geometry, (Geometry{1280, 720}));
}

TEST(RawHeader, GivenSystemId21AndEvt2WhenParsedThen640x480Evt2) {
  const auto r = parse("% evt 2.0\n% system_ID 21\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.header->encoding, RawEncoding::kEvt2);
  EXPECT_EQ(r.header->geometry, (Geometry{640, 480}));
}

TEST(RawHeader, GivenOnlySystemIdWhenParsedThenEncodingAndGeometryFromIt) {
  const auto r = parse("% system_ID 21\n% end\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.header->encoding, RawEncoding::kEvt2);
}

TEST(RawHeader, GivenGeometryLineAndFormatWithoutSizeWhenParsedThenGeometryLineUsed) {
  const auto r = parse("% format EVT3\n% geometry 320x320\n% end\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.header->geometry, (Geometry{320, 320}));
}

TEST(RawHeader, GivenFormatSizeAndGeometryLineWhenParsedThenFormatWins) {
  const auto r = parse("% geometry 320x320\n% format EVT3;height=720;width=1280\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.header->geometry, (Geometry{1280, 720}));
}

TEST(RawHeader, GivenCrlfLineEndsWhenParsedThenAccepted) {
  const auto r = parse("% evt 3.0\r\n% geometry 640x480\r\n% end\r\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.header->geometry, (Geometry{640, 480}));
}

TEST(RawHeader, GivenNoEncodingInformationWhenParsedThenUnknownGeometryIsNotTheError) {
  const auto r = parse("% evt 3.0\n% end\n");
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.header->geometry.known());  // the caller must supply one
}

TEST(RawHeader, GivenNoHeaderWhenParsedThenErrorAtOffsetZero) {
  const auto r = parse("\x2d\x8b\x00\x60");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error_offset, 0u);
  EXPECT_NE(r.error.find("no RAW header"), std::string::npos);
  EXPECT_FALSE(ed::parse_raw_header({}).ok());
}

TEST(RawHeader, GivenUnknownFormatWhenParsedThenErrorNamesItAndItsLineOffset) {
  const auto r = parse("% evt 3.0\n% format EVT21;height=720;width=1280\n% end\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error_offset, 10u);
  EXPECT_NE(r.error.find("EVT21"), std::string::npos);
  const auto v = parse("% evt 4.0\n");
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error.find("4.0"), std::string::npos);
}

TEST(RawHeader, GivenNoEncodingAtAllWhenParsedThenError) {
  const auto r = parse("% Date today\n% serial_number 7\n% end\n");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("no encoding"), std::string::npos);
}

TEST(RawHeader, GivenBinaryGarbageInsideHeaderLineWhenParsedThenErrorAtTheByte) {
  const auto r = parse(std::string("% evt 3.0\n% plugin\x01\x02name x\n"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error_offset, 18u);
}

TEST(RawHeader, GivenHeaderLineWithoutLineEndWhenParsedThenTruncatedHeaderError) {
  const auto r = parse("% evt 3.0\n% format EVT3;hei");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error_offset, 10u);
}

TEST(RawHeader, GivenContradictoryEvtAndFormatWhenParsedThenError) {
  const auto r = parse("% format EVT3;height=720;width=1280\n% evt 2.0\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error_offset, 36u);
}

TEST(RawHeader, GivenMalformedGeometryOrSizesWhenParsedThenErrors) {
  EXPECT_FALSE(parse("% evt 3.0\n% geometry 1280by720\n").ok());
  EXPECT_FALSE(parse("% format EVT3;height=x;width=1280\n").ok());
  EXPECT_FALSE(parse("% format EVT3;height=720;width=4096\n").ok());  // beyond 11 bits
  EXPECT_FALSE(parse("% evt 3.0\n% system_ID forty\n").ok());
}

TEST(RawHeader, GivenMadeHeaderWhenParsedThenRoundTrips) {
  const std::string h = ed::make_raw_header(RawEncoding::kEvt3, {1280, 720}, {{"origin", "sim"}});
  EXPECT_NE(h.find("% format EVT3;height=720;width=1280\n"), std::string::npos);
  const auto r = parse(h);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.header->geometry, (Geometry{1280, 720}));
  EXPECT_EQ(r.header->data_offset, h.size());
  EXPECT_TRUE(r.header->has_end_marker);
  const auto r2 = parse(ed::make_raw_header(RawEncoding::kEvt2, {640, 480}));
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(r2.header->encoding, RawEncoding::kEvt2);
}

}  // namespace
