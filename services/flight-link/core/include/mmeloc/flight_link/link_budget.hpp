#pragma once
// What our MAVLink output costs on the link.
//
// A frame is 12 bytes of framing (10 header + 2 checksum) plus the payload after truncation.
// LANDING_TARGET as flight-link sends it has position_valid = 1 in its last byte, so nothing is
// truncated: 60 + 12 = 72 B. A serial line at `baud` in 8N1 carries baud / 10 bytes per second
// (start bit + 8 data bits + stop bit). 150 Hz x 72 B = 10 800 B/s = 108 000 baud: 115 200 baud
// (11 520 B/s) carries it at 93.75 % load, 57 600 baud cannot.

#include <cstddef>

#include "mmeloc/flight_link/mavlink.hpp"
#include "mmeloc/flight_link/messages.hpp"

namespace mmeloc::flight_link {

/// [B] of one frame as flight-link sends it (position_valid = 1 and type in the last bytes, so
/// the extension block is never truncated away).
inline constexpr std::size_t kLandingTargetFrameBytes =
    frame_length_v2(LandingTarget::kInfo.full_len);
/// [B] a VISION_POSITION_ESTIMATE with a covariance (full payload; worst case).
inline constexpr std::size_t kVisionPositionFrameBytes =
    frame_length_v2(VisionPositionEstimate::kInfo.full_len);
/// [B] a HEARTBEAT (the last payload byte, mavlink_version = 3, is never zero).
inline constexpr std::size_t kHeartbeatFrameBytes = frame_length_v2(Heartbeat::kInfo.full_len);

/// [B/s] a serial line carries at `baud`, 8N1.
constexpr double serial_bytes_per_second(double baud) { return baud / 10.0; }

/// [B/s] of our output at the given rates [Hz].
constexpr double output_bytes_per_second(double landing_target_hz, double vision_hz,
                                         double heartbeat_hz) {
  return landing_target_hz * static_cast<double>(kLandingTargetFrameBytes) +
         vision_hz * static_cast<double>(kVisionPositionFrameBytes) +
         heartbeat_hz * static_cast<double>(kHeartbeatFrameBytes);
}

/// [baud] the smallest 8N1 line rate that carries `bytes_per_second`.
constexpr double required_baud(double bytes_per_second) { return bytes_per_second * 10.0; }

}  // namespace mmeloc::flight_link
