/// @file
/// Streaming decoder for Prophesee EVT 2.0 (32-bit little-endian words, type in bits 31..28).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "mmeloc/event_driver/decode_counters.hpp"
#include "mmeloc/event_driver/decoder_options.hpp"
#include "mmeloc/event_driver/event.hpp"

namespace mmeloc::event_driver {

/// EVT 2.0 word types (bits 31..28 of each 32-bit word).
namespace evt2 {
inline constexpr std::uint32_t kCdOff = 0x0;       ///< t[5:0] 27..22, x 21..11, y 10..0
inline constexpr std::uint32_t kCdOn = 0x1;        ///< same layout
inline constexpr std::uint32_t kTimeHigh = 0x8;    ///< bits 27..0 = t[33:6]
inline constexpr std::uint32_t kExtTrigger = 0xA;  ///< t[5:0] 27..22, id 12..8, value bit 0
inline constexpr std::uint32_t kOthers = 0xE;      ///< vendor data
inline constexpr std::uint32_t kContinued = 0xF;   ///< vendor data
/// [us] Period of the 34-bit clock (about 4.8 hours).
inline constexpr std::int64_t kTimeLoopUs = std::int64_t{1} << 34;
/// A TIME_HIGH drop of more than half the 28-bit range is taken as a wrap: EVT 2.0 has no
/// documented threshold, and a recording that really jumps back by over 2.4 h does not exist.
inline constexpr std::uint32_t kWrapMinDrop = 1U << 27;
}  // namespace evt2

/// Push decoder for EVT 2.0, with the same contract as Evt3Decoder: arbitrary chunking, bounded
/// memory, no throwing on data, every defect counted with its file offset.
/// Time: t = epoch + (TIME_HIGH << 6) + t[5:0] of the event word.
class Evt2Decoder {
 public:
  /// @throws std::invalid_argument if the geometry exceeds 2048 (11-bit coordinates) or
  /// batch_events is zero.
  explicit Evt2Decoder(const DecoderOptions& options);

  template <EventSink S>
  void decode(const std::uint8_t* data, std::size_t size, S& sink);
  template <EventSink S>
  void decode(std::span<const std::uint8_t> bytes, S& sink) {
    decode(bytes.data(), bytes.size(), sink);
  }
  /// Delivers batched events; 1..3 dangling bytes count as one kTruncatedWord.
  template <EventSink S>
  void finish(S& sink);

  [[nodiscard]] const DecodeCounters& counters() const { return counters_; }
  [[nodiscard]] const DecoderOptions& options() const { return options_; }
  [[nodiscard]] std::uint64_t bytes_decoded() const { return position_; }

 private:
  template <EventSink S>
  void decode_words(const std::uint8_t* bytes, std::size_t n_words, S& sink);

  DecoderOptions options_;
  std::uint32_t width_;
  std::uint32_t height_;
  std::vector<Event> batch_;
  std::size_t batch_fill_ = 0;
  DecodeCounters counters_;
  std::uint64_t position_ = 0;
  std::uint8_t pending_[4] = {};
  std::size_t n_pending_ = 0;

  std::int64_t epoch_us_ = 0;
  std::int64_t time_high_us_ = 0;
  std::uint32_t last_time_high_ = 0;
  bool have_time_high_ = false;
};

inline Evt2Decoder::Evt2Decoder(const DecoderOptions& options) : options_(options) {
  counters_.observer = options.on_issue;
  if (options.geometry.width > 2048 || options.geometry.height > 2048) {
    throw std::invalid_argument("Evt2Decoder: geometry beyond the 11-bit coordinate range");
  }
  if (options.batch_events == 0) throw std::invalid_argument("Evt2Decoder: batch_events is 0");
  width_ = options.geometry.known() ? options.geometry.width : 2048;
  height_ = options.geometry.known() ? options.geometry.height : 2048;
  batch_.resize(options.batch_events);
}

template <EventSink S>
void Evt2Decoder::decode(const std::uint8_t* data, std::size_t size, S& sink) {
  if (size == 0) return;
  if (data == nullptr) throw std::invalid_argument("Evt2Decoder::decode: null data");
  if (n_pending_ > 0) {
    while (n_pending_ < 4 && size > 0) {
      pending_[n_pending_++] = *data++;
      --size;
      ++position_;
    }
    if (n_pending_ < 4) return;
    position_ -= 4;  // the word starts at its first pending byte
    n_pending_ = 0;
    decode_words(pending_, 1, sink);
  }
  const std::size_t n_words = size / 4;
  decode_words(data, n_words, sink);
  for (std::size_t i = n_words * 4; i < size; ++i) {
    pending_[n_pending_++] = data[i];
    ++position_;
  }
}

template <EventSink S>
void Evt2Decoder::finish(S& sink) {
  if (n_pending_ > 0) {
    counters_.record(DecodeIssue::kTruncatedWord, options_.base_offset + position_ - n_pending_);
    n_pending_ = 0;
  }
  if (batch_fill_ > 0) {
    sink.on_events(std::span<const Event>(batch_.data(), batch_fill_));
    counters_.events += batch_fill_;
    batch_fill_ = 0;
  }
}

template <EventSink S>
void Evt2Decoder::decode_words(const std::uint8_t* bytes, std::size_t n_words, S& sink) {
  Event* const begin = batch_.data();
  Event* out = begin + batch_fill_;
  Event* const full = begin + options_.batch_events;
  std::int64_t th_us = time_high_us_;
  bool timed = have_time_high_;
  std::uint64_t on = 0;
  const std::uint32_t width = width_;
  const std::uint32_t height = height_;
  const std::uint64_t pos0 = options_.base_offset + position_;
  auto offset_of = [&](std::size_t k) { return pos0 + 4 * k; };
  auto flush = [&] {
    sink.on_events(std::span<const Event>(begin, static_cast<std::size_t>(out - begin)));
    counters_.events += static_cast<std::uint64_t>(out - begin);
    out = begin;
  };

  for (std::size_t k = 0; k < n_words; ++k) {
    const std::uint32_t w = static_cast<std::uint32_t>(bytes[4 * k]) |
                            (static_cast<std::uint32_t>(bytes[4 * k + 1]) << 8) |
                            (static_cast<std::uint32_t>(bytes[4 * k + 2]) << 16) |
                            (static_cast<std::uint32_t>(bytes[4 * k + 3]) << 24);
    const std::uint32_t type = w >> 28;
    if (type <= evt2::kCdOn) {
      const std::uint32_t x = (w >> 11) & 0x7FF;
      const std::uint32_t y = w & 0x7FF;
      if (!timed) {
        counters_.record(DecodeIssue::kNoTimeBase, offset_of(k));
      } else if (x >= width || y >= height) {
        counters_.record(DecodeIssue::kOutOfBounds, offset_of(k));
      } else {
        *out++ = Event{th_us + ((w >> 22) & 0x3F), static_cast<std::uint16_t>(x),
                       static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(type)};
        on += type;
        if (out >= full) flush();
      }
      continue;
    }
    switch (type) {
      case evt2::kTimeHigh: {
        const std::uint32_t th = w & 0x0FFFFFFF;
        if (have_time_high_ && th < last_time_high_) {
          if (last_time_high_ - th >= evt2::kWrapMinDrop) {
            epoch_us_ += evt2::kTimeLoopUs;
          } else if ((static_cast<std::int64_t>(last_time_high_ - th) << 6) >
                     options_.backwards_tolerance_us) {
            counters_.record(DecodeIssue::kTimeBackwards, offset_of(k));
          }
        }
        have_time_high_ = true;
        timed = true;
        last_time_high_ = th;
        th_us = epoch_us_ + (static_cast<std::int64_t>(th) << 6);
        break;
      }
      case evt2::kExtTrigger: {
        if (!timed) {
          counters_.record(DecodeIssue::kNoTimeBase, offset_of(k));
          break;
        }
        if (out != begin) flush();
        sink.on_trigger(TriggerEvent{th_us + ((w >> 22) & 0x3F),
                                     static_cast<std::uint8_t>((w >> 8) & 0x1F),
                                     static_cast<std::uint8_t>(w & 1)});
        ++counters_.triggers;
        break;
      }
      case evt2::kOthers:
      case evt2::kContinued:
        break;
      default:
        counters_.record(DecodeIssue::kUnknownWord, offset_of(k));
        break;
    }
  }

  batch_fill_ = static_cast<std::size_t>(out - begin);
  counters_.on_events += on;
  time_high_us_ = th_us;
  position_ += 4 * n_words;
}

}  // namespace mmeloc::event_driver
