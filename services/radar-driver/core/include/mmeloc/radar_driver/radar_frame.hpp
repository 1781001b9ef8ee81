#pragma once
// The radar driver's domain types: one RadarFrame per radar frame (a TI UART packet, or one raw
// frame through the host-side FMCW chain), its points in the radar frame R.
//
// Standard library only: the byte parsers that fill these types are compiled standalone for the
// fuzz targets.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace mmeloc::radar_driver {

/// One detected reflection.
///
/// Radar frame R (the paper's equation (4) axes, the calibration's antenna plane): x along the
/// receive array (azimuth), y along the offset of the elevated transmitter, z along boresight, so
/// that (x, y, z) = range * [cos th_x, cos th_y, sqrt(1 - cos^2 th_x - cos^2 th_y)].
struct RadarPoint {
  float x = 0.0f;        ///< [m] radar frame R
  float y = 0.0f;        ///< [m] radar frame R
  float z = 0.0f;        ///< [m] radar frame R (boresight)
  float range = 0.0f;    ///< [m] distance from the array origin
  float doppler = 0.0f;  ///< [m/s] radial velocity, positive moving away from the radar
  float snr_db = std::numeric_limits<float>::quiet_NaN();    ///< [dB] NaN when not reported
  float noise_db = std::numeric_limits<float>::quiet_NaN();  ///< [dB] NaN when not reported
};

/// TLV 6: the demo's timing statistics, as sent.
struct RadarStats {
  std::uint32_t inter_frame_processing_time_us = 0;    ///< [us]
  std::uint32_t transmit_output_time_us = 0;           ///< [us]
  std::uint32_t inter_frame_processing_margin_us = 0;  ///< [us]
  std::uint32_t inter_chirp_processing_margin_us = 0;  ///< [us]
  std::uint32_t active_frame_cpu_load_percent = 0;     ///< [%]
  std::uint32_t inter_frame_cpu_load_percent = 0;      ///< [%]
};

/// TLV 9: the front end's temperature report, as sent.
struct RadarTemperature {
  std::int32_t report_valid = 0;  ///< 0 when the readings below are valid (mmWaveLink return code)
  std::uint32_t time_ms = 0;      ///< [ms] radar subsystem time of the readings
  /// [degC] RX0..RX3, TX0..TX2, PM, DIG0, DIG1 sensors
  std::array<std::int16_t, 10> sensors_degc{};
};

/// A TLV carried as raw payload bytes (heatmaps 4, 5, 8 when the parser is asked to keep them).
struct RawTlv {
  std::uint32_t type = 0;
  std::vector<std::uint8_t> payload;
};

/// One radar frame. Filled by the UART parser (the sensor's own point cloud) or by the host-side
/// FMCW chain (points computed from raw ADC samples).
struct RadarFrame {
  std::uint32_t frame_number = 0;      ///< sensor frame counter (TI frameNumber)
  std::int64_t stamp_ns = 0;           ///< [ns] set by the caller (host receive time); 0 if unset
  std::uint32_t sub_frame_number = 0;  ///< advanced-frame sub-frame (0 in frame mode)
  std::uint32_t platform = 0;          ///< device, e.g. 0xA1843 (IWR1843), 0xA6843 (IWR6843)
  std::uint32_t sdk_version = 0;       ///< major << 24 | minor << 16 | bugfix << 8 | build
  std::uint32_t time_cpu_cycles = 0;   ///< [cycles] sensor CPU time stamp of the frame
  std::uint32_t num_detected_obj = 0;  ///< point count the header announced
  std::vector<RadarPoint> points;      ///< empty when the sensor sent no point TLV
  std::vector<std::uint16_t> range_profile_q9;  ///< TLV 2: log2 magnitude per range bin, Q9
  std::vector<std::uint16_t> noise_profile_q9;  ///< TLV 3: same form
  std::optional<RadarStats> stats;              ///< TLV 6
  std::optional<RadarTemperature> temperature;  ///< TLV 9
  std::vector<RawTlv> heatmaps;                 ///< TLVs 4, 5, 8 if carried
  std::vector<std::uint32_t> tlv_types;         ///< TLV types in packet order
  std::uint32_t packet_bytes = 0;               ///< [byte] totalPacketLen (0: not from UART)

  /// Empties every field but keeps the vectors' capacity, so a reused frame does not allocate.
  void clear() {
    frame_number = 0;
    stamp_ns = 0;
    sub_frame_number = 0;
    platform = 0;
    sdk_version = 0;
    time_cpu_cycles = 0;
    num_detected_obj = 0;
    points.clear();
    range_profile_q9.clear();
    noise_profile_q9.clear();
    stats.reset();
    temperature.reset();
    heatmaps.clear();
    tlv_types.clear();
    packet_bytes = 0;
  }
};

/// A Q9 log2 magnitude (TLVs 2 and 3) in dB: 20 log10(2^(q / 512)) = 20 log10(2) q / 512.
inline double q9_log2_to_db(std::uint16_t q9) { return 20.0 * std::log10(2.0) * q9 / 512.0; }

/// "major.minor.bugfix.build" of a header version word (0x03030002 -> "3.3.0.2").
inline std::string format_sdk_version(std::uint32_t version) {
  return std::to_string(version >> 24) + "." + std::to_string((version >> 16) & 0xFFu) + "." +
         std::to_string((version >> 8) & 0xFFu) + "." + std::to_string(version & 0xFFu);
}

/// A position in TI's sensor frame S as the SDK reports points: x along the azimuth array,
/// y boresight, z up (elevation).
struct TiSensorPoint {
  float x = 0.0f;  ///< [m] sensor frame S
  float y = 0.0f;  ///< [m] sensor frame S (boresight)
  float z = 0.0f;  ///< [m] sensor frame S (up)
};

/// p_R from p_S. R's boresight z is S's y and R's y (towards the elevated transmitter) is S's
/// up z; keeping R right-handed (x = y cross z) then makes R's x point along S's -x. This is a
/// proper rotation (det +1), exact in float (a permutation and one sign).
inline void ti_sensor_to_radar(const TiSensorPoint& p_S, RadarPoint& p_R) {
  p_R.x = -p_S.x;
  p_R.y = p_S.z;
  p_R.z = p_S.y;
}

/// Inverse of ti_sensor_to_radar.
inline TiSensorPoint radar_to_ti_sensor(const RadarPoint& p_R) { return {-p_R.x, p_R.z, p_R.y}; }

}  // namespace mmeloc::radar_driver
