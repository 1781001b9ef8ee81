#pragma once
// Independent helpers for the flight-link tests: a bit-by-bit CRC-16/MCRF4XX (reflected
// polynomial 0x8408, init 0xFFFF, no final XOR) written apart from the codec's byte-wise one,
// and a hand-assembled MAVLink 2 frame.

#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace mmeloc::flight_link::test {

inline std::uint16_t bitwise_crc(const std::vector<std::uint8_t>& bytes,
                                 std::uint16_t crc = 0xFFFF) {
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i)
      crc = (crc & 1) ? static_cast<std::uint16_t>((crc >> 1) ^ 0x8408)
                      : static_cast<std::uint16_t>(crc >> 1);
  }
  return crc;
}

inline std::uint16_t bitwise_crc(std::string_view s, std::uint16_t crc = 0xFFFF) {
  return bitwise_crc(std::vector<std::uint8_t>(s.begin(), s.end()), crc);
}

/// MAVLink 2 frame from its parts, checksum computed here: header bytes 1..9, payload, then the
/// CRC over them and CRC_EXTRA.
inline std::vector<std::uint8_t> hand_frame(std::uint8_t seq, std::uint8_t sysid,
                                            std::uint8_t compid, std::uint32_t msgid,
                                            const std::vector<std::uint8_t>& payload,
                                            std::uint8_t crc_extra, std::uint8_t incompat = 0) {
  std::vector<std::uint8_t> f{0xFD,
                              static_cast<std::uint8_t>(payload.size()),
                              incompat,
                              0,
                              seq,
                              sysid,
                              compid,
                              static_cast<std::uint8_t>(msgid & 0xFF),
                              static_cast<std::uint8_t>((msgid >> 8) & 0xFF),
                              static_cast<std::uint8_t>((msgid >> 16) & 0xFF)};
  f.insert(f.end(), payload.begin(), payload.end());
  std::vector<std::uint8_t> covered(f.begin() + 1, f.end());
  covered.push_back(crc_extra);
  const std::uint16_t crc = bitwise_crc(covered);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  return f;
}

inline void append_le_float(std::vector<std::uint8_t>& v, float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, 4);
  for (int i = 0; i < 4; ++i) v.push_back(static_cast<std::uint8_t>(u >> (8 * i)));
}
inline void append_le(std::vector<std::uint8_t>& v, std::uint64_t x, int bytes) {
  for (int i = 0; i < bytes; ++i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
}

}  // namespace mmeloc::flight_link::test
