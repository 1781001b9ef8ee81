#include "mmeloc/event_driver/decode_counters.hpp"

#include <string>

namespace mmeloc::event_driver {

std::string_view to_string(DecodeIssue issue) {
  switch (issue) {
    case DecodeIssue::kOutOfBounds:
      return "out_of_bounds";
    case DecodeIssue::kTimeBackwards:
      return "time_backwards";
    case DecodeIssue::kUnknownWord:
      return "unknown_word";
    case DecodeIssue::kNoTimeBase:
      return "no_time_base";
    case DecodeIssue::kTruncatedWord:
      return "truncated_word";
    case DecodeIssue::kMalformedLine:
      return "malformed_line";
  }
  return "unknown_issue";
}

std::uint64_t DecodeCounters::total_issues() const {
  std::uint64_t total = 0;
  for (const auto& rec : issues) total += rec.count;
  return total;
}

void DecodeCounters::record(DecodeIssue kind, std::uint64_t byte_offset, std::uint64_t n,
                            std::uint64_t line) {
  auto& rec = issues[static_cast<std::size_t>(kind)];
  rec.count += n;
  if (rec.locations < IssueRecord::kMaxLocations) {
    rec.offsets[rec.locations] = byte_offset;
    rec.lines[rec.locations] = line;
    ++rec.locations;
  }
  if (observer) observer(IssueEvent{kind, byte_offset, n, line});
}

std::string DecodeCounters::describe_issues() const {
  std::string out;
  for (std::size_t k = 0; k < kDecodeIssueKinds; ++k) {
    const auto& rec = issues[k];
    if (rec.count == 0) continue;
    out += to_string(static_cast<DecodeIssue>(k));
    out += ' ';
    out += std::to_string(rec.count);
    out += " at";
    for (std::size_t i = 0; i < rec.locations; ++i) {
      out += " byte ";
      out += std::to_string(rec.offsets[i]);
      if (rec.lines[i] != 0) {
        out += " (line ";
        out += std::to_string(rec.lines[i]);
        out += ')';
      }
      if (i + 1 < rec.locations) out += ',';
    }
    if (rec.count > rec.locations) out += ", ...";
    out += '\n';
  }
  return out;
}

}  // namespace mmeloc::event_driver
