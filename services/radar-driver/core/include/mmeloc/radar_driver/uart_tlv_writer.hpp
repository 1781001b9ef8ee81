#pragma once
// Writes RadarFrames in the SDK 3.x UART packet form the parser reads (magic word, 40-byte header,
// TLVs, zero padding of totalPacketLen to a multiple of 32), so that a simulated or processed run
// can be saved as a capture and replayed through the same parser as a real sensor's stream.
//
// Standard library only.

#include <cstdint>
#include <vector>

#include "mmeloc/radar_driver/radar_frame.hpp"

namespace mmeloc::radar_driver {

/// Header fields used when a frame does not carry its own (frames from the host-side chain).
struct UartWriterDefaults {
  std::uint32_t platform = 0xA1843;        ///< IWR1843
  std::uint32_t sdk_version = 0x03050004;  ///< 3.5.0.4
};

/// Appends one packet for `frame` to `out`. TLVs, in the sensor's order:
///  - 1 (points, TI sensor frame S; written with length 0 when there is no point, as real
///    sensors do),
///  - 7 (side info, only with points; NaN SNR / noise written as 0, values clamped to int16),
///  - 2 / 3 (range / noise profile) when the frame carries one,
///  - 6 (statistics) and 9 (temperature) when present.
/// numDetectedObj is the number of points written; a frame with platform or sdk_version 0 takes
/// them from `defaults`. Heatmaps are not written.
void append_uart_packet(const RadarFrame& frame, std::vector<std::uint8_t>& out,
                        const UartWriterDefaults& defaults = {});

/// One packet as a fresh byte vector.
std::vector<std::uint8_t> write_uart_packet(const RadarFrame& frame,
                                            const UartWriterDefaults& defaults = {});

}  // namespace mmeloc::radar_driver
