#include "mmeloc/radar_driver/dca1000_source.hpp"

#include <cmath>

namespace mmeloc::radar_driver {

Dca1000Source::Dca1000Source(const std::string& file, const ChirpConfig& chirp,
                             const geometry::RadarAntennaGeometry& antennas,
                             const ProcessingParams& params, bool loop)
    : reader_(file, dca1000_layout(chirp)),
      chain_(chirp, antennas, params),
      cube_(chain_.input_shape()),
      period_ns_(static_cast<std::int64_t>(std::llround(chirp.frame_period_s * 1e9))),
      loop_(loop) {}

bool Dca1000Source::next(RadarFrame& frame) {
  while (!reader_.read_frame(cube_)) {
    if (!loop_ || reader_.num_frames() == 0) return false;
    reader_.seek_frame(0);
  }
  cube_.stamp_ns = k_++ * period_ns_;  // a capture has no clock: frame index x period
  chain_.process(cube_, frame);
  return true;
}

}  // namespace mmeloc::radar_driver
