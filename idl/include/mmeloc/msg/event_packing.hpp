#pragma once
// Packing of one camera event into one 64-bit word of EventPacket.events (layout documented in
// EventPacket.idl):
//
//   bit 63                         23  22  21        11  10         0
//      | dt_ns (41 bit)               | p | y (11 bit) | x (11 bit) |
//
// dt_ns is the event time relative to EventPacket.slice_begin_ns. Words of a time-ordered slice are
// non-decreasing as integers.

#include <mmeloc/msg/EventPacket.h>

#include <cstdint>

namespace mmeloc::msg {

/// One unpacked event of a slice.
struct UnpackedEvent {
  std::uint16_t x = 0;      ///< [px] column, image of E
  std::uint16_t y = 0;      ///< [px] row, image of E
  bool polarity = false;    ///< true = ON (brightness increase)
  std::uint64_t dt_ns = 0;  ///< [ns] since the slice begin

  friend constexpr bool operator==(const UnpackedEvent&, const UnpackedEvent&) = default;
};

inline constexpr int kEventXBits = 11;
inline constexpr int kEventYBits = 11;
inline constexpr int kEventPolarityBits = 1;
inline constexpr int kEventDtBits = 64 - kEventXBits - kEventYBits - kEventPolarityBits;  // 41

inline constexpr int kEventXShift = 0;
inline constexpr int kEventYShift = kEventXShift + kEventXBits;                 // 11
inline constexpr int kEventPolarityShift = kEventYShift + kEventYBits;          // 22
inline constexpr int kEventDtShift = kEventPolarityShift + kEventPolarityBits;  // 23

static_assert(kEventXBits == static_cast<int>(EVENT_X_BITS) &&
                  kEventYBits == static_cast<int>(EVENT_Y_BITS) &&
                  kEventDtBits == static_cast<int>(EVENT_DT_BITS),
              "event layout differs from the constants in EventPacket.idl");

inline constexpr std::uint64_t kEventXMax = (std::uint64_t{1} << kEventXBits) - 1;  // 2047 [px]
inline constexpr std::uint64_t kEventYMax = (std::uint64_t{1} << kEventYBits) - 1;  // 2047 [px]
inline constexpr std::uint64_t kEventDtMax =
    (std::uint64_t{1} << kEventDtBits) - 1;  // [ns] ~36.6 min

/// True when the fields can be packed without loss.
constexpr bool event_fits(std::uint32_t x, std::uint32_t y, std::uint64_t dt_ns) {
  return x <= kEventXMax && y <= kEventYMax && dt_ns <= kEventDtMax;
}

/// Packs one event. Out-of-range fields are truncated to their bit width; check with event_fits()
/// first where the input is not already known to be in range.
constexpr std::uint64_t pack_event(std::uint32_t x, std::uint32_t y, bool polarity,
                                   std::uint64_t dt_ns) {
  return ((dt_ns & kEventDtMax) << kEventDtShift) |
         (static_cast<std::uint64_t>(polarity ? 1 : 0) << kEventPolarityShift) |
         ((static_cast<std::uint64_t>(y) & kEventYMax) << kEventYShift) |
         ((static_cast<std::uint64_t>(x) & kEventXMax) << kEventXShift);
}

constexpr std::uint64_t pack_event(const UnpackedEvent& e) {
  return pack_event(e.x, e.y, e.polarity, e.dt_ns);
}

constexpr std::uint16_t event_x(std::uint64_t word) {
  return static_cast<std::uint16_t>((word >> kEventXShift) & kEventXMax);
}
constexpr std::uint16_t event_y(std::uint64_t word) {
  return static_cast<std::uint16_t>((word >> kEventYShift) & kEventYMax);
}
constexpr bool event_polarity(std::uint64_t word) {
  return ((word >> kEventPolarityShift) & 1U) != 0;
}
constexpr std::uint64_t event_dt_ns(std::uint64_t word) { return word >> kEventDtShift; }

constexpr UnpackedEvent unpack_event(std::uint64_t word) {
  return UnpackedEvent{event_x(word), event_y(word), event_polarity(word), event_dt_ns(word)};
}

}  // namespace mmeloc::msg
