/// @file
/// Reader of Prophesee's legacy DAT files (CD events, version 2): `% ` header lines, one byte
/// event type, one byte event size (8), then records of uint32 t [us] and uint32 w (little-endian)
/// with x = w & 0x3FFF, y = (w >> 14) & 0x3FFF, p = w >> 28.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mmeloc/event_driver/decode_counters.hpp"
#include "mmeloc/event_driver/decoder_options.hpp"
#include "mmeloc/event_driver/event.hpp"

namespace mmeloc::event_driver {

/// What a DAT header says.
struct DatHeader {
  int version = 0;              ///< `% Version N`; only 2 is supported
  std::uint8_t event_type = 0;  ///< 0 (Event2D) or 12 (EventCD), same record layout
  std::uint8_t event_size = 0;  ///< [byte] per record; always 8
  Geometry geometry{};          ///< from `% Width` / `% Height` if present, else unknown
  std::size_t data_offset = 0;  ///< [byte] first record
};

struct DatHeaderResult {
  std::optional<DatHeader> header;
  std::string error;  ///< with the byte offset, on failure
  std::size_t error_offset = 0;
  bool unsupported = false;  ///< the header is readable but names a version or type not supported
  [[nodiscard]] bool ok() const { return header.has_value(); }
};

/// Parses the header at the start of @p bytes (at least the first 64 KiB, or the whole file).
/// Never throws.
[[nodiscard]] DatHeaderResult parse_dat_header(std::span<const std::uint8_t> bytes);

/// True if @p bytes start like a DAT file (header lines mentioning a DAT version or Prophesee's
/// "Data file containing" banner), used by the file sniffer.
[[nodiscard]] bool looks_like_dat(std::span<const std::uint8_t> bytes);

/// Push decoder of the DAT records (give it the bytes after DatHeader::data_offset). The 32-bit
/// time is unrolled when it falls back by more than 2^31 us (a wrap after 71 minutes).
/// A polarity nibble above 1 is counted as kUnknownWord and the record dropped.
class DatDecoder {
 public:
  explicit DatDecoder(const DecoderOptions& options);
  template <EventSink S>
  void decode(const std::uint8_t* data, std::size_t size, S& sink);
  template <EventSink S>
  void finish(S& sink);
  [[nodiscard]] const DecodeCounters& counters() const { return counters_; }
  [[nodiscard]] const DecoderOptions& options() const { return options_; }

 private:
  template <EventSink S>
  void record(const std::uint8_t* r, std::uint64_t offset, S& sink);
  template <EventSink S>
  void flush(S& sink);

  DecoderOptions options_;
  std::vector<Event> batch_;
  DecodeCounters counters_;
  std::uint64_t position_ = 0;
  std::uint8_t pending_[8] = {};
  std::size_t n_pending_ = 0;
  std::int64_t epoch_us_ = 0;
  std::uint32_t last_raw_t_ = 0;
  std::int64_t last_t_us_ = 0;
  bool started_ = false;
};

inline DatDecoder::DatDecoder(const DecoderOptions& options) : options_(options) {
  counters_.observer = options.on_issue;
  if (options.batch_events == 0) throw std::invalid_argument("DatDecoder: batch_events is 0");
  batch_.reserve(options.batch_events);
}

template <EventSink S>
void DatDecoder::flush(S& sink) {
  if (batch_.empty()) return;
  sink.on_events(std::span<const Event>(batch_));
  counters_.events += batch_.size();
  batch_.clear();
}

template <EventSink S>
void DatDecoder::record(const std::uint8_t* r, std::uint64_t offset, S& sink) {
  auto u32 = [](const std::uint8_t* b) {
    return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
           (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
  };
  const std::uint32_t raw_t = u32(r);
  const std::uint32_t w = u32(r + 4);
  if (started_ && raw_t < last_raw_t_ && last_raw_t_ - raw_t > (1U << 31)) {
    epoch_us_ += std::int64_t{1} << 32;
  }
  const std::int64_t t = epoch_us_ + raw_t;
  if (started_ && t + options_.backwards_tolerance_us < last_t_us_) {
    counters_.record(DecodeIssue::kTimeBackwards, offset);
  }
  started_ = true;
  last_raw_t_ = raw_t;
  last_t_us_ = t;
  const std::uint32_t x = w & 0x3FFF;
  const std::uint32_t y = (w >> 14) & 0x3FFF;
  const std::uint32_t p = w >> 28;
  if (p > 1) {
    counters_.record(DecodeIssue::kUnknownWord, offset);
    return;
  }
  const Geometry& g = options_.geometry;
  if (g.known() && (x >= g.width || y >= g.height)) {
    counters_.record(DecodeIssue::kOutOfBounds, offset);
    return;
  }
  batch_.push_back(Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                         static_cast<std::uint8_t>(p)});
  counters_.on_events += p;
  if (batch_.size() >= options_.batch_events) flush(sink);
}

template <EventSink S>
void DatDecoder::decode(const std::uint8_t* data, std::size_t size, S& sink) {
  if (size == 0) return;
  if (data == nullptr) throw std::invalid_argument("DatDecoder::decode: null data");
  const std::uint64_t base = options_.base_offset;
  if (n_pending_ > 0) {
    while (n_pending_ < 8 && size > 0) {
      pending_[n_pending_++] = *data++;
      --size;
    }
    if (n_pending_ < 8) return;
    record(pending_, base + position_, sink);
    position_ += 8;
    n_pending_ = 0;
  }
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) record(data + i, base + position_ + i, sink);
  position_ += i;
  for (; i < size; ++i) pending_[n_pending_++] = data[i];
}

template <EventSink S>
void DatDecoder::finish(S& sink) {
  if (n_pending_ > 0) {
    counters_.record(DecodeIssue::kTruncatedWord, options_.base_offset + position_);
    position_ += n_pending_;
    n_pending_ = 0;
  }
  flush(sink);
}

}  // namespace mmeloc::event_driver
