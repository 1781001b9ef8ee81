#pragma once
// Hand-assembled SDK 3.x UART packets for the parser tests, written field by field from the
// format table (docs/sensor-formats.md) and independent of the driver's writer.

#include <bit>
#include <cstdint>
#include <optional>
#include <vector>

namespace uart_test {

struct Bytes {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v & 0xFF));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
  }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
};

struct Tlv {
  std::uint32_t type = 0;
  std::vector<std::uint8_t> payload;
  std::optional<std::uint32_t> length_override;  ///< lie about the length
};

struct Header {
  std::uint32_t version = 0x03050004;
  std::uint32_t platform = 0xA1843;
  std::uint32_t frame_number = 1;
  std::uint32_t time_cpu_cycles = 123456789;
  std::uint32_t num_detected_obj = 0;
  std::optional<std::uint32_t> num_tlvs;  ///< default: tlvs.size()
  std::uint32_t sub_frame_number = 0;
  std::optional<std::uint32_t> total_len_override;
};

/// Magic, header, TLVs, zero padding to a multiple of 32.
inline std::vector<std::uint8_t> packet(const Header& h, const std::vector<Tlv>& tlvs) {
  Bytes body;
  for (const Tlv& t : tlvs) {
    body.u32(t.type);
    body.u32(t.length_override.value_or(static_cast<std::uint32_t>(t.payload.size())));
    body.b.insert(body.b.end(), t.payload.begin(), t.payload.end());
  }
  const std::size_t unpadded = 40 + body.b.size();
  const std::size_t total = (unpadded + 31) / 32 * 32;
  Bytes p;
  for (std::uint8_t m : {0x02, 0x01, 0x04, 0x03, 0x06, 0x05, 0x08, 0x07}) p.u8(m);
  p.u32(h.version);
  p.u32(h.total_len_override.value_or(static_cast<std::uint32_t>(total)));
  p.u32(h.platform);
  p.u32(h.frame_number);
  p.u32(h.time_cpu_cycles);
  p.u32(h.num_detected_obj);
  p.u32(h.num_tlvs.value_or(static_cast<std::uint32_t>(tlvs.size())));
  p.u32(h.sub_frame_number);
  p.b.insert(p.b.end(), body.b.begin(), body.b.end());
  p.b.resize(total, 0);
  return p.b;
}

struct TiPoint {
  float x, y, z, v;
};

inline Tlv points_tlv(const std::vector<TiPoint>& pts) {
  Bytes b;
  for (const TiPoint& p : pts) {
    b.f32(p.x);
    b.f32(p.y);
    b.f32(p.z);
    b.f32(p.v);
  }
  return {1, b.b, {}};
}

inline Tlv side_info_tlv(const std::vector<std::pair<std::int16_t, std::int16_t>>& snr_noise) {
  Bytes b;
  for (const auto& [s, n] : snr_noise) {
    b.i16(s);
    b.i16(n);
  }
  return {7, b.b, {}};
}

/// A valid frame with `n` points (point k at x = k, y = 1 + k, z = 0.5, v = -k / 4).
inline std::vector<std::uint8_t> simple_frame(std::uint32_t frame_number, int n) {
  std::vector<TiPoint> pts;
  std::vector<std::pair<std::int16_t, std::int16_t>> side;
  for (int k = 0; k < n; ++k) {
    pts.push_back({static_cast<float>(k), 1.0f + k, 0.5f, -0.25f * k});
    side.emplace_back(static_cast<std::int16_t>(100 + k), static_cast<std::int16_t>(500 + k));
  }
  Header h;
  h.frame_number = frame_number;
  h.num_detected_obj = static_cast<std::uint32_t>(n);
  std::vector<Tlv> tlvs{points_tlv(pts)};
  if (n > 0) tlvs.push_back(side_info_tlv(side));
  return packet(h, tlvs);
}

inline void append(std::vector<std::uint8_t>& to, const std::vector<std::uint8_t>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace uart_test
