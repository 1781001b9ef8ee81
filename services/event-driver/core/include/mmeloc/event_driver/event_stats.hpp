/// @file
/// Checksums over a decoded stream (counts, time range, sums of t, x, y, p), in the form the real
/// recordings' reference values are given, so a decode can be compared with them.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "mmeloc/event_driver/event.hpp"

namespace mmeloc::event_driver {

/// 128-bit unsigned accumulator, so sums of t stay exact for recordings of any realistic length
/// (3 Mev/s for an hour at t ~ 3.6e9 us already passes 2^64).
struct Sum128 {
  std::uint64_t lo = 0;
  std::uint64_t hi = 0;
  void add(std::uint64_t v) {
    const std::uint64_t before = lo;
    lo += v;
    hi += lo < before ? 1 : 0;
  }
  /// Decimal representation.
  [[nodiscard]] std::string str() const;
  [[nodiscard]] bool fits_u64() const { return hi == 0; }
  friend bool operator==(const Sum128&, const Sum128&) = default;
};

/// Sink that keeps checksums and nothing else (constant memory).
struct StatsSink {
  std::uint64_t events = 0;
  std::uint64_t on = 0;
  std::int64_t t_first_us = 0;  ///< [us] of the first event (0 if none)
  std::int64_t t_last_us = 0;   ///< [us] of the last event
  std::int64_t t_min_us = std::numeric_limits<std::int64_t>::max();
  std::int64_t t_max_us = std::numeric_limits<std::int64_t>::min();
  std::uint32_t x_max = 0;
  std::uint32_t y_max = 0;
  std::uint64_t out_of_order = 0;  ///< events earlier than the one before them (any amount)
  Sum128 sum_t;                    ///< of t_us; times are >= 0 for every supported format
  std::uint64_t sum_x = 0;
  std::uint64_t sum_y = 0;
  std::uint64_t sum_p = 0;

  std::uint64_t triggers = 0;
  std::uint64_t triggers_rising = 0;
  Sum128 trigger_sum_t;
  std::uint64_t trigger_sum_id = 0;

  void on_events(std::span<const Event> batch);
  void on_trigger(const TriggerEvent& trigger);
};

}  // namespace mmeloc::event_driver
