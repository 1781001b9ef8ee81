#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "issue_log.hpp"

namespace ed = mmeloc::event_driver;

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

ed::IssueEvent issue(ed::DecodeIssue kind, std::uint64_t offset, std::uint64_t count = 1) {
  return ed::IssueEvent{kind, offset, count, 0};
}

TEST(IssueLog, LogsEachDefectWithItsOffsetUpToTheBurst) {
  // GIVEN a log allowing 3 lines per kind per second
  std::vector<std::string> lines;
  ed::IssueLog log({.burst = 3, .interval_ns = kSecond},
                   [&](const std::string& l) { lines.push_back(l); });
  // WHEN two defects arrive
  log.on_issue(issue(ed::DecodeIssue::kOutOfBounds, 172), 0);
  log.on_issue(issue(ed::DecodeIssue::kUnknownWord, 190, 1), 10);
  // THEN each is one line naming its kind and byte offset
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0], "decode issue: out_of_bounds at byte 172");
  EXPECT_EQ(lines[1], "decode issue: unknown_word at byte 190");
}

TEST(IssueLog, SummarisesTheRestButCountsEveryDefect) {
  std::vector<std::string> lines;
  ed::IssueLog log({.burst = 2, .interval_ns = kSecond},
                   [&](const std::string& l) { lines.push_back(l); });
  // GIVEN 10 defects of one kind within a second, one of which dropped 4 events
  for (std::uint64_t i = 0; i < 9; ++i)
    log.on_issue(issue(ed::DecodeIssue::kOutOfBounds, 100 + 2 * i), 1000);
  log.on_issue(issue(ed::DecodeIssue::kOutOfBounds, 200, 4), 2000);
  // THEN 2 lines were written, the other 8 defects (11 events) wait for the summary
  EXPECT_EQ(lines.size(), 2U);
  EXPECT_EQ(log.count(ed::DecodeIssue::kOutOfBounds), 13U);  // 9 x 1 + 4
  EXPECT_EQ(log.pending(ed::DecodeIssue::kOutOfBounds), 11U);
  // WHEN a defect comes after the interval
  log.on_issue(issue(ed::DecodeIssue::kOutOfBounds, 300), 1000 + kSecond);
  // THEN the suppressed ones are summarised with their byte range and the new one is logged
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_EQ(lines[2],
            "decode issue: out_of_bounds: 11 more between bytes 104 and 200 not logged one by one "
            "(14 so far)");
  EXPECT_EQ(lines[3], "decode issue: out_of_bounds at byte 300");
  EXPECT_EQ(log.pending(ed::DecodeIssue::kOutOfBounds), 0U);
}

TEST(IssueLog, KindsHaveTheirOwnBudgetAndFlushSummarisesAll) {
  std::vector<std::string> lines;
  ed::IssueLog log({.burst = 1, .interval_ns = kSecond},
                   [&](const std::string& l) { lines.push_back(l); });
  log.on_issue(issue(ed::DecodeIssue::kOutOfBounds, 10), 0);
  log.on_issue(issue(ed::DecodeIssue::kOutOfBounds, 12), 0);
  log.on_issue(issue(ed::DecodeIssue::kTimeBackwards, 14), 0);  // its own budget: logged
  log.on_issue(issue(ed::DecodeIssue::kTimeBackwards, 16), 0);
  EXPECT_EQ(lines.size(), 2U);
  log.flush();
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_EQ(lines[2],
            "decode issue: out_of_bounds: 1 more between bytes 12 and 12 not logged one by one (2 "
            "so far)");
  EXPECT_EQ(lines[3],
            "decode issue: time_backwards: 1 more between bytes 16 and 16 not logged one by one (2 "
            "so far)");
  log.flush();  // nothing left
  EXPECT_EQ(lines.size(), 4U);
  EXPECT_EQ(log.lines(), 4U);
}

TEST(IssueLog, TextDefectsNameTheirLine) {
  EXPECT_EQ(ed::describe(ed::IssueEvent{ed::DecodeIssue::kMalformedLine, 57, 1, 3}),
            "malformed_line at byte 57 (line 3)");
}

}  // namespace
