/// @file
/// Counters every decoder keeps: what it emitted, and each kind of defect it met in the data with
/// the location of the first few, so a bad recording can be inspected with a hex dump.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace mmeloc::event_driver {

/// Kinds of defects found in decoded data. Decoders never throw on data: they count these instead.
enum class DecodeIssue : std::uint8_t {
  kOutOfBounds,    ///< event coordinates outside the sensor geometry (event dropped)
  kTimeBackwards,  ///< time base moved backwards by more than the tolerance (events kept)
  kUnknownWord,    ///< word type not defined by the format, or an invalid record (skipped)
  kNoTimeBase,     ///< event or trigger before the first time-high word (dropped)
  kTruncatedWord,  ///< stream ended inside a word or record (the partial word is dropped)
  kMalformedLine,  ///< text input: a line that is not `t x y p` (skipped)
};
inline constexpr std::size_t kDecodeIssueKinds = 6;

/// Stable snake_case name of an issue kind, as printed by the info tool.
[[nodiscard]] std::string_view to_string(DecodeIssue issue);

/// Count and first locations of one kind of defect.
struct IssueRecord {
  static constexpr std::size_t kMaxLocations = 4;
  std::uint64_t count = 0;                             ///< number of affected events or words
  std::array<std::uint64_t, kMaxLocations> offsets{};  ///< [byte] file offset of the word/line
  std::array<std::uint64_t, kMaxLocations> lines{};    ///< 1-based line number (text), else 0
  std::size_t locations = 0;                           ///< how many of offsets/lines are filled
};

/// One defect as the decoder meets it, for callers that log every defect with its location.
struct IssueEvent {
  DecodeIssue kind = DecodeIssue::kUnknownWord;
  std::uint64_t byte_offset = 0;  ///< [byte] file offset of the word/line
  std::uint64_t count = 1;        ///< affected events or words (a vector word may drop several)
  std::uint64_t line = 0;         ///< 1-based line number (text), else 0
};
/// Called by DecodeCounters::record() for every defect, on the decoding thread.
using IssueObserver = std::function<void(const IssueEvent&)>;

/// Output and defect counters of one decoder run.
struct DecodeCounters {
  std::uint64_t events = 0;     ///< CD events delivered to the sink
  std::uint64_t on_events = 0;  ///< of which polarity 1
  std::uint64_t triggers = 0;   ///< trigger events delivered
  std::array<IssueRecord, kDecodeIssueKinds> issues{};
  /// If set, told of every record() (decoders copy DecoderOptions::on_issue here).
  IssueObserver observer;

  [[nodiscard]] std::uint64_t off_events() const { return events - on_events; }
  [[nodiscard]] const IssueRecord& issue(DecodeIssue kind) const {
    return issues[static_cast<std::size_t>(kind)];
  }
  [[nodiscard]] std::uint64_t count(DecodeIssue kind) const { return issue(kind).count; }
  /// Sum of all issue counts; zero means the data decoded cleanly.
  [[nodiscard]] std::uint64_t total_issues() const;
  /// Adds @p n to the count of @p kind and remembers the location if fewer than kMaxLocations are
  /// stored, then tells the observer. Out of line and rarely called: it sits off the decoders'
  /// hot paths.
  void record(DecodeIssue kind, std::uint64_t byte_offset, std::uint64_t n = 1,
              std::uint64_t line = 0);
  /// One line per issue kind with a non-zero count, e.g.
  /// `out_of_bounds 3 at offsets 172 190 (byte)`; empty when clean.
  [[nodiscard]] std::string describe_issues() const;
};

}  // namespace mmeloc::event_driver
