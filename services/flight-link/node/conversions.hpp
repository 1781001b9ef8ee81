#pragma once
// DroneLocation (IDL) to the core's LocationFix, and the core's ImuReading to ImuSample (IDL):
// the only place the two meet.

#include <cstdint>
#include <string>

#include "mmeloc/flight_link/link.hpp"
#include "mmeloc/msg/DroneLocation.h"
#include "mmeloc/msg/ImuSample.h"

namespace mmeloc::flight_link {

/// `out.usable` is true for TRACKING and the DEGRADED states with a finite position; false for
/// INITIALISING, LOST, or any NaN (then nothing is sent to the FC).
LocationFix from_msg(const msg::DroneLocation& in);

/// ImuSample with frame "D", the pad id, `seq`, and `t_source_complete_ns` = the host time the
/// datagram or bytes arrived.
msg::ImuSample to_msg(const ImuReading& r, const std::string& pad_id, std::uint64_t seq,
                      std::int64_t t_received_ns);

}  // namespace mmeloc::flight_link
