/// @file
/// Streaming decoder for Prophesee EVT 3.0 (16-bit little-endian words, type in bits 15..12).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <vector>

#include "mmeloc/event_driver/decode_counters.hpp"
#include "mmeloc/event_driver/decoder_options.hpp"
#include "mmeloc/event_driver/event.hpp"

namespace mmeloc::event_driver {

/// EVT 3.0 word types (bits 15..12 of each 16-bit word).
namespace evt3 {
inline constexpr std::uint16_t kAddrY = 0x0;        ///< bits 10..0 y, bit 11 master/slave
inline constexpr std::uint16_t kAddrX = 0x2;        ///< bit 11 polarity, bits 10..0 x: one event
inline constexpr std::uint16_t kVectBaseX = 0x3;    ///< bit 11 polarity, bits 10..0 base x
inline constexpr std::uint16_t kVect12 = 0x4;       ///< bits 11..0: event at base+i, base += 12
inline constexpr std::uint16_t kVect8 = 0x5;        ///< bits 7..0: event at base+i, base += 8
inline constexpr std::uint16_t kTimeLow = 0x6;      ///< bits 11..0 = t[11:0]
inline constexpr std::uint16_t kContinued4 = 0x7;   ///< bits 3..0 extra data
inline constexpr std::uint16_t kTimeHigh = 0x8;     ///< bits 11..0 = t[23:12]
inline constexpr std::uint16_t kExtTrigger = 0xA;   ///< bits 11..8 id, bit 0 value
inline constexpr std::uint16_t kOthers = 0xE;       ///< bits 11..0 subtype
inline constexpr std::uint16_t kContinued12 = 0xF;  ///< bits 11..0 data
/// [us] Period of the 24-bit sensor clock.
inline constexpr std::int64_t kTimeLoopUs = std::int64_t{1} << 24;
/// A TIME_HIGH that drops by at least this many steps (of 4096 us) is a wrap of the 24-bit clock,
/// not a jump back: the sensor sends TIME_HIGH at least every few milliseconds, so a genuine wrap
/// shows as 4095 -> 0 (or close); the 10-step margin is openeb's.
inline constexpr std::uint32_t kWrapMinDrop = 4095 - 10;
}  // namespace evt3

/// Push decoder for EVT 3.0. Feed it any chunking of the stream (words split across calls are
/// reassembled); it keeps the stream state (time, y, vector base) between calls and holds one
/// batch of events, so its memory does not grow with the input. It never throws on data: every
/// defect is counted in counters() with its file offset.
///
/// Time: t = epoch + (TIME_HIGH << 12) + TIME_LOW, where epoch advances by 2^24 us at each wrap of
/// TIME_HIGH. A TIME_HIGH with a new value clears TIME_LOW, one repeating the current value keeps
/// it (as openeb does: an event between the two words must not get the old low bits under the new
/// high ones, which would put it up to 4 ms in the future). The sensor follows TIME_HIGH with
/// TIME_LOW anyway, so this only matters for damaged streams. OTHERS, CONTINUED_4 and CONTINUED_12
/// carry no CD data and are skipped.
class Evt3Decoder {
 public:
  /// @throws std::invalid_argument if the geometry exceeds the 11-bit coordinate range (2048) or
  /// batch_events is zero.
  explicit Evt3Decoder(const DecoderOptions& options);

  /// Decodes @p size bytes; @p data may be null only when @p size is 0.
  template <EventSink S>
  void decode(const std::uint8_t* data, std::size_t size, S& sink);
  template <EventSink S>
  void decode(std::span<const std::uint8_t> bytes, S& sink) {
    decode(bytes.data(), bytes.size(), sink);
  }
  /// Delivers the events still batched and counts a dangling half word as kTruncatedWord. Call at
  /// the end of the stream (or whenever the sink must be up to date); decoding may go on after.
  template <EventSink S>
  void finish(S& sink);

  [[nodiscard]] const DecodeCounters& counters() const { return counters_; }
  [[nodiscard]] const DecoderOptions& options() const { return options_; }
  /// [byte] Bytes given to decode() so far.
  [[nodiscard]] std::uint64_t bytes_decoded() const { return position_; }

 private:
  static constexpr std::uint16_t kNoY = 0xFFFF;     // y before the first ADDR_Y: never in range
  static constexpr std::int32_t kNoBase = 1 << 20;  // vector base before VECT_BASE_X: ditto

  template <EventSink S>
  void decode_words(const std::uint8_t* bytes, std::size_t n_words, S& sink);

  DecoderOptions options_;
  std::uint32_t width_;   // [px] enforced bound (2048 when the geometry is unknown)
  std::uint32_t height_;  // [px]
  std::vector<Event> batch_;
  std::size_t batch_fill_ = 0;
  DecodeCounters counters_;
  std::uint64_t position_ = 0;
  std::uint8_t pending_byte_ = 0;
  bool has_pending_ = false;

  std::int64_t epoch_us_ = 0;
  std::int64_t time_high_us_ = 0;
  std::int64_t t_us_ = 0;
  std::int64_t t_ref_us_ = 0;  // previous time base, for backwards detection
  std::uint32_t last_time_high_ = 0;
  std::uint32_t time_low_ = 0;
  bool have_time_high_ = false;
  std::uint16_t y_ = kNoY;
  std::int32_t base_x_ = kNoBase;
  std::uint8_t vect_p_ = 0;
};

inline Evt3Decoder::Evt3Decoder(const DecoderOptions& options) : options_(options) {
  counters_.observer = options.on_issue;
  if (options.geometry.width > 2048 || options.geometry.height > 2048) {
    throw std::invalid_argument("Evt3Decoder: geometry beyond the 11-bit coordinate range");
  }
  if (options.batch_events == 0) throw std::invalid_argument("Evt3Decoder: batch_events is 0");
  width_ = options.geometry.known() ? options.geometry.width : 2048;
  height_ = options.geometry.known() ? options.geometry.height : 2048;
  // 12 slots of slack: a VECT_12 word is written branch-free into 12 slots before the fill check.
  batch_.resize(options.batch_events + 12);
}

template <EventSink S>
void Evt3Decoder::decode(const std::uint8_t* data, std::size_t size, S& sink) {
  if (size == 0) return;
  if (data == nullptr) throw std::invalid_argument("Evt3Decoder::decode: null data");
  if (has_pending_) {
    const std::uint8_t word[2] = {pending_byte_, data[0]};
    has_pending_ = false;
    --position_;  // the word starts at the pending byte
    decode_words(word, 1, sink);
    ++data;
    --size;
  }
  const std::size_t n_words = size / 2;
  decode_words(data, n_words, sink);
  if (size % 2 != 0) {
    pending_byte_ = data[size - 1];
    has_pending_ = true;
    ++position_;
  }
}

template <EventSink S>
void Evt3Decoder::finish(S& sink) {
  if (has_pending_) {
    counters_.record(DecodeIssue::kTruncatedWord, options_.base_offset + position_ - 1);
    has_pending_ = false;
  }
  if (batch_fill_ > 0) {
    sink.on_events(std::span<const Event>(batch_.data(), batch_fill_));
    counters_.events += batch_fill_;
    batch_fill_ = 0;
  }
}

template <EventSink S>
void Evt3Decoder::decode_words(const std::uint8_t* bytes, std::size_t n_words, S& sink) {
  // Stream state lives in locals for the loop so the compiler keeps it in registers.
  Event* const begin = batch_.data();
  Event* out = begin + batch_fill_;
  Event* const full = begin + options_.batch_events;
  std::int64_t t = t_us_;
  std::uint16_t y = y_;
  std::int32_t base = base_x_;
  std::uint8_t vp = vect_p_;
  bool timed = have_time_high_;
  std::uint64_t on = 0;
  const std::uint32_t width = width_;
  const std::uint32_t height = height_;
  const std::uint64_t pos0 = options_.base_offset + position_;
  auto offset_of = [&](std::size_t k) { return pos0 + 2 * k; };
  auto flush = [&] {
    sink.on_events(std::span<const Event>(begin, static_cast<std::size_t>(out - begin)));
    counters_.events += static_cast<std::uint64_t>(out - begin);
    out = begin;
  };
  auto vector = [&](std::uint32_t mask, std::int32_t span_bits, std::size_t k) {
    if (mask == 0) return;
    const auto n = static_cast<std::uint64_t>(std::popcount(mask));
    if (!timed) {
      counters_.record(DecodeIssue::kNoTimeBase, offset_of(k), n);
      return;
    }
    if (y >= height) {
      counters_.record(DecodeIssue::kOutOfBounds, offset_of(k), n);
      return;
    }
    if (base + span_bits <= static_cast<std::int32_t>(width)) {
      // Branch-free: write every slot, advance only on set bits (dense masks are the norm).
      for (std::int32_t b = 0; b < 12; ++b) {
        out->t_us = t;
        out->x = static_cast<std::uint16_t>(base + b);
        out->y = y;
        out->p = vp;
        out += (mask >> b) & 1U;
      }
      on += vp * n;
    } else {
      std::uint64_t dropped = 0;
      for (std::uint32_t m = mask; m != 0; m &= m - 1) {
        const std::int32_t x = base + std::countr_zero(m);
        if (x >= static_cast<std::int32_t>(width)) {
          ++dropped;
          continue;
        }
        *out++ = Event{t, static_cast<std::uint16_t>(x), y, vp};
        on += vp;
      }
      if (dropped > 0) counters_.record(DecodeIssue::kOutOfBounds, offset_of(k), dropped);
    }
    if (out >= full) flush();
  };

  for (std::size_t k = 0; k < n_words; ++k) {
    const auto w = static_cast<std::uint16_t>(bytes[2 * k] | (bytes[2 * k + 1] << 8));
    switch (w >> 12) {
      case evt3::kAddrY:
        y = static_cast<std::uint16_t>(w & 0x7FF);
        break;
      case evt3::kAddrX: {
        const auto x = static_cast<std::uint16_t>(w & 0x7FF);
        const auto p = static_cast<std::uint8_t>((w >> 11) & 1);
        if (!timed) {
          counters_.record(DecodeIssue::kNoTimeBase, offset_of(k));
        } else if (x >= width || y >= height) {
          counters_.record(DecodeIssue::kOutOfBounds, offset_of(k));
        } else {
          *out++ = Event{t, x, y, p};
          on += p;
          if (out >= full) flush();
        }
        break;
      }
      case evt3::kVectBaseX:
        base = w & 0x7FF;
        vp = static_cast<std::uint8_t>((w >> 11) & 1);
        break;
      case evt3::kVect12:
        vector(w & 0xFFFU, 12, k);
        base = base < kNoBase ? base + 12 : kNoBase;
        break;
      case evt3::kVect8:
        vector(w & 0xFFU, 8, k);
        base = base < kNoBase ? base + 8 : kNoBase;
        break;
      case evt3::kTimeLow: {
        time_low_ = w & 0xFFFU;
        t = time_high_us_ + time_low_;
        if (timed && t + options_.backwards_tolerance_us < t_ref_us_) {
          counters_.record(DecodeIssue::kTimeBackwards, offset_of(k));
        }
        t_ref_us_ = t;
        break;
      }
      case evt3::kTimeHigh: {
        const std::uint32_t th = w & 0xFFFU;
        if (have_time_high_ && th < last_time_high_) {
          if (last_time_high_ - th >= evt3::kWrapMinDrop) {
            epoch_us_ += evt3::kTimeLoopUs;
          } else if ((static_cast<std::int64_t>(last_time_high_ - th) << 12) >
                     options_.backwards_tolerance_us) {
            counters_.record(DecodeIssue::kTimeBackwards, offset_of(k));
          }
        }
        if (!have_time_high_ || th != last_time_high_) time_low_ = 0;
        have_time_high_ = true;
        timed = true;
        last_time_high_ = th;
        time_high_us_ = epoch_us_ + (static_cast<std::int64_t>(th) << 12);
        t = time_high_us_ + time_low_;
        t_ref_us_ = time_high_us_;
        break;
      }
      case evt3::kExtTrigger: {
        if (!timed) {
          counters_.record(DecodeIssue::kNoTimeBase, offset_of(k));
          break;
        }
        if (out != begin) flush();  // keep stream order between events and triggers
        sink.on_trigger(TriggerEvent{t, static_cast<std::uint8_t>((w >> 8) & 0xF),
                                     static_cast<std::uint8_t>(w & 1)});
        ++counters_.triggers;
        break;
      }
      case evt3::kContinued4:
      case evt3::kOthers:
      case evt3::kContinued12:
        break;
      default:  // 0x1, 0x9, 0xB, 0xC, 0xD are not defined by EVT 3.0
        counters_.record(DecodeIssue::kUnknownWord, offset_of(k));
        break;
    }
  }

  batch_fill_ = static_cast<std::size_t>(out - begin);
  counters_.on_events += on;
  t_us_ = t;
  y_ = y;
  base_x_ = base;
  vect_p_ = vp;
  position_ += 2 * n_words;
}

}  // namespace mmeloc::event_driver
