#pragma once
// CRC-16/MCRF4XX (the "X.25" checksum of MAVLink): polynomial 0x1021 reflected (0x8408), initial
// value 0xFFFF, no final XOR. Source: mavlink.io/en/guide/serialization.html ("Checksum"),
// which names the CRC and gives the byte-wise update implemented here; its check value for the
// nine ASCII bytes "123456789" is 0x6F91 (the CRC catalogue's CRC-16/MCRF4XX entry).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace mmeloc::flight_link {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

/// One byte into the running checksum `crc`.
constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (static_cast<std::uint16_t>(tmp) << 8) ^
                                    (static_cast<std::uint16_t>(tmp) << 3) ^
                                    (static_cast<std::uint16_t>(tmp) >> 4));
}

constexpr std::uint16_t crc_accumulate(std::span<const std::uint8_t> bytes,
                                       std::uint16_t crc = kCrcInit) {
  for (const std::uint8_t b : bytes) crc = crc_accumulate(b, crc);
  return crc;
}

constexpr std::uint16_t crc_accumulate(std::string_view text, std::uint16_t crc = kCrcInit) {
  for (const char c : text) crc = crc_accumulate(static_cast<std::uint8_t>(c), crc);
  return crc;
}

}  // namespace mmeloc::flight_link
