// FileSource: format sniffing and bad files (missing, empty, garbage, unknown format, truncated,
// coordinates outside the sensor, time going backwards): clear errors or counted defects.
#include <gtest/gtest.h>

#include "codec_test_util.hpp"
#include "event_generator.hpp"
#include "mmeloc/event_driver/evt_encoders.hpp"
#include "mmeloc/event_driver/file_source.hpp"

namespace {

using namespace codec_test;
using ed::DecodeIssue;
using ed::FileFormat;
using ed::FileSource;

struct Result {
  VectorSink sink;
  ed::DecodeCounters counters;
  ed::FileSourceInfo info;
};

Result read(const std::filesystem::path& path, const ed::FileSourceOptions& o = {}) {
  auto opened = FileSource::open(path.string(), o);
  Result r;
  EXPECT_TRUE(opened.source) << opened.error;
  if (!opened.source) return r;
  opened.source->read_all(r.sink);
  EXPECT_TRUE(opened.source->io_error().empty());
  r.counters = opened.source->counters();
  r.info = opened.source->info();
  return r;
}

std::string open_error(const std::filesystem::path& path, const ed::FileSourceOptions& o = {}) {
  auto opened = FileSource::open(path.string(), o);
  EXPECT_FALSE(opened.source);
  return opened.error;
}

std::vector<std::uint8_t> small_evt3() {
  return words16({0x8001, 0x6002, 0x0003, 0x2804, 0x3010, 0x4FFF, 0xA101});
}

TEST(FileSource, GivenRawEvt3FileWhenOpenedThenSniffedAndDecoded) {
  TempDir tmp;
  const auto header = ed::make_raw_header(ed::RawEncoding::kEvt3, {1280, 720});
  const auto p = tmp.write("a.raw", concat(bytes_of(header), small_evt3()));
  const auto r = read(p);
  EXPECT_EQ(r.info.format, FileFormat::kEvt3);
  EXPECT_EQ(r.info.data_offset, header.size());
  EXPECT_EQ(r.sink.events.size(), 13u);
  EXPECT_EQ(r.sink.triggers.size(), 1u);
  EXPECT_EQ(r.counters.total_issues(), 0u);
}

TEST(FileSource, GivenTinyChunksWhenReadThenSameAsDefaultChunks) {
  TempDir tmp;
  GeneratorParams g;
  g.events = 5000;
  std::vector<ed::Event> events;
  generate(9, g, events);
  const auto p = tmp.path("b.raw");
  ed::write_evt3_file(p.string(), {1280, 720}, events);
  ed::FileSourceOptions o;
  o.chunk_bytes = 7;
  o.batch_events = 3;
  const auto r = read(p, o);
  EXPECT_EQ(r.sink.events, events);
}

TEST(FileSource, GivenBareEvt3WithoutFormatWhenOpenedThenErrorAsksForFormatAndGeometry) {
  TempDir tmp;
  const auto p = tmp.write("bare.evt3", small_evt3());
  EXPECT_NE(open_error(p).find("unrecognised format"), std::string::npos);
  ed::FileSourceOptions o;
  o.format = FileFormat::kEvt3;
  EXPECT_NE(open_error(p, o).find("geometry unknown"), std::string::npos);
  o.geometry = ed::Geometry{1280, 720};
  const auto r = read(p, o);
  EXPECT_EQ(r.sink.events.size(), 13u);
  EXPECT_FALSE(r.info.has_raw_header);
}

TEST(FileSource, GivenForcedFormatContradictingHeaderWhenOpenedThenError) {
  TempDir tmp;
  const auto header = ed::make_raw_header(ed::RawEncoding::kEvt3, {1280, 720});
  const auto p = tmp.write("a.raw", concat(bytes_of(header), small_evt3()));
  ed::FileSourceOptions o;
  o.format = FileFormat::kEvt2;
  EXPECT_NE(open_error(p, o).find("says evt3"), std::string::npos);
}

TEST(FileSource, GivenMissingEmptyOrDirectoryPathWhenOpenedThenClearErrors) {
  TempDir tmp;
  EXPECT_NE(open_error(tmp.path("nope.raw")).find("cannot open"), std::string::npos);
  EXPECT_NE(open_error(tmp.write("empty.raw", std::string())).find("empty"), std::string::npos);
  EXPECT_NE(open_error(tmp.path("")).find("directory"), std::string::npos);
}

TEST(FileSource, GivenGarbageHeaderWhenOpenedThenErrorWithOffset) {
  TempDir tmp;
  const auto p = tmp.write("g.raw", std::string("% evt 3.0\n% geometry 1280x720\n% \x07\x01zz\n"));
  const auto e = open_error(p);
  EXPECT_NE(e.find("garbage"), std::string::npos);
  EXPECT_NE(e.find("at byte 32"), std::string::npos);
}

TEST(FileSource, GivenUnknownFormatWhenOpenedThenErrorNamesIt) {
  TempDir tmp;
  const auto p = tmp.write("u.raw", std::string("% format HISTO3D;height=720;width=1280\n% end\n"));
  EXPECT_NE(open_error(p).find("HISTO3D"), std::string::npos);
}

TEST(FileSource, GivenBinaryJunkWhenOpenedThenUnrecognised) {
  TempDir tmp;
  const auto p = tmp.write("j.bin", std::vector<std::uint8_t>{0x00, 0xFF, 0x13, 0x37, 0x80});
  EXPECT_NE(open_error(p).find("unrecognised"), std::string::npos);
}

TEST(FileSource, GivenTruncatedRawFileWhenReadThenTruncatedWordAtLastByte) {
  TempDir tmp;
  const auto header = ed::make_raw_header(ed::RawEncoding::kEvt3, {1280, 720});
  auto bytes = concat(bytes_of(header), small_evt3());
  bytes.pop_back();  // cut in the middle of the trigger word
  const auto p = tmp.write("t.raw", bytes);
  const auto r = read(p);
  EXPECT_EQ(r.sink.events.size(), 13u);
  EXPECT_TRUE(r.sink.triggers.empty());
  EXPECT_EQ(r.counters.count(DecodeIssue::kTruncatedWord), 1u);
  EXPECT_EQ(r.counters.issue(DecodeIssue::kTruncatedWord).offsets[0], bytes.size() - 1);
}

TEST(FileSource, GivenCoordinatesOutsideDeclaredSensorWhenReadThenDroppedWithFileOffsets) {
  TempDir tmp;
  // The header says 640x480; row 700 and column 1000 are outside it.
  const auto header = ed::make_raw_header(ed::RawEncoding::kEvt3, {640, 480});
  const auto body = words16({0x8000, 0x6000, 0x0000 | 700, 0x2001, 0x0001, 0x2000 | 1000, 0x2001});
  const auto p = tmp.write("o.raw", concat(bytes_of(header), body));
  const auto r = read(p);
  EXPECT_EQ(r.sink.events.size(), 1u);
  const auto& rec = r.counters.issue(DecodeIssue::kOutOfBounds);
  EXPECT_EQ(rec.count, 2u);
  EXPECT_EQ(rec.offsets[0], header.size() + 6);
  EXPECT_EQ(rec.offsets[1], header.size() + 10);
}

TEST(FileSource, GivenTimeJumpingBackWhenReadThenCountedWithFileOffset) {
  TempDir tmp;
  const auto header = ed::make_raw_header(ed::RawEncoding::kEvt3, {640, 480});
  const auto body = words16({0x8100, 0x6000, 0x0001, 0x2001, 0x8080, 0x6000, 0x2002});
  const auto p = tmp.write("b.raw", concat(bytes_of(header), body));
  const auto r = read(p);
  EXPECT_EQ(r.sink.events.size(), 2u);
  EXPECT_EQ(r.counters.count(DecodeIssue::kTimeBackwards), 1u);
  EXPECT_EQ(r.counters.issue(DecodeIssue::kTimeBackwards).offsets[0], header.size() + 8);
}

TEST(FileSource, GivenTextFileWhenOpenedThenSniffedAsTextWithCommentGeometry) {
  TempDir tmp;
  const auto p = tmp.write("e.txt", std::string("# geometry 320x240\n1 2 3 1\n2 400 3 0\n"));
  auto opened = FileSource::open(p.string());
  ASSERT_TRUE(opened.source) << opened.error;
  EXPECT_EQ(opened.source->info().format, FileFormat::kText);
  VectorSink sink;
  opened.source->read_all(sink);
  EXPECT_EQ(sink.events.size(), 1u);
  EXPECT_EQ(opened.source->geometry(), (ed::Geometry{320, 240}));
  EXPECT_EQ(opened.source->counters().count(DecodeIssue::kOutOfBounds), 1u);
}

TEST(FileSource, GivenDatFileWhenOpenedThenSniffedAsDat) {
  TempDir tmp;
  auto bytes = concat(bytes_of("% Data file containing Event2D events.\n% Version 2\n"), {0, 8});
  for (std::uint8_t i = 0; i < 8; ++i) bytes.push_back(i == 0 ? 5 : 0);  // t 5, x 0 y 0 p 0
  const auto p = tmp.write("s.dat", bytes);
  const auto r = read(p);
  EXPECT_EQ(r.info.format, FileFormat::kDat);
  ASSERT_EQ(r.sink.events.size(), 1u);
  EXPECT_EQ(r.sink.events[0], (ed::Event{5, 0, 0, 0}));
}

TEST(FileFormatNames, GivenNamesWhenParsedThenRoundTrip) {
  for (auto f : {FileFormat::kEvt3, FileFormat::kEvt2, FileFormat::kDat, FileFormat::kText}) {
    EXPECT_EQ(ed::parse_file_format(ed::to_string(f)), f);
  }
  EXPECT_FALSE(ed::parse_file_format("evt4"));
  EXPECT_EQ(ed::parse_geometry("1280x720"), (ed::Geometry{1280, 720}));
  EXPECT_FALSE(ed::parse_geometry("1280x"));
  EXPECT_FALSE(ed::parse_geometry("0x5"));
}

}  // namespace
