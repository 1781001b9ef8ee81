#include "issue_log.hpp"

#include <utility>

namespace mmeloc::event_driver {

std::string describe(const IssueEvent& issue) {
  std::string s(to_string(issue.kind));
  s += " at byte " + std::to_string(issue.byte_offset);
  if (issue.line != 0) s += " (line " + std::to_string(issue.line) + ")";
  if (issue.count > 1) s += " (" + std::to_string(issue.count) + " events)";
  return s;
}

IssueLog::IssueLog(Params params, Sink sink) : params_(params), sink_(std::move(sink)) {}

void IssueLog::on_issue(const IssueEvent& issue, std::int64_t now_ns) {
  Kind& k = kinds_[static_cast<std::size_t>(issue.kind)];
  k.total += issue.count;
  if (!k.window_open || now_ns - k.window_start_ns >= params_.interval_ns) {
    summarise(issue.kind, k);
    k.window_open = true;
    k.window_start_ns = now_ns;
    k.window_lines = 0;
  }
  if (k.window_lines < params_.burst) {
    ++k.window_lines;
    emit("decode issue: " + describe(issue));
    return;
  }
  if (k.suppressed == 0) k.first_offset = issue.byte_offset;
  k.last_offset = issue.byte_offset;
  k.suppressed += issue.count;
}

void IssueLog::flush() {
  for (std::size_t i = 0; i < kinds_.size(); ++i) summarise(static_cast<DecodeIssue>(i), kinds_[i]);
}

void IssueLog::summarise(DecodeIssue kind, Kind& k) {
  if (k.suppressed == 0) return;
  emit("decode issue: " + std::string(to_string(kind)) + ": " + std::to_string(k.suppressed) +
       " more between bytes " + std::to_string(k.first_offset) + " and " +
       std::to_string(k.last_offset) + " not logged one by one (" + std::to_string(k.total) +
       " so far)");
  k.suppressed = 0;
}

void IssueLog::emit(const std::string& line) {
  ++lines_;
  if (sink_) sink_(line);
}

std::uint64_t IssueLog::count(DecodeIssue kind) const {
  return kinds_[static_cast<std::size_t>(kind)].total;
}

std::uint64_t IssueLog::pending(DecodeIssue kind) const {
  return kinds_[static_cast<std::size_t>(kind)].suppressed;
}

}  // namespace mmeloc::event_driver
