#pragma once
// Decode defects to the log: one line per defect with its byte offset, at most `burst` lines per
// kind and interval; the rest are counted and summarised in one line per kind once the interval
// has passed (or at flush()). The counts are exact whatever is logged. DDS-free; the caller gives
// the clock, so the rate limit is deterministic under test.

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "mmeloc/event_driver/decode_counters.hpp"

namespace mmeloc::event_driver {

class IssueLog {
 public:
  struct Params {
    std::uint32_t burst = 10;                  ///< lines per kind per interval
    std::int64_t interval_ns = 1'000'000'000;  ///< [ns]
  };
  using Sink = std::function<void(const std::string& line)>;

  IssueLog(Params params, Sink sink);

  /// One defect met at `now_ns` (monotonic).
  void on_issue(const IssueEvent& issue, std::int64_t now_ns);
  /// Summarises the suppressed defects of every kind (call at the end of the stream).
  void flush();

  /// Sum of IssueEvent::count of every defect of `kind` seen.
  [[nodiscard]] std::uint64_t count(DecodeIssue kind) const;
  /// Defects of `kind` neither logged one by one nor summarised yet.
  [[nodiscard]] std::uint64_t pending(DecodeIssue kind) const;
  /// Lines given to the sink.
  [[nodiscard]] std::uint64_t lines() const { return lines_; }

 private:
  struct Kind {
    std::uint64_t total = 0;
    std::uint32_t window_lines = 0;
    std::int64_t window_start_ns = 0;
    bool window_open = false;
    std::uint64_t suppressed = 0;  // defects (sum of counts) since the last summary
    std::uint64_t first_offset = 0, last_offset = 0;
  };
  void summarise(DecodeIssue kind, Kind& k);
  void emit(const std::string& line);

  Params params_;
  Sink sink_;
  std::array<Kind, kDecodeIssueKinds> kinds_{};
  std::uint64_t lines_ = 0;
};

/// "out_of_bounds at byte 172" (+ " (line 3)" for text, + " (5 events)" for a count above 1).
std::string describe(const IssueEvent& issue);

}  // namespace mmeloc::event_driver
