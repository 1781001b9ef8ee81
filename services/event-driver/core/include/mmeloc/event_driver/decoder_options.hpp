/// @file
/// Options shared by the push decoders.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mmeloc/event_driver/decode_counters.hpp"
#include "mmeloc/event_driver/event.hpp"

namespace mmeloc::event_driver {

/// [us] Default for DecoderOptions::backwards_tolerance_us. The sensor's readout is not strictly
/// time-ordered: real EVT 3.0 recordings step TIME_LOW back by a few tens of microseconds without a
/// new TIME_HIGH (e.g. 811 -> 800), which is the readout's ordering and not a defect. One
/// millisecond is far above that and far below anything a genuine clock jump would do.
inline constexpr std::int64_t kDefaultBackwardsToleranceUs = 1000;

/// Options of every push decoder.
struct DecoderOptions {
  /// Sensor size. Events outside are dropped and counted. Unknown (0x0) disables the check; for the
  /// EVT formats the 11-bit coordinate range is then the only limit.
  Geometry geometry{};
  /// [us] A time base that moves backwards by more than this is counted as kTimeBackwards.
  std::int64_t backwards_tolerance_us = kDefaultBackwardsToleranceUs;
  /// [byte] File offset of the first byte given to decode(); issue locations are reported as
  /// file offsets (the RAW header's length, typically).
  std::uint64_t base_offset = 0;
  /// Events per sink call. Bounds the decoder's memory: it holds one batch, whatever the input.
  std::size_t batch_events = 8192;
  /// Told of every defect as it is counted (see DecodeCounters::observer); may be empty.
  IssueObserver on_issue;
};

}  // namespace mmeloc::event_driver
