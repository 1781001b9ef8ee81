#pragma once
// Event slices to EventPacket (the only place the core's Event meets the IDL type).

#include "mmeloc/event_driver/event.hpp"
#include "mmeloc/msg/EventPacket.h"

#include <cstdint>
#include <span>
#include <string>

namespace mmeloc::event_driver {

/// Cumulative drop counters carried in every packet.
struct PacketCounters {
  std::uint64_t decode_errors_total = 0;
  std::uint64_t out_of_range_total = 0;
  std::uint64_t overflow_events_total = 0;
  std::uint64_t overflow_slices_total = 0;
};

/// Fills `packet` (reusing its event buffer) with the slice [begin_us, end_us): events packed
/// with dt relative to the slice begin, stamp = slice end (the moment the slice is complete).
void to_msg(std::int64_t begin_us, std::int64_t end_us, std::span<const Event> events,
            Geometry geometry, const PacketCounters& counters, const std::string& pad_id,
            std::uint64_t seq, msg::EventPacket& packet);

}  // namespace mmeloc::event_driver
