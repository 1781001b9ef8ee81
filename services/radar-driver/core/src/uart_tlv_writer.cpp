#include "mmeloc/radar_driver/uart_tlv_writer.hpp"

#include <algorithm>
#include <cmath>

#include "byte_io.hpp"
#include "mmeloc/radar_driver/uart_tlv_parser.hpp"

namespace mmeloc::radar_driver {

using detail::store_f32;
using detail::store_u16;
using detail::store_u32;

namespace {

// [0.1 dB] as the side-info TLV carries it; NaN (unknown) becomes 0, overflow saturates.
std::uint16_t tenth_db(float db) {
  if (!std::isfinite(db)) return db > 0 ? 32767 : (db < 0 ? static_cast<std::uint16_t>(-32768) : 0);
  const float t = std::clamp(std::round(db * 10.0f), -32768.0f, 32767.0f);
  return static_cast<std::uint16_t>(static_cast<std::int16_t>(t));
}

void tlv_header(std::vector<std::uint8_t>& out, std::uint32_t type, std::size_t length) {
  store_u32(out, type);
  store_u32(out, static_cast<std::uint32_t>(length));
}

}  // namespace

void append_uart_packet(const RadarFrame& frame, std::vector<std::uint8_t>& out,
                        const UartWriterDefaults& defaults) {
  const std::size_t start = out.size();
  const auto n = static_cast<std::uint32_t>(frame.points.size());
  std::uint32_t num_tlvs = 1;  // the point TLV is always sent
  if (n > 0) ++num_tlvs;
  if (!frame.range_profile_q9.empty()) ++num_tlvs;
  if (!frame.noise_profile_q9.empty()) ++num_tlvs;
  if (frame.stats) ++num_tlvs;
  if (frame.temperature) ++num_tlvs;

  out.insert(out.end(), kUartMagic.begin(), kUartMagic.end());
  store_u32(out, frame.sdk_version != 0 ? frame.sdk_version : defaults.sdk_version);
  const std::size_t len_at = out.size();
  store_u32(out, 0);  // totalPacketLen, patched below
  store_u32(out, frame.platform != 0 ? frame.platform : defaults.platform);
  store_u32(out, frame.frame_number);
  store_u32(out, frame.time_cpu_cycles);
  store_u32(out, n);
  store_u32(out, num_tlvs);
  store_u32(out, frame.sub_frame_number);

  tlv_header(out, static_cast<std::uint32_t>(UartTlvType::kDetectedPoints), 16u * n);
  for (const RadarPoint& p : frame.points) {
    const TiSensorPoint p_S = radar_to_ti_sensor(p);
    store_f32(out, p_S.x);
    store_f32(out, p_S.y);
    store_f32(out, p_S.z);
    store_f32(out, p.doppler);
  }
  if (n > 0) {
    tlv_header(out, static_cast<std::uint32_t>(UartTlvType::kDetectedPointsSideInfo), 4u * n);
    for (const RadarPoint& p : frame.points) {
      store_u16(out, tenth_db(p.snr_db));
      store_u16(out, tenth_db(p.noise_db));
    }
  }
  auto profile = [&](UartTlvType type, const std::vector<std::uint16_t>& bins) {
    if (bins.empty()) return;
    tlv_header(out, static_cast<std::uint32_t>(type), 2 * bins.size());
    for (std::uint16_t b : bins) store_u16(out, b);
  };
  profile(UartTlvType::kRangeProfile, frame.range_profile_q9);
  profile(UartTlvType::kNoiseProfile, frame.noise_profile_q9);
  if (frame.stats) {
    const RadarStats& s = *frame.stats;
    tlv_header(out, static_cast<std::uint32_t>(UartTlvType::kStats), 24);
    for (std::uint32_t v : {s.inter_frame_processing_time_us, s.transmit_output_time_us,
                            s.inter_frame_processing_margin_us, s.inter_chirp_processing_margin_us,
                            s.active_frame_cpu_load_percent, s.inter_frame_cpu_load_percent}) {
      store_u32(out, v);
    }
  }
  if (frame.temperature) {
    const RadarTemperature& t = *frame.temperature;
    tlv_header(out, static_cast<std::uint32_t>(UartTlvType::kTemperatureStats), 28);
    store_u32(out, static_cast<std::uint32_t>(t.report_valid));
    store_u32(out, t.time_ms);
    for (std::int16_t v : t.sensors_degc) store_u16(out, static_cast<std::uint16_t>(v));
  }

  // Zero padding to the 32-byte granularity of totalPacketLen.
  const std::size_t unpadded = out.size() - start;
  const std::size_t padded =
      (unpadded + kUartPacketAlign - 1) / kUartPacketAlign * kUartPacketAlign;
  out.resize(start + padded, 0);
  const auto total = static_cast<std::uint32_t>(padded);
  for (int i = 0; i < 4; ++i)
    out[len_at + i] = static_cast<std::uint8_t>((total >> (8 * i)) & 0xFFu);
}

std::vector<std::uint8_t> write_uart_packet(const RadarFrame& frame,
                                            const UartWriterDefaults& defaults) {
  std::vector<std::uint8_t> out;
  append_uart_packet(frame, out, defaults);
  return out;
}

}  // namespace mmeloc::radar_driver
