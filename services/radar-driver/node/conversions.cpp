#include "conversions.hpp"

#include <cmath>

namespace mmeloc::radar_driver {

void to_msg(const RadarFrame& frame, const ChirpConfig& chirp, const ScanCounters& counters,
            const std::string& pad_id, std::uint64_t seq, msg::RadarScan& scan) {
  scan.header().pad_id(pad_id);
  scan.header().frame_id("R");
  scan.header().stamp_ns(frame.stamp_ns);
  scan.header().seq(seq);
  scan.frame_number(frame.frame_number);
  auto& info = scan.info();
  info.range_resolution(static_cast<float>(chirp.range_resolution_m()));
  info.max_range(static_cast<float>(chirp.max_range_m()));
  info.doppler_resolution(static_cast<float>(chirp.doppler_resolution_mps()));
  info.max_doppler(static_cast<float>(chirp.max_velocity_mps()));
  info.num_tx(static_cast<std::uint8_t>(chirp.chirps_per_loop()));
  info.num_rx(static_cast<std::uint8_t>(chirp.num_rx()));
  info.chirps_per_frame(static_cast<std::uint16_t>(chirp.chirps_per_frame()));
  info.samples_per_chirp(static_cast<std::uint16_t>(chirp.num_adc_samples));
  info.frame_period_ns(static_cast<std::int64_t>(std::llround(chirp.frame_period_s * 1e9)));
  scan.points().resize(frame.points.size());
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const RadarPoint& p = frame.points[i];
    msg::RadarPoint& q = scan.points()[i];
    q.x(p.x);
    q.y(p.y);
    q.z(p.z);
    q.range(p.range);
    q.doppler(p.doppler);
    q.snr(p.snr_db);
    q.noise(p.noise_db);
  }
  scan.parse_errors_total(counters.parse_errors_total);
  scan.frames_dropped_total(counters.frames_dropped_total);
}

}  // namespace mmeloc::radar_driver
