#pragma once
// RadarFrame (core) to RadarScan (IDL): the only place the two meet.

#include "mmeloc/msg/RadarScan.h"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/radar_frame.hpp"

#include <string>

namespace mmeloc::radar_driver {

struct ScanCounters {
  std::uint64_t parse_errors_total = 0;
  std::uint64_t frames_dropped_total = 0;
};

void to_msg(const RadarFrame& frame, const ChirpConfig& chirp, const ScanCounters& counters,
            const std::string& pad_id, std::uint64_t seq, msg::RadarScan& scan);

}  // namespace mmeloc::radar_driver
