#pragma once
// Little-endian loads and stores from byte buffers, independent of host byte order and alignment
// (the compilers turn these into single moves on little-endian hosts).

#include <bit>
#include <cstdint>
#include <vector>

namespace mmeloc::radar_driver::detail {

inline std::uint16_t load_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::int16_t load_i16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(load_u16(p));
}
inline std::uint32_t load_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline std::int32_t load_i32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(load_u32(p));
}
inline float load_f32(const std::uint8_t* p) { return std::bit_cast<float>(load_u32(p)); }

inline void store_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v & 0xFFu));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}
inline void store_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu));
}
inline void store_f32(std::vector<std::uint8_t>& out, float v) {
  store_u32(out, std::bit_cast<std::uint32_t>(v));
}

}  // namespace mmeloc::radar_driver::detail
