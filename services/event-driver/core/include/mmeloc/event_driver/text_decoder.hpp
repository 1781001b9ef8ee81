/// @file
/// Reader of text event lists: one `t x y p` per line (t in integer microseconds, p 0 or 1),
/// separated by spaces, tabs or commas; blank lines and lines starting with '#' are skipped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mmeloc/event_driver/decode_counters.hpp"
#include "mmeloc/event_driver/decoder_options.hpp"
#include "mmeloc/event_driver/event.hpp"

namespace mmeloc::event_driver {

/// Push decoder for text events. Malformed lines are counted as kMalformedLine with their line
/// number and skipped; a `# geometry WxH` comment before the first event sets the geometry when
/// the options leave it unknown. Lines longer than kMaxLineBytes are malformed (memory stays
/// bounded).
class TextDecoder {
 public:
  static constexpr std::size_t kMaxLineBytes = 4096;

  explicit TextDecoder(const DecoderOptions& options);
  template <EventSink S>
  void decode(const std::uint8_t* data, std::size_t size, S& sink);
  /// Parses a last line without a line end, and delivers the batch.
  template <EventSink S>
  void finish(S& sink);
  [[nodiscard]] const DecodeCounters& counters() const { return counters_; }
  [[nodiscard]] const DecoderOptions& options() const { return options_; }
  /// Geometry in force (from the options or a `# geometry` comment).
  [[nodiscard]] Geometry geometry() const { return options_.geometry; }
  /// Lines seen so far (complete ones).
  [[nodiscard]] std::uint64_t lines() const { return line_number_; }

 private:
  // Parses one complete line (without its line end) and appends an event to the batch if valid.
  void parse_line(std::string_view line, std::uint64_t offset, std::uint64_t line_number);
  template <EventSink S>
  void flush(S& sink);

  DecoderOptions options_;
  std::vector<Event> batch_;
  DecodeCounters counters_;
  std::string partial_;            // bytes of the current, unfinished line
  bool overlong_ = false;          // current line exceeded kMaxLineBytes
  std::uint64_t line_offset_ = 0;  // [byte] start of the current line
  std::uint64_t position_ = 0;     // [byte] bytes consumed
  std::uint64_t line_number_ = 0;  // complete lines
  std::int64_t last_t_us_ = 0;
  bool started_ = false;
};

template <EventSink S>
void TextDecoder::flush(S& sink) {
  if (batch_.empty()) return;
  sink.on_events(std::span<const Event>(batch_));
  counters_.events += batch_.size();
  batch_.clear();
}

template <EventSink S>
void TextDecoder::decode(const std::uint8_t* data, std::size_t size, S& sink) {
  if (size == 0) return;
  if (data == nullptr) throw std::invalid_argument("TextDecoder::decode: null data");
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    const std::string_view piece = text.substr(start, end - start);
    if (!overlong_) {
      if (partial_.size() + piece.size() > kMaxLineBytes) {
        overlong_ = true;
        partial_.clear();
      } else {
        partial_.append(piece);
      }
    }
    if (nl == std::string_view::npos) break;
    ++line_number_;
    const std::uint64_t base = options_.base_offset;
    if (overlong_) {
      counters_.record(DecodeIssue::kMalformedLine, base + line_offset_, 1, line_number_);
    } else {
      parse_line(partial_, base + line_offset_, line_number_);
    }
    partial_.clear();
    overlong_ = false;
    line_offset_ = position_ + nl + 1;
    if (batch_.size() >= options_.batch_events) flush(sink);
    start = nl + 1;
  }
  position_ += size;
}

template <EventSink S>
void TextDecoder::finish(S& sink) {
  if (!partial_.empty() || overlong_) {
    ++line_number_;
    if (overlong_) {
      counters_.record(DecodeIssue::kMalformedLine, options_.base_offset + line_offset_, 1,
                       line_number_);
    } else {
      parse_line(partial_, options_.base_offset + line_offset_, line_number_);
    }
    partial_.clear();
    overlong_ = false;
    line_offset_ = position_;
  }
  flush(sink);
}

}  // namespace mmeloc::event_driver
