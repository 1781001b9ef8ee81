// What the event-driver node reports from a recording: every defect as it is counted (with its
// file offset), and why a file could not be opened, as a kind rather than only a message.
#include <gtest/gtest.h>

#include "codec_test_util.hpp"
#include "mmeloc/event_driver/file_source.hpp"
#include "mmeloc/event_driver/raw_header.hpp"

namespace {

using namespace codec_test;
using ed::DecodeIssue;
using ed::FileOpenError;
using ed::FileSource;

ed::FileSource::OpenResult open(const std::filesystem::path& p) {
  return FileSource::open(p.string());
}

TEST(IssueReporting, GivenAnObserverWhenDefectsAreMetThenEachIsToldWithItsFileOffset) {
  // GIVEN a 640x480 RAW file: an event before any TIME_HIGH (no_time_base), a row outside the
  // sensor (out_of_bounds), an undefined word type 0x9 (unknown_word), a dangling byte
  TempDir tmp;
  const auto header = ed::make_raw_header(ed::RawEncoding::kEvt3, {640, 480});
  auto body = words16({0x2005, 0x8000, 0x6000, 0x0000 | 700, 0x2001, 0x9123, 0x0001, 0x2002});
  body.push_back(0x55);
  const auto p = tmp.write("o.raw", concat(bytes_of(header), body));
  std::vector<ed::IssueEvent> told;
  ed::FileSourceOptions o;
  o.on_issue = [&](const ed::IssueEvent& e) { told.push_back(e); };
  auto opened = FileSource::open(p.string(), o);
  ASSERT_TRUE(opened.source) << opened.error;
  // WHEN it is read
  VectorSink sink;
  opened.source->read_all(sink);
  // THEN the observer heard of each, in stream order, at the byte of its word
  const std::uint64_t h = header.size();
  ASSERT_EQ(told.size(), 4U);
  EXPECT_EQ(told[0].kind, DecodeIssue::kNoTimeBase);
  EXPECT_EQ(told[0].byte_offset, h + 0);
  EXPECT_EQ(told[1].kind, DecodeIssue::kOutOfBounds);
  EXPECT_EQ(told[1].byte_offset, h + 8);
  EXPECT_EQ(told[2].kind, DecodeIssue::kUnknownWord);
  EXPECT_EQ(told[2].byte_offset, h + 10);
  EXPECT_EQ(told[3].kind, DecodeIssue::kTruncatedWord);
  EXPECT_EQ(told[3].byte_offset, h + 16);
  // AND the counters agree with what was told
  EXPECT_EQ(opened.source->counters().total_issues(), 4U);
  EXPECT_EQ(sink.events.size(), 1U);  // the event at row 1, column 2
}

TEST(IssueReporting, GivenFilesThatCannotBeDecodedWhenOpenedThenTheKindIsNamed) {
  TempDir tmp;
  EXPECT_EQ(open(tmp.path("missing.raw")).kind, FileOpenError::kUnreadable);
  EXPECT_EQ(open(tmp.write("empty.raw", std::string())).kind, FileOpenError::kEmpty);
  EXPECT_EQ(open(tmp.write("junk.bin", std::vector<std::uint8_t>{0x00, 0xFF, 0x13})).kind,
            FileOpenError::kUnknownFormat);
  EXPECT_EQ(
      open(tmp.write("u.raw", std::string("% format HISTO3D;height=720;width=1280\n% end\n"))).kind,
      FileOpenError::kUnknownFormat);
  EXPECT_EQ(open(tmp.write("v.raw", std::string("% evt 4.0\n% end\n"))).kind,
            FileOpenError::kUnknownFormat);
  const auto garbage =
      open(tmp.write("g.raw", std::string("% evt 3.0\n% geometry 1280x720\n% \x07\x01zz\n")));
  EXPECT_EQ(garbage.kind, FileOpenError::kBadHeader);
  EXPECT_EQ(garbage.error_offset, 32U);
  EXPECT_EQ(open(tmp.write("t.raw", std::string("% evt 3.0\n% geometry 1280x7"))).kind,
            FileOpenError::kBadHeader);  // the header line never ends: truncated
  EXPECT_EQ(open(tmp.write("n.raw", std::string("% evt 3.0\n% end\n") + std::string(8, '\0'))).kind,
            FileOpenError::kNoGeometry);
}

TEST(IssueReporting, OpenErrorNamesAreStable) {
  EXPECT_EQ(ed::to_string(FileOpenError::kBadHeader), "bad_header");
  EXPECT_EQ(ed::to_string(FileOpenError::kUnknownFormat), "unknown_format");
  EXPECT_EQ(ed::kFileOpenErrors.size(), 6U);
}

}  // namespace
